//! Reachability analysis (Pham & Pham 2018, TOPP-RA): backward controllable
//! sets K_k = {x : ∃u, (u, x) ∈ Ω_k, x + 2Δ_k u ∈ K_{k+1}}, then the greedy
//! forward pass u_k = max admissible.
//!
//! Cones are handled exactly, or by an inscribed polygon (conservative).
//! Each stage's set is searched from the ends of its box
//! ([`super::cone_edge::stage_interval`]: the roots of the pairs of bounds
//! that empty the u-interval at fixed x; ~1.2 scans of the rows per stage,
//! where the pair of 2-variable LPs of TOPP-RA took 1.2× as long on the
//! 7-DOF path). Where that finds no interval or stops on rounding, the LPs
//! over the linear rows bracket the x-interval (and name the constraint
//! that empties the stage), and with cones the same search, or a
//! bracketing one, runs inside it.
//! Pseudo-jerk couples stages and is ignored here (a warning is returned).
use super::cone_edge::{edge_from, stage_interval, Edge};
use super::inscribed::inscribed_polygon;
use super::interval::{rows_on_with, scan, u_interval, UInterval};
use super::lp2::{maximise, Lp};
use super::outcome::{duration_of, Status, TimeScalingOutcome};
use super::prepared::PreparedProblem;
use super::settings::ConeHandling;
use super::stage::{HalfPlane, StageCone, SRC_NEXT, X_BIG};
use super::stages::Stages;

const FEAS_TOL: f64 = 1e-9;
/// The upper end of K_k is searched for from the end of K_{k+1} plus its
/// last change plus this share of it ([`stage_interval`]): 1e-2 took the
/// fewest scans on the space arm (a solve took 1.08 ms at 1e-4, 0.90 at
/// 1e-3, 0.88 at 1e-2, 0.94 at 1e-1, when it was chosen).
const GUESS_REL: f64 = 1e-2;

fn next_rows(delta: f64, k: (f64, f64), out: &mut Vec<HalfPlane>) {
    let t = 2.0 * delta;
    out.push(HalfPlane::new(t, 1.0, k.1, SRC_NEXT, 1));
    out.push(HalfPlane::new(-t, -1.0, -k.0, SRC_NEXT, 0));
}

/// The feasible point next to the boundary of the feasible set between a
/// feasible x `good` and an infeasible x `bad` (within 1e-14 relative, as a
/// bisection would stop), with `at(x)` = (feasible, a continuous measure of
/// it, ≥ 0 where feasible) and `fg`, `fb` its measures at the two ends.
///
/// Regula falsi with the Illinois modification (the measure at an end kept
/// twice in a row is halved), falling back to bisection where the measures
/// are not finite or the secant leaves the bracket: ~8 evaluations where
/// bisection took ~45.
fn boundary(
    mut good: f64,
    mut bad: f64,
    mut fg: f64,
    mut fb: f64,
    at: &dyn Fn(f64) -> (bool, f64),
) -> f64 {
    // Which end the previous step replaced (1 good, −1 bad).
    let mut side = 0i8;
    for _ in 0..200 {
        if (bad - good).abs() <= 1e-14 * (1.0 + good.abs()) {
            break;
        }
        let mid = 0.5 * (good + bad);
        let (lo, hi) = (good.min(bad), good.max(bad));
        let x = if fg.is_finite() && fb.is_finite() && fg > fb {
            let x = good + (bad - good) * fg / (fg - fb);
            if x > lo && x < hi {
                x
            } else {
                mid
            }
        } else {
            mid
        };
        let (ok, v) = at(x);
        if ok {
            good = x;
            fg = v.max(0.0);
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        } else {
            bad = x;
            fb = v.min(0.0);
            if side == -1 {
                fg *= 0.5;
            }
            side = -1;
        }
    }
    good
}

/// Exact x-interval of a stage with cones, inside the LP bracket [xmin, xmax]:
/// each end that the cones cut off is searched from outside, by the roots of
/// the pairs of bounds that empty the u-interval
/// ([`super::cone_edge::edge_from`]; one or two scans of the stage's rows
/// per end on the space arm with wrinkling cones), or, where rounding stops
/// that search, by [`bracketed`] (`scratch` is its).
fn cone_interval(
    rows: &[HalfPlane],
    cones: &[StageCone],
    xmin: f64,
    xmax: f64,
    scratch: (&mut Vec<HalfPlane>, &mut Vec<(f64, f64, f64)>),
) -> Result<(f64, f64), (u32, u32)> {
    let (at_max, at_min) = (scan(rows, &[], cones, xmax), scan(rows, &[], cones, xmin));
    let (fmax, fmin) = (at_max.0.feasible(FEAS_TOL), at_min.0.feasible(FEAS_TOL));
    if fmax && fmin {
        return Ok((xmin, xmax));
    }
    let hi = if fmax {
        xmax
    } else {
        match edge_from(
            (rows, &[]),
            cones,
            (xmax, at_max),
            -1.0,
            (xmin, fmin),
            FEAS_TOL,
        ) {
            Edge::At(x, _) => x,
            Edge::Empty(who) => return Err(who),
            Edge::Undecided => return bracketed(rows, cones, xmin, xmax, scratch),
        }
    };
    let lo = if fmin {
        xmin
    } else {
        match edge_from(
            (rows, &[]),
            cones,
            (xmin, at_min),
            1.0,
            (hi, true),
            FEAS_TOL,
        ) {
            Edge::At(x, _) => x,
            Edge::Empty(who) => return Err(who),
            Edge::Undecided => return bracketed(rows, cones, xmin, xmax, scratch),
        }
    };
    Ok((lo, hi))
}

