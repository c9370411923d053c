//! RRT-Connect (Kuffner & LaValle 2000) in joint space, generic over validity closures.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::error::RrtError;
use super::postprocess::{first_invalid_segment, path_length, shortcut, smooth_pass};
use super::settings::RrtSettings;
use super::tree::{distance, Tree};

/// Joint limits, rad (m for prismatic joints).
#[derive(Debug, Clone, PartialEq)]
pub struct JointBounds {
    pub lower: Vec<f64>,
    pub upper: Vec<f64>,
}

/// A planned joint-space path and how it was obtained.
#[derive(Debug, Clone, PartialEq)]
pub struct RrtPath {
    /// Waypoints from start to goal (both exact), shortcut, smoothed and re-checked.
    pub waypoints: Vec<Vec<f64>>,
    /// Iterations used (0 when the straight motion was valid).
    pub iterations: usize,
    /// Nodes in both trees.
    pub nodes: usize,
    /// rad, length of the raw tree path.
    pub raw_length: f64,
    /// rad, length after shortcutting.
    pub shortcut_length: f64,
}

enum Extend {
    Trapped,
    Advanced(usize),
    Reached(usize),
}

fn steer(from: &[f64], to: &[f64], step: f64) -> (Vec<f64>, bool) {
    let d = distance(from, to);
    if d <= step {
        (to.to_vec(), true)
    } else {
        let t = step / d;
        (
            from.iter().zip(to).map(|(a, b)| a + t * (b - a)).collect(),
            false,
        )
    }
}

fn extend<V, M>(tree: &mut Tree, q: &[f64], step: f64, valid: &mut V, motion: &mut M) -> Extend
where
    V: FnMut(&[f64]) -> bool,
    M: FnMut(&[f64], &[f64]) -> bool,
{
    let near = tree.nearest(q);
    let (q_new, reached) = steer(tree.node(near), q, step);
    if !valid(&q_new) || !motion(tree.node(near), &q_new) {
        return Extend::Trapped;
    }
    let i = tree.push(q_new, near);
    if reached {
        Extend::Reached(i)
    } else {
        Extend::Advanced(i)
    }
}

fn check_inputs(start: &[f64], goal: &[f64], bounds: &JointBounds) -> Result<(), RrtError> {
    let n = start.len();
    if goal.len() != n || bounds.lower.len() != n || bounds.upper.len() != n {
        return Err(RrtError::Dimension {
            start: n,
            goal: goal.len(),
            bounds: bounds.lower.len().min(bounds.upper.len()),
        });
    }
    for j in 0..n {
        let (lo, hi) = (bounds.lower[j], bounds.upper[j]);
        if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
            return Err(RrtError::Bounds {
                joint: j,
                lower: lo,
                upper: hi,
            });
        }
    }
    for (which, q) in [("start", start), ("goal", goal)] {
        if let Some(joint) = (0..n).find(|&j| !(q[j] >= bounds.lower[j] && q[j] <= bounds.upper[j]))
        {
            return Err(RrtError::OutOfBounds {
                which,
                q: q.to_vec(),
                joint,
            });
        }
    }
    Ok(())
}

