//! Stages in the solver variables (u, x) = (a_k, b_k).
//!
//! Stage k < N carries the half-planes `au·u + ax·x ≤ r` (normalised so that
//! ‖(au, ax)‖ = 1) and the cones of point k — and, with interpolation, those
//! of point k+1 rewritten through b_{k+1} = x + 2Δ_k·u. Stage N carries the
//! rows of the last point with u free.
use std::ops::Range;

use nalgebra::Vector3;

use super::form::{ConeRow, LinearRow, PointRows};

/// Source tag of the rows x + 2Δu ∈ K_{k+1} added by reachability analysis.
pub(crate) const SRC_NEXT: u32 = u32::MAX - 1;

/// `au·u + ax·x ≤ r`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HalfPlane {
    pub au: f64,
    pub ax: f64,
    pub r: f64,
    pub source: u32,
    pub item: u32,
}

impl HalfPlane {
    /// Normalised half-plane; a zero normal keeps r's sign (−1 or 0 after
    /// normalisation by |r|) so that infeasible constants stay infeasible.
    pub fn new(au: f64, ax: f64, r: f64, source: u32, item: u32) -> Self {
        Self::with_norm((au * au + ax * ax).sqrt(), au, ax, r, source, item)
    }

    /// [`HalfPlane::new`] with the norm of (au, ax) given as `n` (it is the
    /// same for both sides of a row).
    #[inline]
    fn with_norm(n: f64, au: f64, ax: f64, r: f64, source: u32, item: u32) -> Self {
        if n > 1e-300 {
            let inv = 1.0 / n;
            Self {
                au: au * inv,
                ax: ax * inv,
                r: r * inv,
                source,
                item,
            }
        } else {
            Self {
                au: 0.0,
                ax: 0.0,
                r: if r < 0.0 { -1.0 } else { 0.0 },
                source,
                item,
            }
        }
    }

    /// au·u + ax·x − r.
    #[inline]
    pub fn slack_violation(&self, u: f64, x: f64) -> f64 {
        self.au * u + self.ax * x - self.r
    }
}

/// `‖ga·u + gb·x + gc‖ ≤ bound`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StageCone {
    pub ga: Vector3<f64>,
    pub gb: Vector3<f64>,
    pub gc: Vector3<f64>,
    pub dim: usize,
    pub bound: f64,
    pub source: u32,
    pub item: u32,
    /// ‖ga‖² and ‖ga‖, computed once ([`StageCone::new`]): the u-interval
    /// at fixed x divides by both.
    pub ga2: f64,
    pub ga_norm: f64,
}

impl StageCone {
    /// The cone with ‖ga‖², ‖ga‖ computed.
    pub fn new(
        (ga, gb, gc): (Vector3<f64>, Vector3<f64>, Vector3<f64>),
        dim: usize,
        bound: f64,
        source: u32,
        item: u32,
    ) -> Self {
        let ga2 = ga.norm_squared();
        Self {
            ga,
            gb,
            gc,
            dim,
            bound,
            source,
            item,
            ga2,
            ga_norm: ga2.sqrt(),
        }
    }
}

/// One stage of the discretised problem.
#[derive(Debug, Clone, PartialEq)]
pub struct Stage {
    /// Path parameter of the stage's grid point.
    pub s: f64,
    /// Δ_k = s_{k+1} − s_k (0 for the last stage).
    pub delta: f64,
    /// Where its half-planes and cones are in [`super::stages::Stages`]
    /// (indices over all its parts, as if back to back).
    pub half: Range<usize>,
    pub cones: Range<usize>,
    /// The part of [`super::stages::Stages`] that holds its rows.
    pub part: u32,
    pub x_lo: f64,
    pub x_hi: f64,
    pub x_lo_src: Option<(u32, u32)>,
    pub x_hi_src: Option<(u32, u32)>,
    /// Whether b ≤ x_hi bounds the stage polygon (else the stage's own rows
    /// imply it and the convex program leaves it out).
    pub x_hi_binds: bool,
}