/// [`cone_interval`] by bracketing: a golden-section search for a feasible
/// x (the margin is concave), then [`boundary`] on each side (~14
/// evaluations per stage). Every evaluation is in [xmin, xmax], so only the
/// rows that can bound u there are read ([`super::interval::rows_on_with`];
/// `vals` is its scratch space).
fn bracketed(
    rows: &[HalfPlane],
    cones: &[StageCone],
    xmin: f64,
    xmax: f64,
    (near, vals): (&mut Vec<HalfPlane>, &mut Vec<(f64, f64, f64)>),
) -> Result<(f64, f64), (u32, u32)> {
    let measure_all = |x: f64| {
        let it = u_interval(rows, &[], cones, x);
        (it.feasible(FEAS_TOL), it.feasibility(FEAS_TOL))
    };
    let ((fmax, vmax), (fmin, vmin)) = (measure_all(xmax), measure_all(xmin));
    if fmax && fmin {
        return Ok((xmin, xmax));
    }
    near.clear();
    rows_on_with(rows, xmin, xmax, near, vals);
    let rows = near.as_slice();
    let at = |x: f64| u_interval(rows, &[], cones, x);
    let feasible = |x: f64| at(x).feasible(FEAS_TOL);
    let measure = |x: f64| {
        let it = at(x);
        (it.feasible(FEAS_TOL), it.feasibility(FEAS_TOL))
    };
    let xf = if fmax {
        xmax
    } else if fmin {
        xmin
    } else {
        // Golden-section search for the largest margin (concave in x).
        let g = 0.5 * (5f64.sqrt() - 1.0);
        let (mut a, mut b) = (xmin, xmax);
        let mut c = b - g * (b - a);
        let mut d = a + g * (b - a);
        let (mut fc, mut fd) = (at(c).margin(), at(d).margin());
        for _ in 0..120 {
            if fc.max(fd) >= 0.0 && feasible(if fc >= fd { c } else { d }) {
                break;
            }
            if (b - a).abs() <= 1e-14 * (1.0 + b.abs()) {
                break;
            }
            if fc >= fd {
                b = d;
                d = c;
                fd = fc;
                c = b - g * (b - a);
                fc = at(c).margin();
            } else {
                a = c;
                c = d;
                fc = fd;
                d = a + g * (b - a);
                fd = at(d).margin();
            }
        }
        let x = if fc >= fd { c } else { d };
        if !feasible(x) {
            let it = at(x);
            let who = it.blame();
            return Err(who);
        }
        x
    };
    let vf = if fmax {
        vmax
    } else if fmin {
        vmin
    } else {
        measure(xf).1
    }
    .max(0.0);
    let hi = if fmax {
        xmax
    } else {
        boundary(xf, xmax, vf, vmax.min(0.0), &measure)
    };
    let lo = if fmin {
        xmin
    } else {
        boundary(xf, xmin, vf, vmin.min(0.0), &measure)
    };
    Ok((lo, hi))
}

fn infeasible(
    p: &PreparedProblem,
    k: usize,
    who: (u32, u32),
    detail: String,
) -> TimeScalingOutcome {
    TimeScalingOutcome::failed(
        Status::Infeasible {
            stage: k,
            s: p.stages[k].s,
            constraint: p.name_of(who.0),
            detail: format!("{} (item {}): {detail}", p.name_of(who.0), who.1),
        },
        p.grid.clone(),
        p.warnings.clone(),
    )
}

/// Rows of stage k as the solver sees them (cones linearised if asked).
pub(crate) fn stage_rows<'a>(
    p: &PreparedProblem,
    stages: &'a Stages,
    k: usize,
    poly: &'a mut Vec<HalfPlane>,
) -> (&'a [HalfPlane], &'a [StageCone]) {
    match p.settings.cones {
        ConeHandling::Exact => (stages.half(k), stages.cones(k)),
        ConeHandling::InscribedPolygon => {
            poly.clear();
            poly.extend_from_slice(stages.half(k));
            for c in stages.cones(k) {
                inscribed_polygon(c, p.settings.polygon_sides, poly);
            }
            (poly.as_slice(), &[])
        }
    }
}