/// Plan a joint-space path from `start` to `goal` within `bounds`.
///
/// `valid(q)` says whether a configuration is allowed (collision-free with clearance);
/// `motion_valid(a, b)` whether the straight joint-space motion a -> b is (e.g.
/// [`crate::collision::CollisionWorld::check_motion`]). If the straight motion is valid it
/// is returned at once; otherwise RRT-Connect runs for at most `settings.max_iterations`
/// samples, then the path is shortcut, smoothed and re-checked. Deterministic for a seed.
pub fn plan<V, M>(
    start: &[f64],
    goal: &[f64],
    bounds: &JointBounds,
    settings: &RrtSettings,
    mut valid: V,
    mut motion_valid: M,
) -> Result<RrtPath, RrtError>
where
    V: FnMut(&[f64]) -> bool,
    M: FnMut(&[f64], &[f64]) -> bool,
{
    settings.validate()?;
    check_inputs(start, goal, bounds)?;
    for (which, q) in [("start", start), ("goal", goal)] {
        if !valid(q) {
            return Err(RrtError::InvalidEndpoint {
                which,
                q: q.to_vec(),
            });
        }
    }
    if motion_valid(start, goal) {
        let l = distance(start, goal);
        return Ok(RrtPath {
            waypoints: vec![start.to_vec(), goal.to_vec()],
            iterations: 0,
            nodes: 2,
            raw_length: l,
            shortcut_length: l,
        });
    }
    let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
    let mut trees = [Tree::new(start.to_vec()), Tree::new(goal.to_vec())];
    // which of trees[0]/[1] is the start tree: flips on every swap
    let mut start_is_first = true;
    let mut closest = (start.to_vec(), distance(start, goal));
    let n = start.len();
    let mut sample = vec![0.0; n];
    for it in 1..=settings.max_iterations {
        for (j, s) in sample.iter_mut().enumerate() {
            let u: f64 = rng.gen();
            *s = bounds.lower[j] + u * (bounds.upper[j] - bounds.lower[j]);
        }
        let [ta, tb] = &mut trees;
        if let Extend::Advanced(i) | Extend::Reached(i) =
            extend(ta, &sample, settings.step, &mut valid, &mut motion_valid)
        {
            let q_new = ta.node(i).to_vec();
            if start_is_first {
                let d = distance(&q_new, goal);
                if d < closest.1 {
                    closest = (q_new.clone(), d);
                }
            }
            // connect the other tree towards q_new
            let reached = loop {
                match extend(tb, &q_new, settings.step, &mut valid, &mut motion_valid) {
                    Extend::Advanced(k) => {
                        if !start_is_first {
                            let d = distance(tb.node(k), goal);
                            if d < closest.1 {
                                closest = (tb.node(k).to_vec(), d);
                            }
                        }
                    }
                    Extend::Reached(k) => break Some(k),
                    Extend::Trapped => break None,
                }
            };
            if let Some(k) = reached {
                let mut pa = ta.path_to(i);
                let mut pb = tb.path_to(k);
                pb.pop(); // q_new is in both
                pb.reverse();
                pa.extend(pb);
                if !start_is_first {
                    pa.reverse();
                }
                let nodes = trees[0].len() + trees[1].len();
                return finish(
                    pa,
                    it,
                    nodes,
                    settings,
                    &mut rng,
                    &mut valid,
                    &mut motion_valid,
                );
            }
        }
        trees.swap(0, 1);
        start_is_first = !start_is_first;
    }
    Err(RrtError::NoPath {
        iterations: settings.max_iterations,
        nodes: trees[0].len() + trees[1].len(),
        closest: closest.0,
        distance: closest.1,
    })
}

/// [`plan`] with fallible checks (e.g. closures around
/// [`crate::collision::CollisionWorld::check_motion`]): the first check error aborts the
/// search (every later check answers "invalid") and is returned as [`RrtError::Check`].
pub fn try_plan<V, M, E>(
    start: &[f64],
    goal: &[f64],
    bounds: &JointBounds,
    settings: &RrtSettings,
    mut valid: V,
    mut motion_valid: M,
) -> Result<RrtPath, RrtError>
where
    V: FnMut(&[f64]) -> Result<bool, E>,
    M: FnMut(&[f64], &[f64]) -> Result<bool, E>,
    E: std::fmt::Display,
{
    let first_error: std::cell::RefCell<Option<String>> = std::cell::RefCell::new(None);
    let record = |r: Result<bool, E>| match r {
        Ok(b) => b,
        Err(e) => {
            first_error
                .borrow_mut()
                .get_or_insert_with(|| e.to_string());
            false
        }
    };
    let result = plan(
        start,
        goal,
        bounds,
        settings,
        |q| first_error.borrow().is_none() && record(valid(q)),
        |a, b| first_error.borrow().is_none() && record(motion_valid(a, b)),
    );
    match first_error.into_inner() {
        Some(message) => Err(RrtError::Check { message }),
        None => result,
    }
}

fn finish<V, M>(
    raw: Vec<Vec<f64>>,
    iterations: usize,
    nodes: usize,
    settings: &RrtSettings,
    rng: &mut ChaCha8Rng,
    valid: &mut V,
    motion_valid: &mut M,
) -> Result<RrtPath, RrtError>
where
    V: FnMut(&[f64]) -> bool,
    M: FnMut(&[f64], &[f64]) -> bool,
{
    let raw_length = path_length(&raw);
    let short = shortcut(&raw, settings.shortcut_attempts, rng, motion_valid);
    let shortcut_length = path_length(&short);
    let mut smooth = short.clone();
    for _ in 0..settings.smoothing_passes {
        smooth = smooth_pass(&smooth, motion_valid);
    }
    // re-check the result; fall back stage by stage (each was built from checked parts)
    let waypoints = if first_invalid_segment(&smooth, valid, motion_valid).is_none() {
        smooth
    } else if first_invalid_segment(&short, valid, motion_valid).is_none() {
        short
    } else if let Some(segment) = first_invalid_segment(&raw, valid, motion_valid) {
        return Err(RrtError::RecheckFailed {
            stage: "raw",
            segment,
        });
    } else {
        raw
    };
    Ok(RrtPath {
        waypoints,
        iterations,
        nodes,
        raw_length,
        shortcut_length,
    })
}
