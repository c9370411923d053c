//! Time-optimal scaling of a joint path under velocity, acceleration, torque,
//! end-effector and wrinkling constraints (DESIGN.md, "Time scaling").
//!
//! - [`closed_form`]: pendulum and 2-link arm dynamics (tests, examples).
//! - [`dynamics`]: the planner-side dynamics interface ([`PathDynamics`]).
//! - [`path`]: the path trait and the geometry at a point.
//! - [`form`]: the canonical row form at a grid point.
//! - [`constraint`], [`constraints`]: the constraint trait and its types.
//! - [`settings`], [`outcome`], [`error`]: settings, results, errors.
//! - `emit`: the path and the constraints' rows at grid points ([`emit_rows`]).
//! - [`prepared`]: stages shared by both solvers; [`time_scale`];
//!   [`Solver::Auto`] (reachability, and the convex program only where the
//!   lower bound of `greatest` shows a gap or pseudo-jerk is set).
//! - `stage`, `stages`, `prune`, `lp2`, `interval`, `inscribed`, `active`:
//!   stage form, stage storage, rows that cannot bind, 2-D LP, 1-D intervals
//!   (and the rows that can bound one on an x-range), polygonal cones, the
//!   rows near binding that the convex program holds first (internal).
//! - `ra`: reachability analysis; `socp`: the convex program; `greatest`:
//!   a lower bound on every feasible duration (where it meets reachability's,
//!   the convex program may use its linear objective).
//! - [`sample`]: trajectories at a fixed rate; [`check`]: post-check and grid
//!   refinement; [`search`]: minimum feasible parameter by bisection.
mod active;
pub mod check;
pub mod closed_form;
mod cone_edge;
pub mod constraint;
pub mod constraints;
pub mod dynamics;
mod emit;
pub mod error;
pub mod form;
mod greatest;
mod inscribed;
mod interval;
mod lp2;
pub mod outcome;
pub mod path;
pub mod prepared;
mod prune;
mod ra;
pub mod sample;
pub mod search;
pub mod settings;
mod socp;
pub use socp::SocpStats;
mod stage;
mod stages;

pub use check::{check_trajectory, time_scale_checked, CheckReport, CheckedScaling};
pub use constraint::Constraint;
pub use constraints::*;
pub use dynamics::{FrameDerivs, PathDynamics, StageLoads};
pub use emit::emit_rows;
pub use error::TimeScalingError;
pub use form::{ConeRow, LinearRow, PointRows};
pub use outcome::{duration_of, Status, TimeScalingOutcome};
pub use path::{JointPath, Needs, PathPoint};
pub use prepared::{time_scale, uniform_grid, PreparedProblem};
pub use sample::{sample_trajectory, Sample, Trajectory};
pub use search::{minimum_feasible_parameter, ParameterSearch, SearchError};
pub use settings::{
    ConeHandling, Discretisation, SamplingSettings, SearchSettings, SocpObjective, Solver,
    TimeScalingSettings, MAX_END_SPEED, MAX_GRID_INTERVALS, MAX_GRID_POINTS, MAX_RATE_HZ,
    MAX_REFINEMENTS, MAX_SAMPLES,
};
