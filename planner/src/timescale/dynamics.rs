//! Planner-side interface to the robot dynamics along a path.
//!
//! Along q(s) with a = s̈ and b = ṡ², q̇ = q′√b and q̈ = q′a + q″b. Inverse
//! dynamics is linear in q̈ and quadratic in q̇, so every internal wrench is
//! affine in (a, b) (DESIGN.md, "Loads along a path"):
//! w = W_a·a + W_b·b + W_c with W_c = RNEA(q, 0, 0), W_a = RNEA(q, 0, q′) − W_c,
//! W_b = RNEA(q, q′, q″) − W_c.
use nalgebra::{DVector, Vector3, Vector6};

/// Loads at one path point as affine functions of (a, b).
///
/// Each array holds `[coefficient of a, coefficient of b, constant]`.
#[derive(Debug, Clone, PartialEq)]
pub struct StageLoads {
    /// Joint torques τ = τ_a a + τ_b b + τ_c (N·m or N).
    pub tau: [DVector<f64>; 3],
    /// Transmitted wrench at each inflatable cross-section, in the section
    /// frame, as `[moment(3); force(3)]` (N·m, N). Components 1 and 2 are the
    /// two bending moments, component 0 the torsion.
    pub sections: Vec<[Vector6<f64>; 3]>,
    /// Root wrench the base applies on the robot, `[moment(3); force(3)]` in base axes
    /// with the moment about the base-frame origin (N·m, N); the arm's reaction on a
    /// spacecraft bus is its negative.
    pub root: [Vector6<f64>; 3],
}

/// End-effector derivatives with respect to the path parameter.
///
/// With ṡ = √b and s̈ = a the end-effector velocity is ṗ = p1·ṡ, ω = w1·ṡ,
/// and its acceleration p̈ = p1·a + p2·b, ω̇ = w1·a + w2·b, where
/// - `p1` = dp/ds = J_v q′,
/// - `p2` = d²p/ds² = J_v q″ + J̇_v(q′) q′ — the *classical* linear
///   acceleration evaluated at (q, q̇ = q′, q̈ = q″), not the spatial one,
/// - `w1` = J_ω q′ (angular velocity per unit ṡ),
/// - `w2` = dw1/ds = J_ω q″ + J̇_ω(q′) q′ — the angular acceleration at
///   (q, q′, q″). (Angular acceleration is the same in the classical and the
///   spatial convention, and the same whether expressed in world or body
///   axes, since d/dt(Rᵀω) = Rᵀω̇.)
///
/// All four in one frame (world is expected).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameDerivs {
    pub p1: Vector3<f64>,
    pub p2: Vector3<f64>,
    pub w1: Vector3<f64>,
    pub w2: Vector3<f64>,
}

/// Dynamics of the robot along a path; implemented by the integrator for the
/// real model, and by closed-form systems in the tests.
pub trait PathDynamics: Sync {
    /// Number of joints (length of q).
    fn ndof(&self) -> usize;
    /// Loads at q with dq = q′, ddq = q″.
    fn loads(&self, q: &DVector<f64>, dq: &DVector<f64>, ddq: &DVector<f64>) -> StageLoads;
    /// [`PathDynamics::loads`] into `out` (an implementation may reuse its
    /// vectors: the time scaling calls this at every grid point).
    fn loads_into(
        &self,
        q: &DVector<f64>,
        dq: &DVector<f64>,
        ddq: &DVector<f64>,
        out: &mut StageLoads,
    ) {
        *out = self.loads(q, dq, ddq);
    }
    /// End-effector derivatives at q with dq = q′, ddq = q″.
    fn ee(&self, q: &DVector<f64>, dq: &DVector<f64>, ddq: &DVector<f64>) -> FrameDerivs;
}
