//! Thinning the dense IK solution to a modest number of spline knots.

use super::cubic::NotAKnotCubic;
use super::error::PathError;
use super::joint_path::JointPath;
use super::settings::DecimationSettings;

/// Knots chosen from a dense joint solution.
#[derive(Debug, Clone, PartialEq)]
pub struct Decimated {
    /// The knots (a subset of the dense samples, first and last included).
    pub knots: JointPath,
    /// Largest joint deviation (rad) of the not-a-knot cubic through the knots
    /// from the dense samples.
    pub max_deviation: f64,
}

/// Largest joint deviation `max_{j,i} |c(s_j)_i − q_j,i|` of the not-a-knot
/// cubic `c` through `knots` from the `dense` samples.
pub fn max_deviation(knots: &JointPath, dense: &JointPath) -> Option<f64> {
    let c = NotAKnotCubic::new(&knots.s, &knots.q)?;
    Some(
        dense
            .s
            .iter()
            .zip(&dense.q)
            .map(|(&s, q)| (c.eval(s) - q).amax())
            .fold(0.0, f64::max),
    )
}

fn subset(dense: &JointPath, idx: &[usize]) -> JointPath {
    JointPath {
        s: idx.iter().map(|&i| dense.s[i]).collect(),
        q: idx.iter().map(|&i| dense.q[i].clone()).collect(),
    }
}

/// Choose knots among the `dense` samples so that the not-a-knot cubic
/// through them stays within `settings.tolerance` of every dense sample.
///
/// Starts from `min_knots` samples spread uniformly in `s` plus the samples at
/// the `keep` fractions (e.g. the Cartesian waypoints, where the joint path may
/// have a corner), then greedily adds the worst-fitting sample until the
/// tolerance holds; more than `max_knots` knots is [`PathError::DecimationFailed`].
pub fn decimate(
    dense: &JointPath,
    keep: &[f64],
    settings: &DecimationSettings,
) -> Result<Decimated, PathError> {
    settings.validate()?;
    let n = dense.len();
    if n < 2 || dense.q.len() != n {
        return Err(PathError::TooFewWaypoints { found: n });
    }
    if dense
        .s
        .windows(2)
        .any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
    {
        return Err(PathError::InvalidArgument {
            name: "dense.s",
            value: f64::NAN,
            expected: "strictly increasing path parameters",
        });
    }
    let nearest = |s: f64| {
        let i = dense.s.partition_point(|&x| x < s).min(n - 1);
        if i > 0 && (s - dense.s[i - 1]).abs() < (dense.s[i] - s).abs() {
            i - 1
        } else {
            i
        }
    };
    let (s0, s1) = (dense.s[0], dense.s[n - 1]);
    let mut idx: Vec<usize> = vec![0, n - 1];
    let m = settings.min_knots.min(n);
    for j in 0..m {
        idx.push(nearest(s0 + (s1 - s0) * j as f64 / (m - 1).max(1) as f64));
    }
    idx.extend(keep.iter().map(|&s| nearest(s)));
    idx.sort_unstable();
    idx.dedup();

    loop {
        let knots = subset(dense, &idx);
        let c = NotAKnotCubic::new(&knots.s, &knots.q).ok_or(PathError::InvalidArgument {
            name: "dense.q",
            value: f64::NAN,
            expected: "joint samples of equal length",
        })?;
        let (worst, dev) = dense
            .s
            .iter()
            .zip(&dense.q)
            .enumerate()
            .map(|(j, (&s, q))| (j, (c.eval(s) - q).amax()))
            .fold((0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
        if !dev.is_finite() {
            return Err(PathError::NonFinite {
                what: "dense joint samples",
            });
        }
        if dev <= settings.tolerance {
            if idx.len() > settings.max_knots {
                return Err(PathError::DecimationFailed {
                    knots: idx.len(),
                    deviation: dev,
                    tolerance: settings.tolerance,
                });
            }
            return Ok(Decimated {
                knots,
                max_deviation: dev,
            });
        }
        if idx.len() >= settings.max_knots || idx.len() >= n || idx.binary_search(&worst).is_ok() {
            return Err(PathError::DecimationFailed {
                knots: idx.len(),
                deviation: dev,
                tolerance: settings.tolerance,
            });
        }
        let at = idx.partition_point(|&i| i < worst);
        idx.insert(at, worst);
    }
}
