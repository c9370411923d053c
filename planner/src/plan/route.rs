//! The joint path of a request: the Cartesian path resolved by DLS IK (joint limits,
//! 7-DOF redundancy kept away from the limits) when it is collision-free, otherwise
//! RRT-Connect from q0 to the IK solution of the goal (shortcut, smoothed, re-checked);
//! then the C² not-a-knot joint spline through the knots, re-checked densely and
//! densified where it leaves the checked polyline into a collision.

use nalgebra::{DVector, Isometry3, Matrix6xX};
use serde::Serialize;

use super::error::PlanError;
use super::goal::Request;
use super::world::SceneWorld;
use crate::path::{plan_cartesian, solve_pose, CartesianPath, JointPath, Kinematics, PathSettings};
use crate::rrt::{try_plan, JointBounds, RrtSettings};
use crate::spline::CubicSpline;

/// A kinematics with joint position bounds replaced (the scene's overrides).
pub struct BoundedKinematics<'a, K: Kinematics> {
    pub inner: &'a K,
    pub lower: DVector<f64>,
    pub upper: DVector<f64>,
}

impl<K: Kinematics> Kinematics for BoundedKinematics<'_, K> {
    fn dof(&self) -> usize {
        self.inner.dof()
    }
    fn ee_pose(&self, q: &DVector<f64>) -> Isometry3<f64> {
        self.inner.ee_pose(q)
    }
    fn ee_jacobian(&self, q: &DVector<f64>) -> Matrix6xX<f64> {
        self.inner.ee_jacobian(q)
    }
    fn lower(&self) -> &DVector<f64> {
        &self.lower
    }
    fn upper(&self) -> &DVector<f64> {
        &self.upper
    }
}

/// How the route was found.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum RouteKind {
    /// The Cartesian path itself (DLS IK), collision-free.
    Cartesian,
    /// The Cartesian path collided (`blocked_by`, at path parameter `s`); RRT-Connect.
    Rrt {
        blocked_by: String,
        blocked_at_s: f64,
        iterations: usize,
        nodes: usize,
        waypoints: usize,
        raw_length: f64,
        shortcut_length: f64,
        final_length: f64,
    },
    /// The scene's joint path.
    Joint,
}

/// A collision-free joint path on s ∈ [0, 1].
#[derive(Debug, Clone)]
pub struct Route {
    pub kind: RouteKind,
    /// The spline knots.
    pub knots: JointPath,
    pub spline: CubicSpline,
    /// The Cartesian path the joints follow (None for RRT and joint paths).
    pub cartesian: Option<CartesianPath>,
    /// Densification rounds the spline re-check needed.
    pub densified: usize,
    /// Smallest signed distance over the dense spline check, m, and the pair.
    pub min_distance: f64,
    pub closest: String,
}

/// Settings of the route search.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RouteSettings {
    pub path: PathSettings,
    pub rrt: RrtSettings,
    /// rad, largest joint-space spacing of the knots placed on RRT segments.
    pub knot_spacing: f64,
    /// Spline samples of the dense re-check (each pair checked by the motion check).
    pub check_samples: usize,
    /// Densification rounds allowed.
    pub max_densify: usize,
}

fn pair_name(closest: &Option<crate::collision::ClosestPair>) -> String {
    closest
        .as_ref()
        .map_or_else(|| "nothing".to_string(), |p| format!("{} – {}", p.a, p.b))
}

fn chord_s(points: &[DVector<f64>]) -> Vec<f64> {
    let mut s = vec![0.0];
    for w in points.windows(2) {
        let last = *s.last().unwrap_or(&0.0);
        s.push(last + (&w[1] - &w[0]).norm());
    }
    let total = *s.last().unwrap_or(&0.0);
    if total > 0.0 {
        s.iter_mut().for_each(|x| *x /= total);
    } else {
        let n = s.len().max(2) - 1;
        s = (0..=n).map(|i| i as f64 / n as f64).collect();
    }
    s
}

