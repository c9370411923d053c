//! A joint-space path sampled at path parameters `s`.

use nalgebra::DVector;

/// Joint configurations `q[i]` at path parameters `s[i]`, with `s` strictly
/// increasing from 0 to 1.
///
/// `s` is the parameter of the Cartesian path the joints were resolved from
/// (uniform in arc length/angle, see [`super::CartesianPath`]).
#[derive(Debug, Clone, PartialEq)]
pub struct JointPath {
    /// Path parameter of each sample, strictly increasing, `s[0] = 0`, last = 1.
    pub s: Vec<f64>,
    /// Joint configuration of each sample (all of length `dof`).
    pub q: Vec<DVector<f64>>,
}

impl JointPath {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.s.len()
    }

    /// `true` when there are no samples.
    pub fn is_empty(&self) -> bool {
        self.s.is_empty()
    }
}
