//! The feasible interval of u at fixed x: linear rows give bounds on u, each
//! cone ‖ga·u + h‖ ≤ d (h = gb·x + gc) gives u ∈ u0 ± w with
//! u0 = −ga·h/‖ga‖², w = √(d² − ‖h_⊥‖²)/‖ga‖, h_⊥ the part of h normal to ga.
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
    let mut it = UInterval {
        lo: f64::NEG_INFINITY,
        hi: f64::INFINITY,
        lo_src: NONE,
        hi_src: NONE,
        x_slack: f64::INFINITY,
    };
    for h in rows.iter().chain(extra) {
        let rhs = h.r - h.ax * x;
        if h.au.abs() < 1e-13 {
            if rhs < it.x_slack {
                it.x_slack = rhs;
                it.lo_src = (h.source, h.item);
            }
        } else if h.au > 0.0 {
            let b = rhs / h.au;
            if b < it.hi {
                it.hi = b;
                it.hi_src = (h.source, h.item);
            }
        } else {
            let b = rhs / h.au;
            if b > it.lo {
                it.lo = b;
                it.lo_src = (h.source, h.item);
            }
        }
    }
    for c in cones {
        let h = c.gb * x + c.gc;
        let ga2 = c.ga.norm_squared();
        let d = c.bound;
        if ga2 < 1e-24 {
            let s = (d - h.norm()) / d.abs().max(1e-12);
            if s < it.x_slack {
                it.x_slack = s;
                it.lo_src = (c.source, c.item);
            }
            continue;
        }
        let gh = c.ga.dot(&h);
        let u0 = -gh / ga2;
        let hperp2 = (h.norm_squared() - gh * gh / ga2).max(0.0);
        let disc = d * d - hperp2;
        let w = disc.signum() * disc.abs().sqrt() / ga2.sqrt();
        if u0 + w < it.hi {
            it.hi = u0 + w;
            it.hi_src = (c.source, c.item);
        }
        if u0 - w > it.lo {
            it.lo = u0 - w;
            it.lo_src = (c.source, c.item);
        }
    }
    it
}
