//! The sidecar's tube data as the beam physics' [`Tube`].

use super::model::Inflatable;
use crate::beam::{BeamError, Tube, Wall};

impl Inflatable {
    /// The tube of this link (free length, radius, wall) for the beam formulas.
    pub fn tube(&self) -> Result<Tube, BeamError> {
        let p = &self.params;
        Tube::new(
            p.radius,
            p.thickness,
            p.free_length,
            Wall {
                e_x: p.e_x,
                e_theta: p.e_theta,
                nu_xtheta: p.nu_xtheta,
                shear_modulus: p.shear_modulus,
                density: p.density,
            },
        )
    }
}
