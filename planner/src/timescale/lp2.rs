//! Two-variable LP by Seidel's incremental method (deterministic order):
//! maximise cu·u + cx·x over half-planes (normalised) and the box
//! u ∈ [−U, U], x ∈ [x_lo, x_hi]. Expected O(m) for random order; the rows
//! here are few (≲ 30), so the fixed order costs little.
use super::stage::{HalfPlane, U_BIG, X_BIG};

/// Result of [`maximise`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Lp {
    Optimal {
        u: f64,
        x: f64,
    },
    /// Index (into the row slice) of the row that made the problem infeasible;
    /// `usize::MAX` for the box itself.
    Infeasible {
        row: usize,
    },
}

const EPS: f64 = 1e-10;

/// Tighten [tlo, thi] with lo ≤ p + t·d ≤ hi.
#[inline]
fn box_1d(p: f64, d: f64, lo: f64, hi: f64, tlo: &mut f64, thi: &mut f64) -> bool {
    if d.abs() < 1e-15 {
        return p >= lo - EPS * (1.0 + lo.abs()) && p <= hi + EPS * (1.0 + hi.abs());
    }
    let (a, b) = ((lo - p) / d, (hi - p) / d);
    let (a, b) = if d > 0.0 { (a, b) } else { (b, a) };
    *tlo = tlo.max(a);
    *thi = thi.min(b);
    true
}

/// Maximise cu·u + cx·x subject to `rows` and the box.
pub(crate) fn maximise(rows: &[HalfPlane], cu: f64, cx: f64, x_lo: f64, x_hi: f64) -> Lp {
    let x_hi = x_hi.min(X_BIG);
    if x_lo > x_hi + EPS * (1.0 + x_hi.abs()) {
        return Lp::Infeasible { row: usize::MAX };
    }
    let mut u = if cu > 0.0 {
        U_BIG
    } else if cu < 0.0 {
        -U_BIG
    } else {
        0.0
    };
    let mut x = if cx >= 0.0 { x_hi } else { x_lo };
    for (i, h) in rows.iter().enumerate() {
        if h.au == 0.0 && h.ax == 0.0 {
            if h.r < 0.0 {
                return Lp::Infeasible { row: i };
            }
            continue;
        }
        let scale = 1.0 + h.r.abs();
        if h.slack_violation(u, x) <= EPS * scale {
            continue;
        }
        // Optimum on the line au·u + ax·x = r: z = p + t·d.
        let (pu, px) = (h.au * h.r, h.ax * h.r);
        let (du, dx) = (-h.ax, h.au);
        let (mut tlo, mut thi) = (f64::NEG_INFINITY, f64::INFINITY);
        if !box_1d(pu, du, -U_BIG, U_BIG, &mut tlo, &mut thi)
            || !box_1d(px, dx, x_lo, x_hi, &mut tlo, &mut thi)
        {
            return Lp::Infeasible { row: i };
        }
        for g in &rows[..i] {
            let gd = g.au * du + g.ax * dx;
            let v0 = g.au * pu + g.ax * px;
            if gd.abs() < 1e-13 {
                if v0 > g.r + EPS * (1.0 + g.r.abs()) {
                    return Lp::Infeasible { row: i };
                }
                continue;
            }
            let t = (g.r - v0) / gd;
            if gd > 0.0 {
                thi = thi.min(t);
            } else {
                tlo = tlo.max(t);
            }
        }
        let t = if tlo > thi {
            if tlo - thi > EPS * (1.0 + tlo.abs().max(thi.abs())) {
                return Lp::Infeasible { row: i };
            }
            0.5 * (tlo + thi)
        } else {
            let cd = cu * du + cx * dx;
            if cd > 0.0 {
                thi
            } else if cd < 0.0 {
                tlo
            } else {
                0.0f64.clamp(tlo, thi)
            }
        };
        u = pu + t * du;
        x = px + t * dx;
    }
    Lp::Optimal { u, x }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Brute force: best feasible pairwise intersection (box lines included).
    fn brute(rows: &[HalfPlane], cx: f64, x_lo: f64, x_hi: f64) -> Option<f64> {
        let mut all: Vec<(f64, f64, f64)> = rows.iter().map(|h| (h.au, h.ax, h.r)).collect();
        all.extend([
            (1.0, 0.0, U_BIG),
            (-1.0, 0.0, U_BIG),
            (0.0, 1.0, x_hi),
            (0.0, -1.0, -x_lo),
        ]);
        let mut best: Option<f64> = None;
        for i in 0..all.len() {
            for j in i + 1..all.len() {
                let (a1, b1, r1) = all[i];
                let (a2, b2, r2) = all[j];
                let det = a1 * b2 - a2 * b1;
                if det.abs() < 1e-12 {
                    continue;
                }
                let u = (r1 * b2 - r2 * b1) / det;
                let x = (a1 * r2 - a2 * r1) / det;
                if all
                    .iter()
                    .all(|&(a, b, r)| a * u + b * x <= r + 1e-9 * (1.0 + r.abs()))
                {
                    let v = cx * x;
                    best = Some(best.map_or(v, |bv: f64| bv.max(v)));
                }
            }
        }
        best
    }

    #[test]
    fn seidel_matches_brute_force_on_random_problems() {
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        for case in 0..2000 {
            let m = 2 + (case % 12);
            let rows: Vec<HalfPlane> = (0..m)
                .map(|_| HalfPlane::new(rnd(), rnd(), rnd() + 0.3, 0, 0))
                .collect();
            for cx in [1.0, -1.0] {
                let bf = brute(&rows, cx, 0.0, 5.0);
                match (maximise(&rows, 0.0, cx, 0.0, 5.0), bf) {
                    (Lp::Optimal { x, .. }, Some(v)) => {
                        assert!(
                            (cx * x - v).abs() < 1e-7,
                            "case {case} cx {cx}: seidel {x} brute {v}"
                        )
                    }
                    (Lp::Infeasible { .. }, None) => {}
                    (got, want) => panic!("case {case} cx {cx}: {got:?} vs {want:?}"),
                }
            }
        }
    }
}
