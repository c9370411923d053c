//! An end of a stage's ṡ² interval with cones, found from outside it.
//!
//! At fixed x the u-interval is [max_j lo_j(x), min_i hi_i(x)]. A linear
//! row bounds u by a line in x; a cone ‖ga·u + gb·x + gc‖ ≤ d by u0(x) ± w(x)
//! with u0 linear and w = √(d² − ‖h_⊥(x)‖²)/‖ga‖ concave (the root of a
//! concave quadratic) on the x-range where the cone can hold at all. So for
//! an upper bound U and a lower bound L, p = U − L is concave, and the
//! interval's width min hi − max lo is at most p.
//!
//! From an x where the u-interval is empty, set by the pair (U, L): p < 0
//! there, so (p concave) p < 0 from there up to its root nearest towards the
//! stage's set, and so is the width: the set ends at or before that root.
//! Newton's method on p from the empty side finds the root (the tangent of
//! a concave function lies above it, so each step stays on the empty side:
//! monotone, quadratic near a simple root). Where the u-interval at the root
//! is non-empty, that is the end; else another pair empties it, and the
//! search goes on from there. An x-only row, or a cone whose u-range is
//! empty, moves x to where it holds (a line's or a quadratic's root).
//!
//! One scan of the stage's rows per pair (usually one or two), where a
//! bracketing search on the sign of the width took ~14.
use super::interval::{scan, By, Setters, UInterval};
use super::stage::{HalfPlane, StageCone};

/// The outcome of [`edge_from`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Edge {
    /// The end of the set: the u-interval is non-empty here (within the
    /// tolerance) and empty just beyond; with the u-interval there where
    /// the search scanned it (not where it stopped at its limit).
    At(f64, Option<UInterval>),
    /// No x between the start and the limit has a non-empty u-interval; the
    /// (source, item) of the row or cone that empties it.
    Empty((u32, u32)),
    /// Rounding stopped the search (a step that does not move x): the
    /// caller's bracketing search decides.
    Undecided,
}

/// The x-interval [lo, hi] ⊂ [x_lo, x_hi] of a stage where the u-interval of
/// `rows`, `extra` and `cones` is non-empty (within `tol`), each end cut
/// off by the rows or cones searched by [`edge_from`]: the upper end from
/// `guess` where the u-interval is empty there (the set is an interval, so
/// all of it lies on one side: below, if the search finds it), else from
/// x_hi; the lower end from x_lo (no search where u = 0 holds there). A
/// guess a little above the end saves the steps from x_hi (reachability
/// passes the next stage's end plus its last change and 1 %: ~1.2 scans
/// per stage instead of ~2.5 on the space arm); one inside the set, or
/// below it, costs a scan. None where the search finds the stage empty or
/// stops on rounding (the caller's linear program and bracketing search
/// then decide, and name the constraint).
pub(crate) fn stage_interval(
    (rows, extra): (&[HalfPlane], &[HalfPlane]),
    cones: &[StageCone],
    (x_lo, x_hi): (f64, f64),
    guess: f64,
    tol: f64,
) -> Option<((f64, f64), Option<UInterval>)> {
    let rx = (rows, extra);
    // The lower end is usually x_lo itself, where u = 0 holds every row and
    // cone (at rest): shown without a scan where it does.
    let at_lo = (!holds_at_rest(rx, cones, x_lo)).then(|| scan(rows, extra, cones, x_lo));
    let f_lo = at_lo.is_none_or(|at| at.0.feasible(tol));
    let from_top = |limit: (f64, bool)| {
        let at_hi = scan(rows, extra, cones, x_hi);
        if at_hi.0.feasible(tol) {
            return Some((x_hi, Some(at_hi.0)));
        }
        match edge_from(rx, cones, (x_hi, at_hi), -1.0, limit, tol) {
            Edge::At(x, it) => Some((x, it)),
            _ => None,
        }
    };
    let (hi, at_hi) = if guess > x_lo && guess < x_hi {
        let at_g = scan(rows, extra, cones, guess);
        if at_g.0.feasible(tol) {
            from_top((guess, true))?
        } else {
            match edge_from(rx, cones, (guess, at_g), -1.0, (x_lo, f_lo), tol) {
                Edge::At(x, it) => (x, it),
                _ => from_top((x_lo, f_lo))?,
            }
        }
    } else {
        from_top((x_lo, f_lo))?
    };
    let lo = match at_lo {
        Some(at_lo) if !f_lo => match edge_from(rx, cones, (x_lo, at_lo), 1.0, (hi, true), tol) {
            Edge::At(x, _) => x,
            _ => return None,
        },
        _ => x_lo,
    };
    Some(((lo, hi), at_hi))
}

