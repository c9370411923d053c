//! Path post-processing: random and greedy shortcutting, corner-cutting smoothing and
//! the final re-check. Every new segment is checked with the motion-validity closure.

use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::tree::distance;

/// Total Euclidean joint-space length of a polyline path.
pub fn path_length(path: &[Vec<f64>]) -> f64 {
    path.windows(2).map(|w| distance(&w[0], &w[1])).sum()
}

/// Shortcut `path`: first a greedy pass (from each kept waypoint jump to the farthest
/// later waypoint reachable in one valid motion), then `attempts` random shortcuts
/// between points on two random segments. The ends are kept exactly.
pub fn shortcut<M>(
    path: &[Vec<f64>],
    attempts: usize,
    rng: &mut ChaCha8Rng,
    motion_valid: &mut M,
) -> Vec<Vec<f64>>
where
    M: FnMut(&[f64], &[f64]) -> bool,
{
    if path.len() <= 2 {
        return path.to_vec();
    }
    // greedy pass
    let mut out = vec![path[0].clone()];
    let mut i = 0;
    while i < path.len() - 1 {
        let mut j = path.len() - 1;
        while j > i + 1 && !motion_valid(&path[i], &path[j]) {
            j -= 1;
        }
        out.push(path[j].clone());
        i = j;
    }
    // random pass: connect a point on segment a to a point on segment b > a
    for _ in 0..attempts {
        if out.len() <= 2 {
            break;
        }
        let n_seg = out.len() - 1;
        let a = rng.gen_range(0..n_seg);
        let b = rng.gen_range(0..n_seg);
        let (a, b) = (a.min(b), a.max(b));
        let (ta, tb): (f64, f64) = (rng.gen(), rng.gen());
        if a == b {
            continue;
        }
        let pa = lerp(&out[a], &out[a + 1], ta);
        let pb = lerp(&out[b], &out[b + 1], tb);
        let old =
            distance(&pa, &out[a + 1]) + path_length(&out[a + 1..=b]) + distance(&out[b], &pb);
        if distance(&pa, &pb) + 1e-12 >= old {
            continue;
        }
        if motion_valid(&pa, &pb) {
            let mut next = out[..=a].to_vec();
            next.push(pa);
            next.push(pb);
            next.extend_from_slice(&out[b + 1..]);
            dedup(&mut next);
            out = next;
        }
    }
    out
}

/// One corner-cutting pass (Chaikin): every interior waypoint p_i is replaced by the
/// points at a quarter of the way to its neighbours, where the new segment between them
/// is valid. The pieces kept lie on already valid segments.
pub fn smooth_pass<M>(path: &[Vec<f64>], motion_valid: &mut M) -> Vec<Vec<f64>>
where
    M: FnMut(&[f64], &[f64]) -> bool,
{
    if path.len() <= 2 {
        return path.to_vec();
    }
    let mut out = vec![path[0].clone()];
    for i in 1..path.len() - 1 {
        let a = lerp(&path[i], &path[i - 1], 0.25);
        let b = lerp(&path[i], &path[i + 1], 0.25);
        if motion_valid(&a, &b) {
            out.push(a);
            out.push(b);
        } else {
            out.push(path[i].clone());
        }
    }
    out.push(path[path.len() - 1].clone());
    dedup(&mut out);
    out
}

/// Index of the first segment of `path` failing `motion_valid`, or a failing waypoint.
pub fn first_invalid_segment<V, M>(
    path: &[Vec<f64>],
    valid: &mut V,
    motion_valid: &mut M,
) -> Option<usize>
where
    V: FnMut(&[f64]) -> bool,
    M: FnMut(&[f64], &[f64]) -> bool,
{
    if let Some(i) = path.iter().position(|q| !valid(q)) {
        return Some(i.saturating_sub(1));
    }
    path.windows(2).position(|w| !motion_valid(&w[0], &w[1]))
}

/// Largest turning angle (rad) between consecutive segments.
pub fn max_turn_angle(path: &[Vec<f64>]) -> f64 {
    path.windows(3)
        .map(|w| {
            let u: Vec<f64> = w[1].iter().zip(&w[0]).map(|(a, b)| a - b).collect();
            let v: Vec<f64> = w[2].iter().zip(&w[1]).map(|(a, b)| a - b).collect();
            let dot: f64 = u.iter().zip(&v).map(|(a, b)| a * b).sum();
            let nu = u.iter().map(|x| x * x).sum::<f64>().sqrt();
            let nv = v.iter().map(|x| x * x).sum::<f64>().sqrt();
            if nu == 0.0 || nv == 0.0 {
                0.0
            } else {
                (dot / (nu * nv)).clamp(-1.0, 1.0).acos()
            }
        })
        .fold(0.0, f64::max)
}

pub(crate) fn lerp(a: &[f64], b: &[f64], t: f64) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x + t * (y - x)).collect()
}

fn dedup(path: &mut Vec<Vec<f64>>) {
    path.dedup_by(|b, a| distance(a, b) < 1e-12);
}