/// The half-planes of `row` with coefficients (au, ax), its norm computed
/// once for both sides.
fn push_linear(half: &mut Vec<HalfPlane>, row: &LinearRow, au: f64, ax: f64) {
    let n = (au * au + ax * ax).sqrt();
    let (source, item) = (row.source, row.item);
    if row.hi.is_finite() {
        half.push(HalfPlane::with_norm(
            n,
            au,
            ax,
            row.hi - row.c,
            source,
            item,
        ));
    }
    if row.lo.is_finite() {
        half.push(HalfPlane::with_norm(
            n,
            -au,
            -ax,
            row.c - row.lo,
            source,
            item,
        ));
    }
}

fn push_cone(cones: &mut Vec<StageCone>, c: &ConeRow, ga: Vector3<f64>, gb: Vector3<f64>) {
    cones.push(StageCone::new(
        (ga, gb, c.gc),
        c.dim,
        c.bound,
        c.source,
        c.item,
    ));
}

/// Append the rows of stage k — those of point k and (interpolation) of
/// point k+1 — to `half` and `cones`, and return the stage.
pub(crate) fn build_stage(
    s: f64,
    delta: f64,
    own: &PointRows,
    next: Option<&PointRows>,
    half: &mut Vec<HalfPlane>,
    cones: &mut Vec<StageCone>,
) -> Stage {
    let (h0, c0) = (half.len(), cones.len());
    for r in &own.linear {
        push_linear(half, r, r.ca, r.cb);
    }
    for c in &own.cones {
        push_cone(cones, c, c.ga, c.gb);
    }
    if let Some(nx) = next {
        let t = 2.0 * delta;
        for r in &nx.linear {
            push_linear(half, r, r.ca + t * r.cb, r.cb);
        }
        for c in &nx.cones {
            push_cone(cones, c, c.ga + c.gb * t, c.gb);
        }
        // The b bounds of point k+1 are enforced by stage k+1 itself (and by
        // x + 2Δu ∈ K_{k+1} in reachability), so they are not repeated here.
    }
    Stage {
        s,
        delta,
        half: h0..half.len(),
        cones: c0..cones.len(),
        part: 0,
        x_lo: own.b_lo,
        x_hi: own.b_hi,
        x_lo_src: own.b_lo_source,
        x_hi_src: own.b_hi_source,
        x_hi_binds: true,
    }
}

/// Box half-width on u used where nothing else bounds it.
pub(crate) const U_BIG: f64 = 1e9;
/// Upper bound on x used where nothing else bounds it.
pub(crate) const X_BIG: f64 = 1e9;

#[derive(Clone, Copy)]
struct Vertex {
    u: f64,
    x: f64,
    /// Line index of the edge from this vertex to the next.
    edge: usize,
}

fn line(lines_box: &[(f64, f64, f64); 4], half: &[HalfPlane], i: usize) -> (f64, f64, f64) {
    if i < 4 {
        lines_box[i]
    } else {
        let h = &half[i - 4];
        (h.au, h.ax, h.r)
    }
}