/// Whether u = 0 holds every row and cone at x: ax·x ≤ r, ‖gb·x + gc‖ ≤ d
/// (then the u-interval at x holds 0 and is not empty).
fn holds_at_rest((rows, extra): (&[HalfPlane], &[HalfPlane]), cones: &[StageCone], x: f64) -> bool {
    let row_ok = |h: &HalfPlane| h.ax * x <= h.r;
    rows.iter().all(row_ok)
        && extra.iter().all(row_ok)
        && cones
            .iter()
            .all(|c| (c.gb * x + c.gc).norm_squared() <= c.bound * c.bound)
}

/// One bound on u as a function of x.
#[derive(Debug, Clone, Copy)]
enum Bound<'a> {
    Row(&'a HalfPlane),
    /// A cone's upper (side +1) or lower (side −1) bound u0 ± w.
    Cone(&'a StageCone, f64),
}

impl Bound<'_> {
    /// (value, d/dx) at x; None where a cone's u-range is empty. A cone's
    /// ‖h⊥‖² is the scan's (`interval.rs`), ‖h‖² − (ga·h)²/‖ga‖², so that
    /// both agree on which side of its range edge an x is (`greatest.rs`
    /// computes the same bound from the vector h⊥, which rounds otherwise
    /// there).
    fn at(&self, x: f64) -> Option<(f64, f64)> {
        match *self {
            Bound::Row(h) => Some(((h.r - h.ax * x) / h.au, -h.ax / h.au)),
            Bound::Cone(c, side) => {
                let h = c.gb * x + c.gc;
                let ga2 = c.ga2;
                let (gh, ggb) = (c.ga.dot(&h), c.ga.dot(&c.gb));
                let hperp2 = h.norm_squared() - gh * gh / ga2;
                let dhperp2 = 2.0 * (h.dot(&c.gb) - gh * ggb / ga2);
                let disc = c.bound * c.bound - hperp2;
                if disc <= 0.0 {
                    return None;
                }
                let w = (disc / ga2).sqrt();
                let dw = -dhperp2 / (2.0 * ga2 * w);
                Some((-gh / ga2 + side * w, -ggb / ga2 + side * dw))
            }
        }
    }
}

/// A step of the search from x towards `dir`.
enum Step {
    To(f64),
    /// Nothing towards `dir` holds the constraint(s).
    Never,
    Stuck,
}

