//! The feasible interval of u at fixed x: linear rows give bounds on u, each
//! cone ‖ga·u + h‖ ≤ d (h = gb·x + gc) gives u ∈ u0 ± w with
//! u0 = −ga·h/‖ga‖², w = √(d² − ‖h_⊥‖²)/‖ga‖, h_⊥ the part of h normal to ga.
//! [`rows_on_with`] keeps the rows that can set an end of it on a range of x.
use super::stage::{HalfPlane, StageCone};

/// Interval [lo, hi] and the (source, item) of the rows that set each end.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct UInterval {
    pub lo: f64,
    pub hi: f64,
    /// Row that sets `lo` — or, when `x_slack` < 0, the x-only row or cone
    /// that is violated.
    pub lo_src: (u32, u32),
    pub hi_src: (u32, u32),
    /// min over x-only rows and cones of their (scaled) slack; < 0 when one is
    /// violated whatever u is.
    pub x_slack: f64,
}

impl UInterval {
    /// hi − lo, or the x-only slack if that is negative (signed measure of
    /// feasibility used for the bracketing search).
    pub fn margin(&self) -> f64 {
        (self.hi - self.lo).min(self.x_slack * 1e3)
    }
    /// The row to blame for an empty interval: an x-only row if one is
    /// violated, else the end set by a stage constraint rather than by the
    /// next stage's controllable set.
    pub fn blame(&self) -> (u32, u32) {
        use super::stage::SRC_NEXT;
        if self.x_slack < 0.0 {
            return self.lo_src;
        }
        match (self.hi_src.0, self.lo_src.0) {
            (h, _) if h != SRC_NEXT && h != u32::MAX => self.hi_src,
            (_, l) if l != SRC_NEXT && l != u32::MAX => self.lo_src,
            _ => self.hi_src,
        }
    }
    /// Whether the interval is non-empty, within tolerance.
    pub fn feasible(&self, tol: f64) -> bool {
        self.x_slack >= -tol && self.hi - self.lo >= -tol * (1.0 + self.lo.abs().max(self.hi.abs()))
    }
    /// A continuous measure of [`UInterval::feasible`]: ≥ 0 when it holds
    /// (up to rounding), and how far from holding it is otherwise.
    pub fn feasibility(&self, tol: f64) -> f64 {
        let width = self.hi - self.lo + tol * (1.0 + self.lo.abs().max(self.hi.abs()));
        (self.x_slack + tol).min(width)
    }
}

const NONE: (u32, u32) = (u32::MAX, u32::MAX);

/// Interval of u at x for `rows` (then `extra`) and `cones`.
pub(crate) fn u_interval(
    rows: &[HalfPlane],
    extra: &[HalfPlane],
    cones: &[StageCone],
    x: f64,
) -> UInterval {
    scan(rows, extra, cones, x).0
}

/// What sets an end of a [`UInterval`] (or empties it whatever u is), by
/// position: rows of `rows` then `extra` counted together, cones apart.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum By {
    Nothing,
    Row(usize),
    Cone(usize),
}

/// The positions behind a [`UInterval`]: the rows or cones that set `hi`
/// and `lo`, the x-only row or cone with the least slack (`x_slack`), and
/// a cone whose u-range is empty at this x (‖h_⊥‖ > d by more than
/// rounding: the cone holds for no u), if any.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Setters {
    pub hi: By,
    pub lo: By,
    pub x_only: By,
    pub out_of_range: By,
}

/// [`u_interval`] with the positions of the rows and cones behind it.
#[inline(always)]
pub(crate) fn scan(
    rows: &[HalfPlane],
    extra: &[HalfPlane],
    cones: &[StageCone],
    x: f64,
) -> (UInterval, Setters) {
    let mut it = UInterval {
        lo: f64::NEG_INFINITY,
        hi: f64::INFINITY,
        lo_src: NONE,
        hi_src: NONE,
        x_slack: f64::INFINITY,
    };
    let mut by = Setters {
        hi: By::Nothing,
        lo: By::Nothing,
        x_only: By::Nothing,
        out_of_range: By::Nothing,
    };
    // Two loops over slices (a chained iterator tests which half it is in
    // at every row).
    let mut pass = |part: &[HalfPlane], base: usize| {
        for (j, h) in part.iter().enumerate() {
            let i = base + j;
            let rhs = h.r - h.ax * x;
            if h.au.abs() < 1e-13 {
                if rhs < it.x_slack {
                    it.x_slack = rhs;
                    it.lo_src = (h.source, h.item);
                    by.x_only = By::Row(i);
                }
            } else if h.au > 0.0 {
                let b = rhs / h.au;
                if b < it.hi {
                    it.hi = b;
                    it.hi_src = (h.source, h.item);
                    by.hi = By::Row(i);
                }
            } else {
                let b = rhs / h.au;
                if b > it.lo {
                    it.lo = b;
                    it.lo_src = (h.source, h.item);
                    by.lo = By::Row(i);
                }
            }
        }
    };
    pass(rows, 0);
    pass(extra, rows.len());
    for (i, c) in cones.iter().enumerate() {
        let h = c.gb * x + c.gc;
        let ga2 = c.ga2;
        let d = c.bound;
        if ga2 < 1e-24 {
            let s = (d - h.norm()) / d.abs().max(1e-12);
            if s < it.x_slack {
                it.x_slack = s;
                it.lo_src = (c.source, c.item);
                by.x_only = By::Cone(i);
            }
            continue;
        }
        let gh = c.ga.dot(&h);
        let u0 = -gh / ga2;
        let hperp2 = (h.norm_squared() - gh * gh / ga2).max(0.0);
        let disc = d * d - hperp2;
        if disc < -OUT_OF_RANGE * d * d {
            by.out_of_range = By::Cone(i);
        }
        let w = disc.signum() * disc.abs().sqrt() / c.ga_norm;
        if u0 + w < it.hi {
            it.hi = u0 + w;
            it.hi_src = (c.source, c.item);
            by.hi = By::Cone(i);
        }
        if u0 - w > it.lo {
            it.lo = u0 - w;
            it.lo_src = (c.source, c.item);
            by.lo = By::Cone(i);
        }
    }
    (it, by)
}

