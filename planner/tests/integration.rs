//! The integration tests of popup-planner as one test binary: each module is
//! one file of this folder. Apart, 20 binaries each compiled and linked
//! the crate's inlined dependencies again, the larger part of a cold
//! `cargo test --release` (issue 16). One file's tests:
//! `cargo test --release -p popup-planner --test integration <file>::`.
//! A file left out of the list below would not run: the workspace's
//! `tests/integration_modules.rs` fails then.

#[path = "assemble_wrinkling.rs"]
mod assemble_wrinkling;
#[path = "base_reaction.rs"]
mod base_reaction;
#[path = "collision_world.rs"]
mod collision_world;
#[path = "compensation_inertial.rs"]
mod compensation_inertial;
#[path = "path_cartesian.rs"]
mod path_cartesian;
#[path = "path_ik.rs"]
mod path_ik;
#[path = "path_trapezoid.rs"]
mod path_trapezoid;
#[path = "plan_scene.rs"]
mod plan_scene;
#[path = "rrt_point2d.rs"]
mod rrt_point2d;
#[path = "rrt_with_collision.rs"]
mod rrt_with_collision;
#[path = "socp_robust.rs"]
mod socp_robust;
#[path = "timescale_analytic.rs"]
mod timescale_analytic;
#[path = "timescale_auto.rs"]
mod timescale_auto;
#[path = "timescale_crosscheck.rs"]
mod timescale_crosscheck;
#[path = "timescale_dynamics.rs"]
mod timescale_dynamics;
#[path = "timescale_hardening.rs"]
mod timescale_hardening;
#[path = "timescale_sampling.rs"]
mod timescale_sampling;
#[path = "timescale_search.rs"]
mod timescale_search;
#[path = "timescale_spline.rs"]
mod timescale_spline;
#[path = "timescale_toppra.rs"]
mod timescale_toppra;
