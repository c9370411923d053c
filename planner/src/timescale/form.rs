//! The canonical constraint form at one grid point (TOPP-RA style).
//!
//! With a = s̈ and b = ṡ², every constraint is one of
//! - a linear row `lo ≤ ca·a + cb·b + c ≤ hi`,
//! - a second-order-cone row `‖g_a·a + g_b·b + g_c‖ ≤ bound`, where
//!   g = P·W has already been projected by the selector P (at most 3 rows),
//! - a bound `b_lo ≤ b ≤ b_hi`.
//!
//! Solvers see only this form. Each row carries the index of the constraint
//! that emitted it (`source`) and a sub-index (`item`, e.g. the joint or the
//! section) for diagnostics.
use nalgebra::{Vector3, Vector6};

/// `lo ≤ ca·a + cb·b + c ≤ hi` (either side may be infinite).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearRow {
    pub ca: f64,
    pub cb: f64,
    pub c: f64,
    pub lo: f64,
    pub hi: f64,
    pub source: u32,
    pub item: u32,
}

impl LinearRow {
    /// Value of the row expression at (a, b).
    pub fn value(&self, a: f64, b: f64) -> f64 {
        self.ca * a + self.cb * b + self.c
    }

    /// Relative violation at (a, b): positive when violated, in units of the
    /// bound magnitude (absolute if the bound is zero).
    pub fn violation(&self, a: f64, b: f64) -> f64 {
        let v = self.value(a, b);
        let up = if self.hi.is_finite() {
            (v - self.hi) / self.hi.abs().max(1e-12)
        } else {
            f64::NEG_INFINITY
        };
        let dn = if self.lo.is_finite() {
            (self.lo - v) / self.lo.abs().max(1e-12)
        } else {
            f64::NEG_INFINITY
        };
        up.max(dn)
    }
}

/// `‖ga·a + gb·b + gc‖ ≤ bound` with vectors of dimension `dim` ≤ 3
/// (unused components are zero).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConeRow {
    pub ga: Vector3<f64>,
    pub gb: Vector3<f64>,
    pub gc: Vector3<f64>,
    pub dim: usize,
    pub bound: f64,
    pub source: u32,
    pub item: u32,
}

impl ConeRow {
    /// Cone ‖P·(W_a a + W_b b + W_c)‖ ≤ bound for a wrench-like 6-vector with
    /// P selecting the components `select` (at most 3).
    pub fn from_selector(
        select: &[usize],
        w: &[Vector6<f64>; 3],
        bound: f64,
        source: u32,
        item: u32,
    ) -> Self {
        let mut ga = Vector3::zeros();
        let mut gb = Vector3::zeros();
        let mut gc = Vector3::zeros();
        for (r, &i) in select.iter().take(3).enumerate() {
            ga[r] = w[0][i];
            gb[r] = w[1][i];
            gc[r] = w[2][i];
        }
        Self {
            ga,
            gb,
            gc,
            dim: select.len().min(3),
            bound,
            source,
            item,
        }
    }

    /// ‖ga·a + gb·b + gc‖.
    pub fn norm(&self, a: f64, b: f64) -> f64 {
        (self.ga * a + self.gb * b + self.gc).norm()
    }

    /// Relative violation at (a, b).
    pub fn violation(&self, a: f64, b: f64) -> f64 {
        (self.norm(a, b) - self.bound) / self.bound.abs().max(1e-12)
    }
}

/// Everything emitted at one grid point.
#[derive(Debug, Clone, PartialEq)]
pub struct PointRows {
    pub linear: Vec<LinearRow>,
    pub cones: Vec<ConeRow>,
    /// b ≥ b_lo (b_lo ≥ 0 always).
    pub b_lo: f64,
    /// b ≤ b_hi (may be +∞).
    pub b_hi: f64,
    /// (source, item) of the tightest upper bound on b.
    pub b_hi_source: Option<(u32, u32)>,
    /// (source, item) of the tightest lower bound on b.
    pub b_lo_source: Option<(u32, u32)>,
}

impl Default for PointRows {
    fn default() -> Self {
        Self {
            linear: Vec::new(),
            cones: Vec::new(),
            b_lo: 0.0,
            b_hi: f64::INFINITY,
            b_hi_source: None,
            b_lo_source: None,
        }
    }
}

impl PointRows {
    /// Clear for reuse.
    pub fn clear(&mut self) {
        self.linear.clear();
        self.cones.clear();
        self.b_lo = 0.0;
        self.b_hi = f64::INFINITY;
        self.b_hi_source = None;
        self.b_lo_source = None;
    }

    /// Tighten b ≤ value.
    pub fn bound_b_above(&mut self, value: f64, source: u32, item: u32) {
        if value < self.b_hi {
            self.b_hi = value;
            self.b_hi_source = Some((source, item));
        }
    }

    /// Tighten b ≥ value.
    pub fn bound_b_below(&mut self, value: f64, source: u32, item: u32) {
        if value > self.b_lo {
            self.b_lo = value;
            self.b_lo_source = Some((source, item));
        }
    }

    /// Largest relative violation at (a, b) and the (source, item) causing it.
    pub fn worst_violation(&self, a: f64, b: f64) -> (f64, Option<(u32, u32)>) {
        let mut worst = (f64::NEG_INFINITY, None);
        let mut take = |v: f64, who: Option<(u32, u32)>| {
            if v > worst.0 {
                worst = (v, who);
            }
        };
        if self.b_hi.is_finite() {
            take(
                (b - self.b_hi) / self.b_hi.abs().max(1e-12),
                self.b_hi_source,
            );
        }
        if self.b_lo > 0.0 {
            take((self.b_lo - b) / self.b_lo, self.b_lo_source);
        }
        for r in &self.linear {
            take(r.violation(a, b), Some((r.source, r.item)));
        }
        for c in &self.cones {
            take(c.violation(a, b), Some((c.source, c.item)));
        }
        worst
    }
}
