//! The inflatable tube: wall material ([`Wall`]) and geometry ([`Tube`]).
//!
//! The tube is a thin-walled circular cylinder of mid-surface radius `radius`, wall
//! (restraint layer) thickness `thickness` and free length `length`, clamped at one end
//! (Fig. 2.5 of the thesis). The wall may be orthotropic: `e_x` along the axis, `e_theta`
//! around the hoop, major Poisson ratio `nu_xtheta`; the minor ratio follows from
//! reciprocity, `nu_thetax = nu_xtheta * e_theta / e_x`.

use serde::{Deserialize, Serialize};

use super::error::{finite, positive, BeamError};

/// Wall (restraint layer) material of an inflatable tube. SI units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Wall {
    /// Axial Young's modulus E_x, Pa.
    pub e_x: f64,
    /// Hoop Young's modulus E_θ, Pa.
    pub e_theta: f64,
    /// Major Poisson ratio ν_xθ, -.
    pub nu_xtheta: f64,
    /// In-plane shear modulus G, Pa.
    pub shear_modulus: f64,
    /// Density of the wall material, kg/m³.
    pub density: f64,
}

impl Wall {
    /// Builds and validates a wall.
    pub fn new(
        e_x: f64,
        e_theta: f64,
        nu_xtheta: f64,
        shear_modulus: f64,
        density: f64,
    ) -> Result<Self, BeamError> {
        let wall = Self {
            e_x,
            e_theta,
            nu_xtheta,
            shear_modulus,
            density,
        };
        wall.validate()?;
        Ok(wall)
    }

    /// An isotropic wall: E_x = E_θ = `e`, G = E / (2 (1 + ν)).
    pub fn isotropic(e: f64, nu: f64, density: f64) -> Result<Self, BeamError> {
        Self::new(e, e, nu, e / (2.0 * (1.0 + nu)), density)
    }

    /// Minor Poisson ratio ν_θx = ν_xθ · E_θ / E_x (reciprocity of an orthotropic sheet).
    pub fn nu_thetax(&self) -> f64 {
        self.nu_xtheta * self.e_theta / self.e_x
    }

    /// 1 − ν_xθ ν_θx, the Poisson denominator of Eqs. (2.8), (2.9), (2.13), (2.14).
    pub fn poisson_determinant(&self) -> f64 {
        1.0 - self.nu_xtheta * self.nu_thetax()
    }

    /// Checks every modulus and the density are finite and > 0, ν_xθ is finite and
    /// 1 − ν_xθ ν_θx > 0.
    pub fn validate(&self) -> Result<(), BeamError> {
        positive("wall.e_x", self.e_x)?;
        positive("wall.e_theta", self.e_theta)?;
        finite("wall.nu_xtheta", self.nu_xtheta)?;
        positive("wall.shear_modulus", self.shear_modulus)?;
        positive("wall.density", self.density)?;
        let determinant = self.poisson_determinant();
        if determinant.is_finite() && determinant > 0.0 {
            Ok(())
        } else {
            Err(BeamError::PoissonOutOfRange {
                nu_xtheta: self.nu_xtheta,
                e_x: self.e_x,
                e_theta: self.e_theta,
                determinant,
            })
        }
    }
}

/// Geometry and material of one inflatable tube (link). SI units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Tube {
    /// Mid-surface radius r, m.
    pub radius: f64,
    /// Wall thickness t, m.
    pub thickness: f64,
    /// Free (unsupported) length L, m.
    pub length: f64,
    /// Wall material.
    pub wall: Wall,
}

impl Tube {
    /// Builds and validates a tube.
    pub fn new(radius: f64, thickness: f64, length: f64, wall: Wall) -> Result<Self, BeamError> {
        let tube = Self {
            radius,
            thickness,
            length,
            wall,
        };
        tube.validate()?;
        Ok(tube)
    }

    /// Checks radius, thickness and length are finite and > 0, thickness < radius, and the
    /// wall is valid.
    pub fn validate(&self) -> Result<(), BeamError> {
        positive("tube.radius", self.radius)?;
        positive("tube.thickness", self.thickness)?;
        positive("tube.length", self.length)?;
        if self.thickness >= self.radius {
            return Err(BeamError::WallTooThick {
                thickness: self.thickness,
                radius: self.radius,
            });
        }
        self.wall.validate()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wall() -> Wall {
        Wall::isotropic(400e6, 0.2, 1400.0).unwrap()
    }

    #[test]
    fn rejects_bad_values() {
        assert!(matches!(
            Tube::new(f64::NAN, 0.0005, 0.6, wall()),
            Err(BeamError::NotPositive {
                field: "tube.radius",
                ..
            })
        ));
        assert!(matches!(
            Tube::new(0.055, -1.0, 0.6, wall()),
            Err(BeamError::NotPositive {
                field: "tube.thickness",
                ..
            })
        ));
        assert!(matches!(
            Tube::new(0.055, 0.0005, 0.0, wall()),
            Err(BeamError::NotPositive {
                field: "tube.length",
                ..
            })
        ));
        assert!(matches!(
            Tube::new(0.055, 0.06, 0.6, wall()),
            Err(BeamError::WallTooThick { .. })
        ));
        assert!(matches!(
            Wall::new(400e6, 400e6, 0.2, 0.0, 1400.0),
            Err(BeamError::NotPositive {
                field: "wall.shear_modulus",
                ..
            })
        ));
        assert!(matches!(
            Wall::new(400e6, 400e6, f64::INFINITY, 1e8, 1400.0),
            Err(BeamError::NotFinite {
                field: "wall.nu_xtheta",
                ..
            })
        ));
        // ν_xθ² E_θ/E_x ≥ 1 is not a valid orthotropic sheet
        assert!(matches!(
            Wall::new(100e6, 400e6, 0.6, 1e8, 1400.0),
            Err(BeamError::PoissonOutOfRange { .. })
        ));
        let err = Tube::new(0.055, 0.06, 0.6, wall()).unwrap_err().to_string();
        assert!(
            err.contains("tube.thickness") && err.contains("tube.radius"),
            "{err}"
        );
    }

    #[test]
    fn isotropic_wall() {
        let w = wall();
        assert_eq!(w.e_x, w.e_theta);
        assert!((w.shear_modulus - 400e6 / 2.4).abs() < 1e-6);
        assert!((w.nu_thetax() - 0.2).abs() < 1e-15);
        assert!((w.poisson_determinant() - 0.96).abs() < 1e-15);
    }
}