/// The last stage has no u of its own: x = b_N must admit some u there.
pub(crate) fn check_last(
    p: &PreparedProblem,
    stages: &Stages,
    poly: &mut Vec<HalfPlane>,
) -> Option<TimeScalingOutcome> {
    let n = stages.len() - 1;
    let bn = p.settings.sd_end.powi(2);
    let st = &stages[n];
    let (rows, cones) = stage_rows(p, stages, n, poly);
    let it = u_interval(rows, &[], cones, bn);
    if !it.feasible(FEAS_TOL) || bn > st.x_hi * (1.0 + FEAS_TOL) || bn < st.x_lo * (1.0 - FEAS_TOL)
    {
        let who = if it.feasible(FEAS_TOL) {
            st.x_hi_src.or(st.x_lo_src).unwrap_or((u32::MAX, 0))
        } else {
            it.blame()
        };
        return Some(infeasible(
            p,
            n,
            who,
            format!(
                "end ṡ² = {bn} not admissible: ṡ² ∈ [{}, {}], s̈ interval [{:.6e}, {:.6e}]",
                st.x_lo, st.x_hi, it.lo, it.hi
            ),
        ));
    }
    None
}

/// Solve by reachability analysis on `stages` (the problem's, with or
/// without the rows that cannot bind within their stage).
pub(crate) fn solve_ra(p: &PreparedProblem, stages: &Stages) -> TimeScalingOutcome {
    solve_ra_into(p, stages, &mut Vec::new())
}

/// Reachability's answer with what the convex program uses of it.
pub(crate) struct Reach {
    pub outcome: TimeScalingOutcome,
    /// The controllable sets K_k = [lo, hi] of ṡ² (empty unless optimal):
    /// every feasible profile has b_k ∈ K_k.
    pub kset: Vec<(f64, f64)>,
}

/// [`solve_ra`] with the controllable sets.
pub(crate) fn solve_ra_sets(p: &PreparedProblem, stages: &Stages) -> Reach {
    let mut kset = Vec::new();
    let outcome = solve_ra_into(p, stages, &mut kset);
    if !outcome.is_optimal() {
        kset.clear();
    }
    Reach { outcome, kset }
}

