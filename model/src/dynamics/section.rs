//! The wrench transmitted through an inflatable link's cross-section.

use nalgebra::{DVector, Vector2, Vector3, Vector6};

/// The bending selector `P` (2×6) of DESIGN.md applied to a section wrench
/// vector `[moment; force]`: `(M_y, M_z)` = components 1 and 2.
pub fn bending_components(w: &Vector6<f64>) -> Vector2<f64> {
    Vector2::new(w[1], w[2])
}

/// The wrench the proximal side of a section exerts on everything distal
/// of the cut, in the section frame (x along the tube axis).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SectionWrench {
    /// N·m, moment about the section x-axis (tube axis).
    pub torsion: f64,
    /// N·m, bending moment about the section y-axis.
    pub bending_y: f64,
    /// N·m, bending moment about the section z-axis.
    pub bending_z: f64,
    /// N, force (x: axial, y/z: shear).
    pub force: Vector3<f64>,
}

impl SectionWrench {
    /// From a force-type spatial vector `[moment; force]` in the section frame.
    pub fn from_vector(w: &Vector6<f64>) -> Self {
        Self {
            torsion: w[0],
            bending_y: w[1],
            bending_z: w[2],
            force: Vector3::new(w[3], w[4], w[5]),
        }
    }

    /// `[moment; force]` in the section frame.
    pub fn to_vector(&self) -> Vector6<f64> {
        Vector6::new(
            self.torsion,
            self.bending_y,
            self.bending_z,
            self.force.x,
            self.force.y,
            self.force.z,
        )
    }

    /// N·m, `√(M_y² + M_z²)`: the moment compared with the wrinkling moment.
    pub fn bending_magnitude(&self) -> f64 {
        self.bending_y.hypot(self.bending_z)
    }

    /// N·m, the moment vector `(torsion, bending_y, bending_z)`.
    pub fn moment(&self) -> Vector3<f64> {
        Vector3::new(self.torsion, self.bending_y, self.bending_z)
    }
}

/// Output of inverse dynamics.
#[derive(Clone, Debug, PartialEq)]
pub struct Loads {
    /// Joint torques (forces for prismatic joints), `q` order.
    pub tau: DVector<f64>,
    /// Section wrenches, [`Model::sections`](crate::robot::Model::sections) order.
    pub sections: Vec<SectionWrench>,
    /// Root wrench `[moment; force]` the base applies on the robot (on body 0, the root
    /// link, and through it on everything), in base-frame axes with the moment about the
    /// base-frame origin. The robot's reaction on its base (a spacecraft bus) is its
    /// negative.
    pub root: Vector6<f64>,
}
