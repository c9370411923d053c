//! A lower bound on the duration of every feasible profile, from the
//! largest ṡ² each grid point can have; where it meets reachability's
//! duration, reachability's greedy profile is the greatest feasible one and
//! minimises the duration Σ 2Δ_k/(√b_k + √b_{k+1}) and maximises Σ w_k b_k
//! (w_k > 0) alike — both objectives are strictly monotone in every b_k.
//!
//! Let next_k(x) = min(max K_{k+1}, x + 2Δ_k·u_hi(x)) be the largest ṡ² at
//! k+1 reachable from ṡ² = x at k (u_hi(x) the largest s̈ stage k admits
//! at x, K_{k+1} reachability's controllable set). Every feasible profile
//! has b_k ≤ M_k with M_0 = b_0 and M_{k+1} = max of next_k over
//! [min K_k, M_k], so its duration is at least that of M (the duration
//! falls as any b_k rises). u_hi is concave (the upper end of a convex
//! set's slices), hence so is next_k: it is nondecreasing left of M_k —
//! and M_{k+1} = next_k(M_k), the greedy step — iff the step is capped by
//! max K_{k+1} or its left derivative 1 + 2Δ_k·u_hi′(M_k⁻) is ≥ 0. Else the
//! maximum is found by golden-section search and bounded from above by the
//! tangent at an end of the last bracket.
//!
//! For a linear row au·u + ax·x ≤ r (au > 0) that sets u_hi, u_hi′ = −ax/au,
//! so the greedy step is the maximum iff ax ≤ au/(2Δ): in (b_k, b_{k+1}) the
//! row does not have both coefficients positive (the rows that break the
//! lattice property of the feasible set, here only where they bind).
//! Measured exceptions are acceleration rows of a joint with q′ ≈ 0 on the
//! velocity limit curve (q″b ≤ α): there the duration's minimiser may trade
//! ṡ² at one point for more at the next, and reachability's duration exceeds
//! the convex optimum (by 9e-5 relative on the 7-DOF bench path at N = 100,
//! 2e-8 at N = 1000).
//!
//! Pseudo-jerk couples three points and is outside this argument.
use super::interval::u_interval;
use super::outcome::duration_of;
use super::prepared::PreparedProblem;
use super::ra::stage_rows;
use super::stage::{HalfPlane, StageCone};
use super::stages::Stages;

/// Two candidate ends of u_hi closer than this (relative) are a tie.
const TIE: f64 = 1e-12;

/// u_hi(x) over `rows` and `cones` and its left derivative u_hi′(x⁻):
/// among the rows and cones whose upper end is the smallest (ties within
/// [`TIE`]), the largest slope. None where no row bounds u from above, or a
/// cone is at its tip (its derivative is unbounded there).
pub(crate) fn u_hi_left_slope(
    rows: &[HalfPlane],
    cones: &[StageCone],
    x: f64,
) -> Option<(f64, f64)> {
    let mut best: Option<(f64, f64)> = None;
    let mut take = |v: f64, slope: f64| {
        best = Some(match best {
            None => (v, slope),
            Some((bv, bs)) => {
                if (v - bv).abs() <= TIE * (1.0 + v.abs().max(bv.abs())) {
                    (bv.min(v), bs.max(slope))
                } else if v < bv {
                    (v, slope)
                } else {
                    (bv, bs)
                }
            }
        });
    };
    for h in rows {
        // As in `u_interval`: |au| < 1e-13 is a row on x alone.
        if h.au >= 1e-13 {
            take((h.r - h.ax * x) / h.au, -h.ax / h.au);
        }
    }
    for c in cones {
        let ga2 = c.ga2;
        if ga2 < 1e-24 {
            continue;
        }
        // u ∈ u0 ± w, u0 = −ga·h/‖ga‖², w = √(d² − ‖h⊥‖²)/‖ga‖, h = gb·x + gc:
        // u0′ = −ga·gb/‖ga‖², w′ = −(h⊥·gb)/(‖ga‖²·w).
        let h = c.gb * x + c.gc;
        let gh = c.ga.dot(&h);
        let hperp = h - c.ga * (gh / ga2);
        let disc = c.bound * c.bound - hperp.norm_squared();
        if disc <= 0.0 {
            return None;
        }
        let w = disc.sqrt() / c.ga_norm;
        let du0 = -c.ga.dot(&c.gb) / ga2;
        let dw = -hperp.dot(&c.gb) / (ga2 * w);
        take(-gh / ga2 + w, du0 + dw);
    }
    best
}