fn solve_ra_into(
    p: &PreparedProblem,
    stages: &Stages,
    kset: &mut Vec<(f64, f64)>,
) -> TimeScalingOutcome {
    let n = stages.len() - 1;
    let (b0, bn) = (p.settings.sd_start.powi(2), p.settings.sd_end.powi(2));
    let mut warnings = p.warnings.clone();
    if p.pseudo_jerk.is_some() {
        warnings.push("reachability ignores the pseudo-jerk constraint".into());
    }
    let mut poly = Vec::new();
    let mut buf: Vec<HalfPlane> = Vec::with_capacity(64);
    let mut near: Vec<HalfPlane> = Vec::with_capacity(64);
    let mut vals: Vec<(f64, f64, f64)> = Vec::with_capacity(64);
    if let Some(out) = check_last(p, stages, &mut poly) {
        return out;
    }
    kset.clear();
    kset.resize(n + 1, (0.0, 0.0));
    kset[n] = (bn, bn);
    // The u-interval at the upper end of a stage's set, where its search
    // scanned it there: the forward pass, at that ṡ² and with the
    // same rows, reads it instead of scanning again (the same values).
    let mut at_top: Vec<Option<UInterval>> = vec![None; n + 1];
    for k in (0..n).rev() {
        let st = &stages[k];
        let (rows, cones) = stage_rows(p, stages, k, &mut poly);
        buf.clear();
        next_rows(st.delta, kset[k + 1], &mut buf);
        // The rows and cones together, searched from the ends of the
        // stage's box; the program below only where this does not decide
        // (it names what empties the stage).
        let (x_lo, x_hi) = (st.x_lo, st.x_hi.min(X_BIG));
        if x_lo <= x_hi {
            let h1 = kset[k + 1].1;
            let h2 = kset.get(k + 2).map_or(h1, |v| v.1);
            let guess = h1 + (h1 - h2).abs() + GUESS_REL * h1;
            if let Some(((lo, hi), at_hi)) =
                stage_interval((&buf, rows), cones, (x_lo, x_hi), guess, FEAS_TOL)
            {
                kset[k] = (lo.max(0.0), hi.max(0.0));
                at_top[k] = at_hi.filter(|_| kset[k].1 == hi);
                continue;
            }
        }
        buf.extend_from_slice(rows);
        let lpx = |cx: f64| maximise(&buf, 0.0, cx, st.x_lo, st.x_hi);
        let (xmax, xmin) = match (lpx(1.0), lpx(-1.0)) {
            (Lp::Optimal { x: a, .. }, Lp::Optimal { x: b, .. }) => (a, b),
            (Lp::Infeasible { row }, _) | (_, Lp::Infeasible { row }) => {
                let who = if row == usize::MAX {
                    st.x_lo_src.or(st.x_hi_src).unwrap_or((u32::MAX, 0))
                } else {
                    (buf[row].source, buf[row].item)
                };
                return infeasible(
                    p,
                    k,
                    who,
                    format!(
                        "no (s̈, ṡ²) at this stage reaches the controllable set [{:.6e}, {:.6e}] of the next; ṡ² ∈ [{:.6e}, {:.6e}]",
                        kset[k + 1].0, kset[k + 1].1, st.x_lo, st.x_hi
                    ),
                );
            }
        };
        let (lo, hi) = if cones.is_empty() {
            (xmin, xmax)
        } else {
            match cone_interval(&buf, cones, xmin, xmax, (&mut near, &mut vals)) {
                Ok(v) => v,
                Err(who) => {
                    return infeasible(
                        p,
                        k,
                        who,
                        format!("cone rows admit no ṡ² in [{xmin:.6e}, {xmax:.6e}] (the range the linear rows allow)"),
                    )
                }
            }
        };
        kset[k] = (lo.max(0.0), hi.max(0.0));
    }
    if b0 > kset[0].1 * (1.0 + 1e-9) + 1e-12 || b0 < kset[0].0 * (1.0 - 1e-9) - 1e-12 {
        let st = &stages[0];
        let (rows, cones) = stage_rows(p, stages, 0, &mut poly);
        buf.clear();
        next_rows(st.delta, kset[1], &mut buf);
        let it = u_interval(rows, &buf, cones, b0);
        let who = if b0 > st.x_hi {
            st.x_hi_src.unwrap_or((u32::MAX, 0))
        } else {
            it.blame()
        };
        return infeasible(
            p,
            0,
            who,
            format!(
                "start ṡ² = {b0} outside the controllable set [{:.6e}, {:.6e}]; s̈ admissible at the start: [{:.6e}, {:.6e}]",
                kset[0].0, kset[0].1, it.lo, it.hi
            ),
        );
    }
    // Forward greedy pass.
    let mut b = vec![0.0; n + 1];
    let mut a = vec![0.0; n];
    b[0] = b0;
    for k in 0..n {
        let st = &stages[k];
        let it = match at_top[k] {
            Some(it) if b[k] == kset[k].1 => it,
            _ => {
                let (rows, cones) = stage_rows(p, stages, k, &mut poly);
                buf.clear();
                next_rows(st.delta, kset[k + 1], &mut buf);
                u_interval(rows, &buf, cones, b[k])
            }
        };
        if !it.feasible(1e-7) {
            return infeasible(
                p,
                k,
                it.blame(),
                format!(
                    "forward pass: s̈ interval [{:.6e}, {:.6e}] empty at ṡ² = {:.6e}",
                    it.lo, it.hi, b[k]
                ),
            );
        }
        let u = if it.hi >= it.lo {
            it.hi
        } else {
            0.5 * (it.lo + it.hi)
        };
        // Capped by K_{k+1}, or else the step must not fall as b_k rises.
        let t = 2.0 * st.delta;
        let xn = (b[k] + t * u).clamp(kset[k + 1].0, kset[k + 1].1);
        a[k] = (xn - b[k]) / t;
        b[k + 1] = xn;
    }
    b[n] = bn;
    a[n - 1] = (b[n] - b[n - 1]) / (2.0 * stages[n - 1].delta);
    finish(p, b, a, warnings)
}

/// Outcome from a profile b (with a on intervals).
pub(crate) fn finish(
    p: &PreparedProblem,
    b: Vec<f64>,
    a: Vec<f64>,
    warnings: Vec<String>,
) -> TimeScalingOutcome {
    let duration = duration_of(&p.grid, &b);
    if !duration.is_finite() {
        let k = b
            .windows(2)
            .position(|w| w[0] <= 0.0 && w[1] <= 0.0)
            .unwrap_or(0);
        return TimeScalingOutcome::failed(
            Status::Infeasible {
                stage: k,
                s: p.grid[k],
                constraint: p.name_of(p.stages[k].x_hi_src.map_or(u32::MAX, |s| s.0)),
                detail: format!("ṡ = 0 on both ends of interval {k}: the path cannot be traversed in finite time"),
            },
            p.grid.clone(),
            warnings,
        );
    }
    TimeScalingOutcome {
        status: Status::Optimal,
        grid: p.grid.clone(),
        sd: b.iter().map(|v| v.max(0.0).sqrt()).collect(),
        sdd: a,
        duration,
        warnings,
        reduced_accuracy: false,
        solver_used: None,
    }
}