/// Where a cone's bound meets a line, nearest x towards `dir`: with the
/// cone's u0 ± w and the line ℓ, w = g := ±(ℓ − u0) (linear in x), so
/// ‖ga‖²·g² = d² − ‖P(gb·x + gc)‖², a quadratic; of its roots, those with
/// g ≥ 0 (w ≥ 0). None where no root lies that way (rounding at a root
/// next to x included: Newton decides then).
fn cone_meets_line(c: &StageCone, side: f64, line: &HalfPlane, x: f64, dir: f64) -> Option<f64> {
    let ga2 = c.ga2;
    let (gagb, gagc) = (c.ga.dot(&c.gb), c.ga.dot(&c.gc));
    // u0 = e0 + e1·x; ℓ = l0 + l1·x; g = side·(ℓ − u0).
    let (e0, e1) = (-gagc / ga2, -gagb / ga2);
    let (l0, l1) = (line.r / line.au, -line.ax / line.au);
    let (g0, g1) = (side * (l0 - e0), side * (l1 - e1));
    let alpha = c.gb - c.ga * (gagb / ga2);
    let beta = c.gc - c.ga * (gagc / ga2);
    let qa = -(alpha.norm_squared() + ga2 * g1 * g1);
    let qb = -2.0 * (alpha.dot(&beta) + ga2 * g0 * g1);
    let qc = c.bound * c.bound - beta.norm_squared() - ga2 * g0 * g0;
    let disc = qb * qb - 4.0 * qa * qc;
    if qa == 0.0 || disc < 0.0 {
        return None;
    }
    let t = -0.5 * (qb + qb.signum() * disc.sqrt());
    let roots = [t / qa, if t != 0.0 { qc / t } else { f64::NAN }];
    roots
        .into_iter()
        .filter(|&r| (r - x) * dir > 0.0 && g0 + g1 * r >= 0.0)
        .min_by(|a, b| ((a - x) * dir).total_cmp(&((b - x) * dir)))
}

/// The root of p = up − lo nearest x towards `dir`, by Newton's method from x
/// (where p < 0; p is concave) — started, for a cone and a line, from the
/// root of [`cone_meets_line`] if that is on the same side (p < 0 there: a
/// step or none polishes it).
fn pair_root(up: Bound, lo: Bound, x0: f64, dir: f64) -> Step {
    let closed = match (up, lo) {
        (Bound::Cone(c, s), Bound::Row(h)) | (Bound::Row(h), Bound::Cone(c, s)) => {
            cone_meets_line(c, s, h, x0, dir)
        }
        _ => None,
    };
    if let Some(r) = closed {
        if let (Some((u, _)), Some((l, _))) = (up.at(r), lo.at(r)) {
            if u - l >= 0.0 {
                return Step::To(r);
            }
            return newton(up, lo, r, dir).unwrap_or(Step::To(r));
        }
    }
    newton(up, lo, x0, dir).unwrap_or(Step::Stuck)
}

/// Newton's method of [`pair_root`] from x0; None if a cone's u-range is
/// empty at x0 (rounding: the scan saw it non-empty).
fn newton(up: Bound, lo: Bound, x0: f64, dir: f64) -> Option<Step> {
    let mut x = x0;
    for i in 0..100 {
        let (Some((u, du)), Some((l, dl))) = (up.at(x), lo.at(x)) else {
            // Out of a cone's range: at the start rounding, later no root
            // (Newton's steps stay short of it).
            return (i > 0).then_some(Step::Never);
        };
        let (p, dp) = (u - l, du - dl);
        if p >= 0.0 {
            return Some(Step::To(x));
        }
        if dp * dir <= 0.0 {
            // p concave and falling towards dir: negative all the way.
            return Some(Step::Never);
        }
        let next = x - p / dp;
        if (next - x).abs() <= 1e-15 * (1.0 + x.abs()) {
            return Some(Step::To(next));
        }
        x = next;
    }
    Some(Step::To(x))
}