/// Feasible polygon of the linear rows of a stage, by successive clipping of
/// the box u ∈ [−U, U], x ∈ [x_lo, min(x_hi, X)] (vertices are always computed
/// as intersections of two labelled lines, so the huge box does not cost
/// precision). Returns which half-planes bound an edge of the polygon (the
/// others cannot bind within the stage) and whether x ≤ x_hi does, or the
/// index of the half-plane that emptied it.
pub(crate) fn nonredundant(
    half: &[HalfPlane],
    x_lo: f64,
    x_hi: f64,
) -> Result<(Vec<bool>, bool), usize> {
    let xh = x_hi.min(X_BIG);
    if x_lo > xh {
        return Err(usize::MAX);
    }
    let mut keep = vec![false; half.len()];
    if xh - x_lo <= 1e-12 * (1.0 + xh.abs()) {
        // Degenerate box: keep everything, feasibility is checked in 1-D.
        keep.iter_mut().for_each(|k| *k = true);
        return Ok((keep, true));
    }
    let lb = [
        (1.0, 0.0, U_BIG),
        (0.0, 1.0, xh),
        (-1.0, 0.0, U_BIG),
        (0.0, -1.0, -x_lo),
    ];
    let mut poly = vec![
        Vertex {
            u: -U_BIG,
            x: x_lo,
            edge: 3,
        },
        Vertex {
            u: U_BIG,
            x: x_lo,
            edge: 0,
        },
        Vertex {
            u: U_BIG,
            x: xh,
            edge: 1,
        },
        Vertex {
            u: -U_BIG,
            x: xh,
            edge: 2,
        },
    ];
    let mut next: Vec<Vertex> = Vec::with_capacity(16);
    let mut f: Vec<f64> = Vec::with_capacity(16);
    let mut inside: Vec<bool> = Vec::with_capacity(16);
    for (hi, h) in half.iter().enumerate() {
        if h.au == 0.0 && h.ax == 0.0 {
            if h.r < 0.0 {
                return Err(hi);
            }
            continue;
        }
        let li = hi + 4;
        f.clear();
        inside.clear();
        let (mut any_in, mut any_out) = (false, false);
        for v in &poly {
            let fv = h.slack_violation(v.u, v.x);
            let tol = 1e-12 * (h.r.abs() + (h.au * v.u).abs() + (h.ax * v.x).abs());
            let ins = fv <= tol;
            any_in |= ins;
            any_out |= !ins;
            f.push(fv);
            inside.push(ins);
        }
        if !any_out {
            continue;
        }
        if !any_in {
            return Err(hi);
        }
        next.clear();
        let n = poly.len();
        for i in 0..n {
            let j = (i + 1) % n;
            let (vi, vj) = (poly[i], poly[j]);
            if inside[i] {
                next.push(vi);
                if !inside[j] {
                    let p = cross_point(
                        line(&lb, half, vi.edge),
                        (h.au, h.ax, h.r),
                        &vi,
                        &vj,
                        f[i],
                        f[j],
                    );
                    next.push(Vertex {
                        u: p.0,
                        x: p.1,
                        edge: li,
                    });
                }
            } else if inside[j] {
                let p = cross_point(
                    line(&lb, half, vi.edge),
                    (h.au, h.ax, h.r),
                    &vi,
                    &vj,
                    f[i],
                    f[j],
                );
                next.push(Vertex {
                    u: p.0,
                    x: p.1,
                    edge: vi.edge,
                });
            }
        }
        std::mem::swap(&mut poly, &mut next);
        if poly.is_empty() {
            return Err(hi);
        }
    }
    for v in &poly {
        if v.edge >= 4 {
            keep[v.edge - 4] = true;
        }
    }
    let x_hi_binds = poly.iter().any(|v| v.edge == 1);
    Ok((keep, x_hi_binds))
}

/// Intersection of the edge line l1 with the clipping line l2; falls back to
/// interpolation between the edge's end points if they are nearly parallel.
fn cross_point(
    l1: (f64, f64, f64),
    l2: (f64, f64, f64),
    vi: &Vertex,
    vj: &Vertex,
    fi: f64,
    fj: f64,
) -> (f64, f64) {
    let det = l1.0 * l2.1 - l2.0 * l1.1;
    if det.abs() > 1e-14 {
        let u = (l1.2 * l2.1 - l2.2 * l1.1) / det;
        let x = (l1.0 * l2.2 - l2.0 * l1.2) / det;
        (u, x)
    } else {
        let t = fi / (fi - fj);
        (vi.u + t * (vj.u - vi.u), vi.x + t * (vj.x - vi.x))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_outside_the_polygon_are_dropped_and_an_empty_one_names_its_row() {
        // u ≤ 1, u ≥ −1, x ≤ 2 (binding), u + x ≤ 10 (redundant), x ∈ [0, 5].
        let half = [
            HalfPlane::new(1.0, 0.0, 1.0, 0, 0),
            HalfPlane::new(-1.0, 0.0, 1.0, 0, 1),
            HalfPlane::new(0.0, 1.0, 2.0, 1, 0),
            HalfPlane::new(1.0, 1.0, 10.0, 2, 0),
        ];
        assert_eq!(
            nonredundant(&half, 0.0, 5.0),
            Ok((vec![true, true, true, false], false))
        );
        // with x_hi = 1.5 the bound binds and x ≤ 2 does not
        assert_eq!(
            nonredundant(&half, 0.0, 1.5),
            Ok((vec![true, true, false, false], true))
        );
        // x ≥ 3 contradicts x ≤ 2 (row index 1)
        let bad = [half[2], HalfPlane::new(0.0, -1.0, -3.0, 3, 0)];
        assert_eq!(nonredundant(&bad, 0.0, 5.0), Err(1));
    }
}