/// Relative shortfall d² − ‖h_⊥‖² below which a cone's u-range counts as
/// empty in [`Setters::out_of_range`] (rounding of the squares is ~1e-16).
const OUT_OF_RANGE: f64 = 1e-12;

/// The rows of `rows` that can set an end of the u-interval somewhere on
/// x ∈ [a, b], appended to `out` in their order: the rows on x alone, and
/// every row bounding u from above (below) except those above (below) the
/// lowest (highest) one at a, or the one at b, at both a and b by a margin
/// far beyond rounding — linear in x, such a row is above (below) it on all
/// of [a, b]. [`u_interval`] at any x in [a, b] is then the same on `out`
/// as on `rows`, bit for bit (the bound is set by the same row). `vals` is
/// scratch space (its contents are replaced; reused, it spares an
/// allocation per call).
pub(crate) fn rows_on_with(
    rows: &[HalfPlane],
    a: f64,
    b: f64,
    out: &mut Vec<HalfPlane>,
    vals: &mut Vec<(f64, f64, f64)>,
) {
    let xm = a.abs().max(b.abs());
    // Each row's bound on u at a and b and its rounding scale (0 for rows
    // on x alone), computed once.
    vals.clear();
    vals.extend(rows.iter().map(|h| {
        if h.au.abs() < 1e-13 {
            (0.0, 0.0, 0.0)
        } else {
            let inv = 1.0 / h.au;
            let (va, vb) = ((h.r - h.ax * a) / h.au, (h.r - h.ax * b) / h.au);
            (va, vb, (h.r.abs() + h.ax.abs() * xm) * inv.abs())
        }
    }));
    let vals = vals.as_slice();
    // The rows lowest (upper bounds) and highest (lower bounds) at a and b.
    let (mut up, mut lo) = ([usize::MAX; 2], [usize::MAX; 2]);
    for (i, h) in rows.iter().enumerate() {
        if h.au.abs() < 1e-13 {
            continue;
        }
        let (s, ends) = if h.au > 0.0 {
            (1.0, &mut up)
        } else {
            (-1.0, &mut lo)
        };
        let v = [vals[i].0, vals[i].1];
        for e in 0..2 {
            if ends[e] == usize::MAX || s * v[e] < s * [vals[ends[e]].0, vals[ends[e]].1][e] {
                ends[e] = i;
            }
        }
    }
    for (i, h) in rows.iter().enumerate() {
        let keep = h.au.abs() < 1e-13 || {
            let (s, ends) = if h.au > 0.0 { (1.0, &up) } else { (-1.0, &lo) };
            let (va, vb, sc) = vals[i];
            !ends.iter().any(|&g| {
                let (ga, gb, gs) = vals[g];
                let m = 1e-9 * (sc + gs);
                s * (va - ga) > m && s * (vb - gb) > m
            })
        };
        if keep {
            out.push(*h);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows_on(rows: &[HalfPlane], a: f64, b: f64, out: &mut Vec<HalfPlane>) {
        rows_on_with(rows, a, b, out, &mut Vec::new());
    }

    #[test]
    fn rows_beyond_the_binding_ones_on_the_bracket_are_left_out_and_nothing_changes() {
        // Upper bounds u ≤ 1 − x, u ≤ 2 + x (crossing at x = −0.5), u ≤ 5,
        // lower bounds u ≥ −1, u ≥ −3, and x ≤ 4 alone.
        let rows = [
            HalfPlane::new(1.0, 1.0, 1.0, 0, 0),
            HalfPlane::new(1.0, -1.0, 2.0, 0, 1),
            HalfPlane::new(1.0, 0.0, 5.0, 0, 2),
            HalfPlane::new(-1.0, 0.0, 1.0, 0, 3),
            HalfPlane::new(-1.0, 0.0, 3.0, 0, 4),
            HalfPlane::new(0.0, 1.0, 4.0, 0, 5),
        ];
        let mut out = Vec::new();
        rows_on(&rows, 0.0, 1.0, &mut out);
        let items: Vec<u32> = out.iter().map(|h| h.item).collect();
        assert_eq!(items, vec![0, 3, 5]);
        // Across the crossing both upper bounds can bind.
        out.clear();
        rows_on(&rows, -2.0, 1.0, &mut out);
        let items: Vec<u32> = out.iter().map(|h| h.item).collect();
        assert_eq!(items, vec![0, 1, 3, 5]);
        for i in 0..=30 {
            let x = -2.0 + 0.1 * i as f64;
            assert_eq!(
                u_interval(&rows, &[], &[], x),
                u_interval(&out, &[], &[], x)
            );
        }
    }
}