/// Where cone `c` can hold for some u nearest x towards `dir`: the root of
/// d² − ‖P(gb·x + gc)‖² (P the projection normal to ga; the identity if ga
/// is 0), a concave quadratic, negative at x.
fn range_edge(c: &StageCone, x: f64, dir: f64) -> Step {
    let ga2 = c.ga2;
    let proj = |v: nalgebra::Vector3<f64>| {
        if ga2 < 1e-24 {
            v
        } else {
            v - c.ga * (c.ga.dot(&v) / ga2)
        }
    };
    let (a, b) = (proj(c.gb), proj(c.gc));
    // ‖a·x + b‖² − d² = qa·x² + qb·x + qc ≤ 0 where the cone can hold.
    let (qa, qb, qc) = (
        a.norm_squared(),
        2.0 * a.dot(&b),
        b.norm_squared() - c.bound * c.bound,
    );
    let root = if qa <= 1e-300 * (qb.abs() + qc.abs()) {
        if qb == 0.0 {
            return Step::Never;
        }
        -qc / qb
    } else {
        let disc = qb * qb - 4.0 * qa * qc;
        if disc < 0.0 {
            return Step::Never;
        }
        // The two roots without cancellation.
        let t = -0.5 * (qb + qb.signum() * disc.sqrt());
        let (r1, r2) = (t / qa, if t != 0.0 { qc / t } else { 0.0 });
        let (lo, hi) = (r1.min(r2), r1.max(r2));
        if dir < 0.0 {
            hi
        } else {
            lo
        }
    };
    if (root - x) * dir <= 0.0 {
        return Step::Never;
    }
    // Just inside, where the rounded u-range is not empty (w ~ √ of the
    // distance: Newton's steps from there grow geometrically).
    let inside = |x: f64| Bound::Cone(c, 1.0).at(x).is_some() || ga2 < 1e-24;
    let mut step = 1e-15 * (1.0 + root.abs());
    let mut at = root;
    for _ in 0..60 {
        if inside(at) {
            return Step::To(at);
        }
        at = root + dir * step;
        step *= 4.0;
    }
    Step::Stuck
}