/// Points on the polyline through `waypoints`, equally spaced in joint-space arc length
/// at most `spacing` apart (first and last waypoint included, corners cut by less than
/// `spacing`), parameterised by chord length. Evenly spaced knots keep the spline's
/// derivatives even, so a uniform time-scaling grid resolves every piece.
fn polyline_knots(waypoints: &[DVector<f64>], spacing: f64) -> JointPath {
    let cum = chord_s(waypoints);
    let total: f64 = waypoints.windows(2).map(|w| (&w[1] - &w[0]).norm()).sum();
    let n = (total / spacing).ceil().max(1.0) as usize;
    let mut q = Vec::with_capacity(n + 1);
    let mut seg = 0;
    for k in 0..=n {
        let u = k as f64 / n as f64;
        while seg + 2 < cum.len() && cum[seg + 1] < u {
            seg += 1;
        }
        let (a, b) = (cum[seg], cum[seg + 1]);
        let t = if b > a {
            ((u - a) / (b - a)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        q.push(&waypoints[seg] + (&waypoints[seg + 1] - &waypoints[seg]) * t);
    }
    JointPath { s: chord_s(&q), q }
}

/// A chain check: `Ok((smallest distance, pair))` or `Err((where, distance, pair))` of
/// the first blocked motion.
type Checked<W> = Result<(f64, String), (W, f64, String)>;

/// Check a sequence of configurations pairwise with the dense motion check: the first
/// blocked pair (index, report) or the smallest distance and its pair.
fn check_chain(world: &SceneWorld, qs: &[DVector<f64>]) -> Result<Checked<usize>, PlanError> {
    let mut min = f64::INFINITY;
    let mut who = String::new();
    for (i, w) in qs.windows(2).enumerate() {
        let r = world.check_motion(w[0].as_slice(), w[1].as_slice())?;
        if r.min_distance < min {
            min = r.min_distance;
            who = pair_name(&r.closest);
        }
        if !r.free {
            return Ok(Err((i, r.min_distance, pair_name(&r.closest))));
        }
    }
    Ok(Ok((min, who)))
}

fn spline_of(knots: &JointPath) -> Result<CubicSpline, PlanError> {
    Ok(
        CubicSpline::not_a_knot(&knots.s, &knots.q)
            .map_err(crate::assemble::AssembleError::from)?,
    )
}

/// Dense re-check of a spline: the blocked parameter s, or the smallest distance.
fn check_spline(
    world: &SceneWorld,
    spline: &CubicSpline,
    samples: usize,
) -> Result<Checked<f64>, PlanError> {
    let n = samples.max(2);
    let qs: Vec<DVector<f64>> = (0..=n).map(|k| spline.eval(k as f64 / n as f64)).collect();
    Ok(check_chain(world, &qs)?.map_err(|(i, d, who)| (i as f64 / n as f64, d, who)))
}

fn finish(
    world: &SceneWorld,
    kind: RouteKind,
    knots: JointPath,
    cartesian: Option<CartesianPath>,
    settings: &RouteSettings,
    densify: impl Fn(usize) -> Option<JointPath>,
) -> Result<Route, PlanError> {
    let mut knots = knots;
    let mut round = 0;
    loop {
        let spline = spline_of(&knots)?;
        match check_spline(world, &spline, settings.check_samples)? {
            Ok((min_distance, closest)) => {
                return Ok(Route {
                    kind,
                    knots,
                    spline,
                    cartesian,
                    densified: round,
                    min_distance,
                    closest,
                })
            }
            Err((s, distance, who)) => {
                round += 1;
                match (round <= settings.max_densify)
                    .then(|| densify(round))
                    .flatten()
                {
                    Some(k) => knots = k,
                    None => {
                        let (a, b) = who.split_once(" – ").unwrap_or((&who, ""));
                        return Err(PlanError::SplineCollides {
                            rounds: round - 1,
                            a: a.to_string(),
                            b: b.to_string(),
                            distance,
                            s,
                        });
                    }
                }
            }
        }
    }
}

fn free_or<F>(world: &SceneWorld, q: &DVector<f64>, err: F) -> Result<(), PlanError>
where
    F: FnOnce(String, String, f64) -> PlanError,
{
    let r = world.check(q.as_slice())?;
    if r.in_collision {
        let (a, b) = r
            .closest
            .map_or((String::new(), String::new()), |p| (p.a, p.b));
        return Err(err(a, b, r.min_distance));
    }
    Ok(())
}

/// The capture leg of a grasp goal ([`super::goal::capture_leg`]) and the world it is
/// checked in (the gripper may touch the handle).
pub struct CaptureLeg<'w, 'm> {
    pub path: CartesianPath,
    pub world: &'w SceneWorld<'m>,
}

/// Why the capture leg from the goal configuration `q` is blocked (None: it is free):
/// the leg resolved by the same DLS IK from `q`, checked like a route.
fn leg_blocked<K: Kinematics>(
    kin: &BoundedKinematics<K>,
    leg: &CaptureLeg,
    q: &DVector<f64>,
    ps: &PathSettings,
) -> Result<Option<String>, PlanError> {
    let mut ps = ps.clone();
    ps.ik.task = crate::path::TaskSpace::Pose;
    let plan = match plan_cartesian(kin, &leg.path, q, &ps, None) {
        Ok(p) => p,
        Err(e) => return Ok(Some(format!("not trackable from there ({e})"))),
    };
    Ok(match check_chain(leg.world, &plan.dense.q)? {
        Ok(_) => None,
        Err((i, d, who)) => Some(format!(
            "{who} at {d:.3} m at {:.0} % of the leg",
            100.0 * plan.dense.s[i]
        )),
    })
}

/// Number of IK seeds tried for a goal configuration whose capture leg is free.
const CAPTURE_GOAL_SEEDS: usize = 400;
/// Free candidates collected before the one nearest q0 is taken.
const CAPTURE_GOAL_CANDIDATES: usize = 8;

/// A goal configuration for `goal_pose` that is collision-free and from which the
/// capture leg is free: IK from seeds drawn uniformly within the joint bounds
/// (deterministic, `seed`), the free candidate nearest `q0` in joint space.
fn capture_goal<K: Kinematics>(
    kin: &BoundedKinematics<K>,
    world: &SceneWorld,
    leg: &CaptureLeg,
    goal_pose: &Isometry3<f64>,
    q0: &DVector<f64>,
    ps: &PathSettings,
    seed: u64,
) -> Result<DVector<f64>, PlanError> {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed ^ 0xCA97_u64);
    let mut best: Option<(f64, DVector<f64>)> = None;
    let mut found = 0;
    let mut last = "no IK solution free of collisions".to_string();
    for _ in 0..CAPTURE_GOAL_SEEDS {
        let start = DVector::from_iterator(
            q0.len(),
            (0..q0.len()).map(|j| {
                let lo = kin.lower[j].max(-std::f64::consts::PI);
                let hi = kin.upper[j].min(std::f64::consts::PI);
                if hi > lo {
                    rng.gen_range(lo..hi)
                } else {
                    lo
                }
            }),
        );
        let Ok(sol) = solve_pose(kin, goal_pose, &start, &ps.ik, None) else {
            continue;
        };
        if world.check(sol.q.as_slice())?.in_collision {
            continue;
        }
        if let Some(why) = leg_blocked(kin, leg, &sol.q, ps)? {
            last = why;
            continue;
        }
        let d = (&sol.q - q0).norm();
        if best.as_ref().is_none_or(|(b, _)| d < *b) {
            best = Some((d, sol.q));
        }
        found += 1;
        if found >= CAPTURE_GOAL_CANDIDATES {
            break;
        }
    }
    best.map(|(_, q)| q).ok_or_else(|| PlanError::Unsupported {
        what: "task.goal (grasp)".into(),
        message: format!(
            "the capture leg (the straight EE approach from the standoff pose to the handle, \
             driven by the visual servo after the plan) collides from every goal configuration \
             tried ({CAPTURE_GOAL_SEEDS} IK seeds; last: {last}); move the obstacle, change \
             task.goal.standoff or the handle's approach direction"
        ),
    })
}

/// Find the route of `request` from `q0`; with a capture leg, the goal configuration
/// is one from which the leg is free too.
pub fn route<K: Kinematics>(
    kin: &BoundedKinematics<K>,
    world: &SceneWorld,
    request: &Request,
    q0: &DVector<f64>,
    settings: &RouteSettings,
    capture: Option<&CaptureLeg>,
) -> Result<Route, PlanError> {
    let clearance = world.world.clearance();
    free_or(world, q0, |a, b, distance| PlanError::StartInCollision {
        a,
        b,
        distance,
        clearance,
    })?;
    let (path, task) = match request {
        Request::Joint { waypoints } => {
            let knots = JointPath {
                s: chord_s(waypoints),
                q: waypoints.clone(),
            };
            if let Err((i, d, who)) = check_chain(world, waypoints)? {
                return Err(PlanError::Unsupported {
                    what: "task.goal (joint path)".into(),
                    message: format!(
                        "segment {i} -> {} collides ({who} at {d:.4} m, clearance {clearance} m)",
                        i + 1
                    ),
                });
            }
            let wp = waypoints.clone();
            return finish(
                world,
                RouteKind::Joint,
                knots,
                None,
                settings,
                move |round| Some(polyline_knots(&wp, 0.2 / round as f64)),
            );
        }
        Request::Cartesian { path, task } => (path, *task),
    };
    let mut ps = settings.path.clone();
    ps.ik.task = task;
    let goal_pose = path.pose(1.0);
    let straight = plan_cartesian(kin, path, q0, &ps, None);
    let end_blocked = |q: &DVector<f64>| -> Result<Option<String>, PlanError> {
        match capture {
            Some(leg) => leg_blocked(kin, leg, q, &ps),
            None => Ok(None),
        }
    };
    let other_goal =
        |leg: &CaptureLeg| capture_goal(kin, world, leg, &goal_pose, q0, &ps, settings.rrt.seed);
    let goal_q = match &straight {
        Ok(plan) => {
            let end = plan.dense.q.last().cloned().unwrap_or_else(|| q0.clone());
            let leg_block = end_blocked(&end)?;
            match (check_chain(world, &plan.dense.q)?, leg_block) {
                (Err((i, _, who)), None) => (end, Some((who, plan.dense.s[i]))),
                (chain, Some(why)) => {
                    let q = other_goal(capture.expect("blocked only with a leg"))?;
                    let s = chain.err().map_or(1.0, |(i, _, _)| plan.dense.s[i]);
                    (
                        q,
                        Some((
                            format!("the capture leg from the straight path's end ({why})"),
                            s,
                        )),
                    )
                }
                (Ok(_), None) => {
                    let dense = plan.dense.clone();
                    return finish(
                        world,
                        RouteKind::Cartesian,
                        plan.knots.clone(),
                        Some(path.clone()),
                        settings,
                        // the dense IK samples were checked: use them all as knots
                        move |round| (round == 1).then(|| dense.clone()),
                    );
                }
            }
        }
        Err(_) => {
            // The straight path is not trackable (joint limits, singularity): try the
            // goal pose alone, then a sampled path to it.
            let sol =
                solve_pose(kin, &goal_pose, q0, &ps.ik, None).map_err(|e| PlanError::Path {
                    what: "goal unreachable".into(),
                    source: e,
                })?;
            match (capture, end_blocked(&sol.q)?) {
                (Some(leg), Some(why)) => {
                    let q = other_goal(leg)?;
                    (q, Some((format!("the capture leg ({why})"), 1.0)))
                }
                _ => (sol.q, None),
            }
        }
    };
    let (blocked_by, blocked_at_s) = goal_q
        .1
        .clone()
        .unwrap_or_else(|| ("the IK of the straight path".to_string(), 0.0));
    let goal_q = goal_q.0;
    free_or(world, &goal_q, |a, b, distance| {
        PlanError::GoalInCollision {
            a,
            b,
            distance,
            clearance,
            q: goal_q.as_slice().to_vec(),
        }
    })?;
    let bounds = JointBounds {
        lower: kin.lower.as_slice().to_vec(),
        upper: kin.upper.as_slice().to_vec(),
    };
    let rrt = try_plan(
        q0.as_slice(),
        goal_q.as_slice(),
        &bounds,
        &settings.rrt,
        |q| world.check(q).map(|r| !r.in_collision),
        |a, b| world.check_motion(a, b).map(|r| r.free),
    )?;
    let waypoints: Vec<DVector<f64>> = rrt
        .waypoints
        .iter()
        .map(|w| DVector::from_column_slice(w))
        .collect();
    let kind = RouteKind::Rrt {
        blocked_by,
        blocked_at_s,
        iterations: rrt.iterations,
        nodes: rrt.nodes,
        waypoints: waypoints.len(),
        raw_length: rrt.raw_length,
        shortcut_length: rrt.shortcut_length,
        final_length: crate::rrt::path_length(&rrt.waypoints),
    };
    let spacing = settings.knot_spacing;
    let knots = polyline_knots(&waypoints, spacing);
    finish(world, kind, knots, None, settings, move |round| {
        Some(polyline_knots(&waypoints, spacing / (1u32 << round) as f64))
    })
}