/// An upper bound on max next_k over [lo, hi] (`cap` = max K_{k+1}).
fn step_max(rows: &[HalfPlane], cones: &[StageCone], t: f64, cap: f64, lo: f64, hi: f64) -> f64 {
    // g(x) = x + t·u_hi(x) (concave) and its left derivative.
    let g = |x: f64| u_hi_left_slope(rows, cones, x).map(|(u, s)| (x + t * u, 1.0 + t * s));
    let Some((gh, sh)) = g(hi) else { return cap };
    if gh >= cap {
        return cap;
    }
    if sh >= 0.0 {
        return gh;
    }
    // The maximum is left of hi: golden-section search on [lo, hi].
    let r = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (lo.min(hi), hi);
    let val = |x: f64| g(x).map_or(f64::INFINITY, |v| v.0);
    let (mut c, mut d) = (b - r * (b - a), a + r * (b - a));
    let (mut fc, mut fd) = (val(c), val(d));
    for _ in 0..200 {
        if b - a <= 1e-15 * (1.0 + b.abs()) {
            break;
        }
        if fc >= fd {
            b = d;
            d = c;
            fd = fc;
            c = b - r * (b - a);
            fc = val(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + r * (b - a);
            fd = val(d);
        }
    }
    // Concave: g(y) ≤ g(a) + g′(a)(y − a) for every y; the maximum lies in
    // [a, b] (or at lo), so it is at most g(a) + |g′(a)|·(b − a), and the
    // same at b.
    let bound = |x: f64| g(x).map_or(f64::INFINITY, |(v, s)| v + s.abs() * (b - a));
    cap.min(bound(a).min(bound(b)).max(gh))
}

/// A lower bound on the duration of every profile feasible on `stages`
/// (the duration of the largest ṡ² each point can have), with `kset`
/// reachability's controllable sets; −∞ if they are missing.
pub(crate) fn duration_lower_bound(
    p: &PreparedProblem,
    stages: &Stages,
    kset: &[(f64, f64)],
) -> f64 {
    let n = stages.len() - 1;
    if kset.len() != n + 1 {
        return f64::NEG_INFINITY;
    }
    let mut poly = Vec::new();
    let mut top = vec![0.0; n + 1];
    top[0] = p.settings.sd_start.powi(2);
    for k in 0..n {
        let (rows, cones) = stage_rows(p, stages, k, &mut poly);
        let t = 2.0 * stages[k].delta;
        let cap = kset[k + 1].1;
        // The greedy step of `solve_ra` (the same u_hi), then the search
        // where the step falls as ṡ² rises.
        let it = u_interval(rows, &[], cones, top[k]);
        let greedy = (top[k] + t * it.hi).min(cap);
        top[k + 1] = if greedy >= cap {
            cap
        } else {
            step_max(rows, cones, t, cap, kset[k].0, top[k]).max(greedy)
        };
    }
    duration_of(&p.grid, &top)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn the_step_maximum_is_the_greedy_step_unless_the_binding_row_falls_steeply() {
        let t = 0.02; // 2Δ
                      // u ≤ 1 − 10x: g = x + t(1 − 10x) = 0.02 + 0.8x, rising: max at hi.
        let mild = HalfPlane::new(1.0, 10.0, 1.0, 0, 0);
        let g = |x: f64| x + t * (1.0 - 10.0 * x);
        assert!((step_max(&[mild], &[], t, 10.0, 0.0, 0.05) - g(0.05)).abs() < 1e-15);
        // u ≤ 1 − 100x and u ≤ 0.5: g = min(x + 0.01, 0.02 − x), max at
        // x = 0.005 (0.015), below g at hi = 0.05 ... no: g(0.05) = −0.03.
        let steep = HalfPlane::new(1.0, 100.0, 1.0, 0, 0);
        let flat = HalfPlane::new(1.0, 0.0, 0.5, 0, 0);
        let m = step_max(&[steep, flat], &[], t, 10.0, 0.0, 0.05);
        assert!((m - 0.015).abs() < 1e-12, "{m}");
        // Capped by K_{k+1}.
        assert_eq!(step_max(&[mild], &[], t, 0.01, 0.0, 0.05), 0.01);
    }

    #[test]
    fn a_cone_slope_matches_a_finite_difference() {
        // ‖(u + 0.3x, 2x − 1)‖ ≤ 1 around x = 0.4.
        let c = StageCone::new(
            (
                Vector3::new(1.0, 0.0, 0.0),
                Vector3::new(0.3, 2.0, 0.0),
                Vector3::new(0.0, -1.0, 0.0),
            ),
            2,
            1.0,
            0,
            0,
        );
        let (x, h) = (0.4, 1e-6);
        let (u, s) = u_hi_left_slope(&[], &[c], x).unwrap();
        let (u2, _) = u_hi_left_slope(&[], &[c], x + h).unwrap();
        let (u1, _) = u_hi_left_slope(&[], &[c], x - h).unwrap();
        // u_hi = −0.3x + √(1 − (2x − 1)²)
        assert!((u - (-0.3 * x + (1.0 - (2.0 * x - 1.0f64).powi(2)).sqrt())).abs() < 1e-12);
        assert!((s - (u2 - u1) / (2.0 * h)).abs() < 1e-6, "{s}");
    }
}
