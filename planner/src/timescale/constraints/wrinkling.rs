//! Wrinkling of the inflatable links: the bending moment transmitted at each
//! cross-section must stay below the allowed moment,
//! ‖P·(W_a a + W_b b + W_c)‖ ≤ M_allow (DESIGN.md, "Loads along a path"),
//! with P the 2×6 selector of the two bending components (indices 1, 2 of the
//! `[moment; force]` section wrench).
use crate::timescale::constraint::Constraint;
use crate::timescale::form::{ConeRow, PointRows};
use crate::timescale::path::{Needs, PathPoint};

/// Indices of the two bending moments in a `[moment(3); force(3)]` wrench.
pub const BENDING_COMPONENTS: [usize; 2] = [1, 2];

/// One cone per section; `allowed[i]` is M_w(p)/safety for section i (N·m).
#[derive(Debug, Clone, PartialEq)]
pub struct Wrinkling {
    pub allowed: Vec<f64>,
}

impl Wrinkling {
    pub fn new(allowed: Vec<f64>) -> Self {
        Self { allowed }
    }
}

impl Constraint for Wrinkling {
    fn name(&self) -> &str {
        "wrinkling"
    }
    fn needs(&self) -> Needs {
        Needs {
            loads: true,
            ee: false,
        }
    }
    fn emit(&self, pt: &PathPoint, source: u32, rows: &mut PointRows) {
        let Some(loads) = &pt.loads else { return };
        for (i, (w, &m)) in loads.sections.iter().zip(self.allowed.iter()).enumerate() {
            rows.cones.push(ConeRow::from_selector(
                &BENDING_COMPONENTS,
                w,
                m,
                source,
                i as u32,
            ));
        }
    }
    fn section_limits(&self) -> Option<&[f64]> {
        Some(&self.allowed)
    }
    fn check(&self, _: usize, nsections: Option<usize>) -> Result<(), String> {
        if let Some(n) = nsections {
            if n != self.allowed.len() {
                return Err(format!(
                    "wrinkling: {} allowed moments given for {n} sections",
                    self.allowed.len()
                ));
            }
        }
        if let Some((i, v)) = self
            .allowed
            .iter()
            .enumerate()
            .find(|(_, v)| v.is_nan() || **v <= 0.0)
        {
            return Err(format!(
                "wrinkling: allowed moment of section {i} is {v}, expected > 0"
            ));
        }
        Ok(())
    }
}
