//! Settings of the time scaling, sampling and parameter search.
use serde::{Deserialize, Serialize};

use super::error::TimeScalingError;

/// Largest sample rate (Hz) of a trajectory: 1 MHz, a thousand times the
/// default and beyond any drive's control rate.
pub const MAX_RATE_HZ: f64 = 1e6;
/// Largest number of samples (duration × rate) of a trajectory; beyond it
/// sampling fails with [`TimeScalingError::TooManySamples`] before allocating.
pub const MAX_SAMPLES: usize = 10_000_000;
/// Largest number of grid points of a time-scaling problem (a user grid of
/// [`MAX_GRID_INTERVALS`] plus refinements); beyond it
/// [`TimeScalingError::GridTooLong`], and refinement stops short of it.
pub const MAX_GRID_POINTS: usize = 80_001;
/// Largest number of uniform grid intervals a caller should ask for (as the
/// scene's `planner.grid`: 10⁵ ran for minutes, 10⁶ ran out of memory in the
/// convex program's assembly).
pub const MAX_GRID_INTERVALS: usize = 20_000;
/// Largest ṡ at either end (1/s): the whole path in 10⁻⁴ s; ṡ² stays well
/// inside the solvers' working range.
pub const MAX_END_SPEED: f64 = 1e4;
/// Largest number of grid refinements of the post-check.
pub const MAX_REFINEMENTS: usize = 20;

/// Which solver computes the time scaling.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Solver {
    /// Convex program (Verscheure et al. 2009) in Clarabel (with the linear
    /// objective where it has the same minimiser, on the rows near binding
    /// first: `timescale::socp`).
    Socp,
    /// Reachability analysis (Pham & Pham 2018, TOPP-RA); the default of
    /// [`TimeScalingSettings`].
    #[default]
    Ra,
    /// Reachability analysis, and the convex program only where it can be
    /// faster: where reachability's duration T_ra exceeds the lower bound
    /// T_lb on every feasible duration (`greatest`: the duration of the
    /// largest ṡ² each point can have) by more than 1e-6·T_ra, or where
    /// pseudo-jerk is set (reachability ignores it). Else reachability's
    /// profile is the greatest feasible one, which minimises the duration
    /// Σ 2Δ_k/(√b_k + √b_{k+1}): the convex program would return it. Where
    /// the convex program runs and does not solve cleanly, reachability's
    /// profile answers (with a warning; not with pseudo-jerk). The outcome
    /// names the solver that answered ([`super::TimeScalingOutcome::solver_used`]).
    /// The default of scenes and `popup retime`.
    Auto,
}

/// How constraints are attached to the stages.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Discretisation {
    /// Stage k carries the constraints at s_k only.
    Collocation,
    /// Stage k carries the constraints at s_k and those at s_{k+1} with
    /// b_{k+1} = b_k + 2a_kΔs (TOPP-RA's "interpolation"); the default.
    #[default]
    Interpolation,
}

/// How reachability analysis treats second-order cones.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ConeHandling {
    /// Exactly (bisection on the 1-D feasible interval); the default.
    #[default]
    Exact,
    /// By an inscribed polygon with `polygon_sides` sides (conservative).
    InscribedPolygon,
}

/// Objective of the convex program.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SocpObjective {
    /// The duration Σ 2Δs_k/(√b_k + √b_{k+1}) through 2N second-order cones
    /// (Verscheure et al. 2009); the default. Where no feasible profile is
    /// faster than reachability's by more than 1e-6 relative, the program is
    /// solved with the linear objective instead (the same minimiser).
    #[default]
    Duration,
    /// Maximise Σ w_k b_k (w_k the grid weight of point k): a linear
    /// objective, so velocity/acceleration/torque problems become LPs. It has
    /// the same optimum whenever the feasible set has a pointwise largest ṡ
    /// profile (the profile reachability analysis finds); on coarse grids
    /// the duration can differ by ~1e-4 relative (measured at N = 100).
    MaxSpeed,
}