/// The end of the set of x with a non-empty u-interval (within `tol`, as
/// [`super::interval::UInterval::feasible`]) reached from `x` towards `dir`
/// (−1: its upper end, from above; +1: its lower end), where the interval is
/// empty (`at_x`, the [`scan`] there, of `rows` then `extra`), going no
/// further than `limit`;
/// `limit_holds` if the interval is non-empty at `limit` (then the end is
/// reached by then).
pub(crate) fn edge_from(
    (rows, extra): (&[HalfPlane], &[HalfPlane]),
    cones: &[StageCone],
    (x, at_x): (f64, (UInterval, Setters)),
    dir: f64,
    (limit, limit_holds): (f64, bool),
    tol: f64,
) -> Edge {
    let row = |i: usize| rows.get(i).unwrap_or_else(|| &extra[i - rows.len()]);
    let (mut x, mut stalls) = (x, 0);
    let mut at = Some(at_x);
    for _ in 0..64 {
        let (it, by) = at.take().unwrap_or_else(|| scan(rows, extra, cones, x));
        if it.feasible(tol) {
            return Edge::At(x, Some(it));
        }
        let bound = |b: By, side: f64| match b {
            By::Row(i) => Some(Bound::Row(row(i))),
            By::Cone(i) => Some(Bound::Cone(&cones[i], side)),
            By::Nothing => None,
        };
        let step = match (by.out_of_range, by.x_only) {
            (By::Cone(i), _) => range_edge(&cones[i], x, dir),
            (_, By::Row(i)) if it.x_slack < -tol => {
                // ax·x ≤ r: only a row that gets slack towards dir lets go.
                let h = row(i);
                if h.ax * dir < 0.0 {
                    Step::To(h.r / h.ax)
                } else {
                    Step::Never
                }
            }
            (_, By::Cone(i)) if it.x_slack < -tol => range_edge(&cones[i], x, dir),
            _ => match (bound(by.hi, 1.0), bound(by.lo, -1.0), by.hi == by.lo) {
                (_, _, true) => match by.hi {
                    By::Cone(i) => range_edge(&cones[i], x, dir),
                    _ => Step::Stuck,
                },
                (Some(up), Some(lo), false) => pair_root(up, lo, x, dir),
                _ => Step::Stuck,
            },
        };
        match step {
            Step::Never => return Edge::Empty(it.blame()),
            Step::Stuck => return Edge::Undecided,
            Step::To(next) => {
                if (next - limit) * dir >= 0.0 {
                    return if limit_holds {
                        Edge::At(limit, None)
                    } else {
                        Edge::Empty(it.blame())
                    };
                }
                // A step rounding does not let move goes a little further
                // (towards the set: the end found is then inside it).
                x = if (next - x) * dir > 0.0 {
                    stalls = 0;
                    next
                } else if stalls < 8 {
                    stalls += 1;
                    x + dir * 1e-15 * (1.0 + x.abs()) * 4f64.powi(stalls)
                } else {
                    return Edge::Undecided;
                };
            }
        }
    }
    Edge::Undecided
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn cone(ga: [f64; 3], gb: [f64; 3], gc: [f64; 3], bound: f64, item: u32) -> StageCone {
        let v = Vector3::from;
        StageCone::new((v(ga), v(gb), v(gc)), 3, bound, 7, item)
    }

    /// Whether the u-interval at x is non-empty, exactly (no tolerance).
    fn holds(rows: &[HalfPlane], cones: &[StageCone], x: f64) -> bool {
        let it = super::super::interval::u_interval(rows, &[], cones, x);
        it.x_slack >= 0.0 && it.hi >= it.lo
    }

    /// The end of the set between a feasible `good` and an infeasible `bad`,
    /// by bisection on the exact predicate.
    fn bisect(rows: &[HalfPlane], cones: &[StageCone], mut good: f64, mut bad: f64) -> f64 {
        for _ in 0..200 {
            let mid = 0.5 * (good + bad);
            if holds(rows, cones, mid) {
                good = mid;
            } else {
                bad = mid;
            }
        }
        good
    }

    /// u ≤ 1 + x·s (upper), u ≥ −1 − x·t (lower), maybe x ≤ c, then 1–3
    /// cones.
    fn random_stage(rng: &mut ChaCha8Rng) -> (Vec<HalfPlane>, Vec<StageCone>) {
        let mut rows = vec![
            HalfPlane::new(1.0, -rng.gen_range(-0.5..0.5), 1.0, 0, 0),
            HalfPlane::new(-1.0, -rng.gen_range(-0.5..0.5), 1.0, 0, 1),
        ];
        if rng.gen_bool(0.3) {
            rows.push(HalfPlane::new(0.0, 1.0, rng.gen_range(0.5..3.0), 0, 2));
        }
        let ncones = rng.gen_range(1..4);
        let bound = rng.gen_range(0.1..1.0);
        let mut r3 = |s: f64| [0, 1, 2].map(|_| rng.gen_range(-s..s));
        let cones = (0..ncones)
            .map(|i| cone(r3(1.0), r3(1.0), r3(1.0), bound, i))
            .collect();
        (rows, cones)
    }

    /// The points of [0, 3] in steps of 1e-3 where the u-interval is non-empty.
    fn feasible_on_grid(rows: &[HalfPlane], cones: &[StageCone]) -> Vec<f64> {
        (0..=3000)
            .map(|i| i as f64 * 1e-3)
            .filter(|&x| holds(rows, cones, x))
            .collect()
    }

    #[test]
    fn a_stage_interval_is_the_same_from_any_guess() {
        // Guesses inside the set, above it and below it: the ends found
        // agree with bisection on the exact width within 1e-9.
        let mut rng = ChaCha8Rng::seed_from_u64(17);
        let (mut checked, mut returned) = (0, 0);
        for _ in 0..2000 {
            let (rows, cones) = random_stage(&mut rng);
            let good = feasible_on_grid(&rows, &cones);
            let (Some(&first), Some(&last)) = (good.first(), good.last()) else {
                continue;
            };
            let hi = if holds(&rows, &cones, 3.0) {
                3.0
            } else {
                bisect(&rows, &cones, last, 3.0)
            };
            let lo = if holds(&rows, &cones, 0.0) {
                0.0
            } else {
                bisect(&rows, &cones, first, 0.0)
            };
            for guess in [
                -1.0,
                0.5 * (lo + hi),
                hi * 1.01 + 1e-3,
                0.5 * (hi + 3.0),
                5.0,
            ] {
                let Some(((l, h), at_h)) =
                    stage_interval((&rows, &[]), &cones, (0.0, 3.0), guess, 1e-12)
                else {
                    panic!("no interval with guess {guess}: [{lo}, {hi}] holds");
                };
                assert!(
                    (l - lo).abs() <= 1e-9 && (h - hi).abs() <= 1e-9 * (1.0 + hi),
                    "guess {guess}: [{l}, {h}] against [{lo}, {hi}]"
                );
                // The u-interval it returns is the scan's at its upper end,
                // whichever way the rows are split.
                if let Some(at_h) = at_h {
                    assert_eq!(at_h, scan(&[], &rows, &cones, h).0, "guess {guess}");
                    returned += 1;
                }
                checked += 1;
            }
        }
        assert!(checked > 2000, "{checked}");
        assert!(returned * 2 > checked, "{returned} of {checked}");
    }

    #[test]
    fn a_stage_of_rows_alone_ends_where_its_linear_programs_end() {
        // Reachability searches every stage this way, with or without
        // cones: on rows alone (TOPP-RA's acceleration pairs and the next
        // stage's set) the ends agree with the 2-variable LPs' within 1e-9,
        // and a stage the search finds empty is one the LP finds empty.
        use super::super::lp2::{maximise, Lp};
        let mut rng = ChaCha8Rng::seed_from_u64(18);
        let (mut agreed, mut empty) = (0, 0);
        for _ in 0..3000 {
            let mut rows = Vec::new();
            for j in 0..rng.gen_range(1..15u32) {
                let (a, b) = (rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0));
                let c = rng.gen_range(0.05..1.0);
                rows.push(HalfPlane::new(a, b, c, 0, 2 * j));
                rows.push(HalfPlane::new(-a, -b, c, 0, 2 * j + 1));
            }
            let (t, k_lo) = (rng.gen_range(1e-3..0.1), rng.gen_range(0.0..0.5));
            let k_hi = k_lo + rng.gen_range(0.0..2.0);
            let next = [
                HalfPlane::new(t, 1.0, k_hi, 1, 1),
                HalfPlane::new(-t, -1.0, -k_lo, 1, 0),
            ];
            let x_hi = rng.gen_range(0.5..3.0);
            let guess = rng.gen_range(-0.5..4.0);
            let mut all = next.to_vec();
            all.extend_from_slice(&rows);
            let lp = |cx| maximise(&all, 0.0, cx, 0.0, x_hi);
            match (
                stage_interval((&next, &rows), &[], (0.0, x_hi), guess, 1e-12),
                lp(1.0),
                lp(-1.0),
            ) {
                (Some(((lo, hi), _)), Lp::Optimal { x: xmax, .. }, Lp::Optimal { x: xmin, .. }) => {
                    assert!(
                        (hi - xmax).abs() <= 1e-9 * (1.0 + xmax) && (lo - xmin).abs() <= 1e-9,
                        "[{lo}, {hi}] against the LPs' [{xmin}, {xmax}] (guess {guess})"
                    );
                    agreed += 1;
                }
                (None, Lp::Infeasible { .. }, _) => empty += 1,
                (got, up, down) => panic!("search {got:?}, LPs {up:?} {down:?} (guess {guess})"),
            }
        }
        assert!(
            agreed > 1000 && empty > 300,
            "agreed {agreed}, empty {empty}"
        );
    }

    #[test]
    fn random_stages_end_where_bisection_on_the_exact_width_ends() {
        let mut rng = ChaCha8Rng::seed_from_u64(16);
        let (mut found, mut empty) = (0, 0);
        let (xmin, xmax) = (0.0, 3.0);
        for _ in 0..3000 {
            let (rows, cones) = random_stage(&mut rng);
            let good = feasible_on_grid(&rows, &cones);
            let (at_min, at_max) = (holds(&rows, &cones, xmin), holds(&rows, &cones, xmax));
            for (start, dir, limit) in [(xmax, -1.0, (xmin, at_min)), (xmin, 1.0, (xmax, at_max))] {
                if holds(&rows, &cones, start) {
                    continue;
                }
                let near = if dir < 0.0 { good.last() } else { good.first() };
                match (
                    edge_from(
                        (&rows, &[]),
                        &cones,
                        (start, scan(&rows, &[], &cones, start)),
                        dir,
                        limit,
                        1e-12,
                    ),
                    near,
                ) {
                    (Edge::At(x, _), Some(&g)) => {
                        let truth = bisect(&rows, &cones, g, start);
                        assert!(
                            (x - truth).abs() <= 1e-9 * (1.0 + truth.abs()),
                            "edge {x} against {truth} (rows {rows:?}, cones {cones:?})"
                        );
                        found += 1;
                    }
                    (Edge::Empty(_), None) => empty += 1,
                    (Edge::Empty(_), Some(g)) => {
                        panic!("empty, but x = {g} holds (rows {rows:?}, cones {cones:?})")
                    }
                    (Edge::At(x, _), None) => {
                        // A sliver between grid points: it must hold (within
                        // the tolerance).
                        let it = super::super::interval::u_interval(&rows, &[], &cones, x);
                        assert!(it.feasible(1e-12), "edge {x} does not hold: {it:?}");
                        found += 1;
                    }
                    (Edge::Undecided, _) => {
                        panic!("undecided (rows {rows:?}, cones {cones:?})")
                    }
                }
            }
        }
        assert!(found > 500 && empty > 500, "found {found}, empty {empty}");
    }

    #[test]
    fn a_set_that_ends_where_a_cone_alone_ends_is_found() {
        // ‖(u, x)‖ ≤ 1 with u free otherwise: x ≤ 1, reached at u = 0 where
        // the cone's u-range shrinks to a point (the tangent case).
        let rows = [
            HalfPlane::new(1.0, 0.0, 10.0, 0, 0),
            HalfPlane::new(-1.0, 0.0, 10.0, 0, 1),
        ];
        let cones = [cone([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0; 3], 1.0, 0)];
        match edge_from(
            (&rows, &[]),
            &cones,
            (2.0, scan(&rows, &[], &cones, 2.0)),
            -1.0,
            (0.0, true),
            0.0,
        ) {
            Edge::At(x, _) => assert!((x - 1.0).abs() < 1e-12 && x <= 1.0, "{x}"),
            e => panic!("{e:?}"),
        }
        // From below: the set [−1, 1] of x ≥ −2 starts at −1.
        match edge_from(
            (&rows, &[]),
            &cones,
            (-2.0, scan(&rows, &[], &cones, -2.0)),
            1.0,
            (1.0, true),
            0.0,
        ) {
            Edge::At(x, _) => assert!((x + 1.0).abs() < 1e-12 && x >= -1.0, "{x}"),
            e => panic!("{e:?}"),
        }
    }

    #[test]
    fn a_cone_beyond_the_rows_reports_the_set_empty() {
        // u ≤ −2 and ‖(u, x)‖ ≤ 1: nothing holds.
        let rows = [HalfPlane::new(1.0, 0.0, -2.0, 0, 0)];
        let cones = [cone([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0; 3], 1.0, 3)];
        assert!(matches!(
            edge_from(
                (&rows, &[]),
                &cones,
                (2.0, scan(&rows, &[], &cones, 2.0)),
                -1.0,
                (-2.0, false),
                1e-9
            ),
            Edge::Empty(_)
        ));
    }
}