/// Settings of [`super::time_scale`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TimeScalingSettings {
    pub solver: Solver,
    pub discretisation: Discretisation,
    pub cones: ConeHandling,
    /// Sides of the inscribed polygon (≥ 3) for `ConeHandling::InscribedPolygon`.
    pub polygon_sides: usize,
    /// ṡ at the start (≥ 0; 0 = at rest).
    pub sd_start: f64,
    /// ṡ at the end (≥ 0; 0 = at rest).
    pub sd_end: f64,
    /// Drop linear rows that cannot bind within their own stage.
    pub drop_redundant_rows: bool,
    /// Clarabel iteration limit.
    pub max_iter: u32,
    /// Objective of the convex program.
    pub socp_objective: SocpObjective,
}

impl Default for TimeScalingSettings {
    fn default() -> Self {
        Self {
            solver: Solver::Ra,
            discretisation: Discretisation::Interpolation,
            cones: ConeHandling::Exact,
            polygon_sides: 32,
            sd_start: 0.0,
            sd_end: 0.0,
            drop_redundant_rows: true,
            max_iter: 200,
            socp_objective: SocpObjective::Duration,
        }
    }
}

fn bad(field: &'static str, value: String, expected: &'static str) -> TimeScalingError {
    TimeScalingError::InvalidSettings {
        field,
        value,
        expected,
    }
}

impl TimeScalingSettings {
    /// Check every field.
    pub fn validate(&self) -> Result<(), TimeScalingError> {
        if self.polygon_sides < 3 {
            return Err(bad("polygon_sides", self.polygon_sides.to_string(), ">= 3"));
        }
        for (f, v) in [("sd_start", self.sd_start), ("sd_end", self.sd_end)] {
            if !(0.0..=MAX_END_SPEED).contains(&v) {
                return Err(bad(f, v.to_string(), "in [0, 1e4] (1/s)"));
            }
        }
        if self.max_iter == 0 {
            return Err(bad("max_iter", "0".into(), ">= 1"));
        }
        Ok(())
    }
}

/// Settings of trajectory sampling and the post-check.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SamplingSettings {
    /// Sample rate (Hz), default 1000.
    pub rate_hz: f64,
    /// Allowed relative violation of any constraint between grid points.
    pub tolerance: f64,
    /// Maximum number of grid refinements (each inserts midpoints where the
    /// post-check failed, then re-solves).
    pub max_refinements: usize,
}

impl Default for SamplingSettings {
    fn default() -> Self {
        Self {
            rate_hz: 1000.0,
            tolerance: 1e-3,
            max_refinements: 4,
        }
    }
}

impl SamplingSettings {
    /// Check every field.
    pub fn validate(&self) -> Result<(), TimeScalingError> {
        if !(self.rate_hz > 0.0 && self.rate_hz <= MAX_RATE_HZ) {
            return Err(bad(
                "rate_hz",
                self.rate_hz.to_string(),
                "> 0 and <= 1e6 (Hz)",
            ));
        }
        if !(self.tolerance >= 0.0 && self.tolerance.is_finite()) {
            return Err(bad(
                "tolerance",
                self.tolerance.to_string(),
                "finite and >= 0",
            ));
        }
        if self.max_refinements > MAX_REFINEMENTS {
            return Err(bad(
                "max_refinements",
                self.max_refinements.to_string(),
                "<= 20",
            ));
        }
        Ok(())
    }
}

/// Settings of [`super::minimum_feasible_parameter`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SearchSettings {
    /// Stop when hi − lo ≤ rel_tol·|hi| + abs_tol.
    pub rel_tol: f64,
    pub abs_tol: f64,
    /// Maximum number of bisection steps.
    pub max_iter: usize,
}

impl Default for SearchSettings {
    fn default() -> Self {
        Self {
            rel_tol: 1e-4,
            abs_tol: 0.0,
            max_iter: 60,
        }
    }
}

impl SearchSettings {
    /// Check every field.
    pub fn validate(&self) -> Result<(), TimeScalingError> {
        if !(self.rel_tol >= 0.0 && self.abs_tol >= 0.0) || self.rel_tol + self.abs_tol <= 0.0 {
            return Err(bad(
                "rel_tol/abs_tol",
                format!("{}/{}", self.rel_tol, self.abs_tol),
                ">= 0 and not both 0",
            ));
        }
        if self.max_iter == 0 {
            return Err(bad("max_iter", "0".into(), ">= 1"));
        }
        Ok(())
    }
}
