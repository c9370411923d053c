//! C² cubic spline with not-a-knot end conditions (de Boor, "A Practical Guide
//! to Splines", ch. IV): the third derivative is continuous at the second and
//! the second-to-last knot, so any cubic polynomial is reproduced exactly.
//!
//! Two waypoints give the straight line, three the interpolating parabola.
use nalgebra::DVector;

use super::error::SplineError;

/// Vector-valued C² cubic spline q(s) on knots s_0 < … < s_{n−1}.
///
/// On interval i, q_j(s) = c0 + c1 t + c2 t² + c3 t³ with t = s − s_i.
/// Outside [s_0, s_{n−1}] the end polynomials are extrapolated.
#[derive(Debug, Clone, PartialEq)]
pub struct CubicSpline {
    knots: Vec<f64>,
    dim: usize,
    /// coef[(i * dim + j) * 4 + p]: power p of interval i, coordinate j.
    coef: Vec<f64>,
}

impl CubicSpline {
    /// Not-a-knot spline through `points` at knot values `s` (strictly increasing).
    pub fn not_a_knot(s: &[f64], points: &[DVector<f64>]) -> Result<Self, SplineError> {
        validate(s, points)?;
        let n = s.len();
        let dim = points[0].len();
        let h: Vec<f64> = s.windows(2).map(|w| w[1] - w[0]).collect();
        // Second derivatives m[k][j] at the knots.
        let mut m = vec![0.0; n * dim];
        if n == 3 {
            // The single parabola: constant second derivative.
            for j in 0..dim {
                let d0 = (points[1][j] - points[0][j]) / h[0];
                let d1 = (points[2][j] - points[1][j]) / h[1];
                let c = 2.0 * (d1 - d0) / (h[0] + h[1]);
                for k in 0..3 {
                    m[k * dim + j] = c;
                }
            }
        } else if n >= 4 {
            second_derivatives(&h, points, dim, &mut m);
        }
        let mut coef = vec![0.0; (n - 1) * dim * 4];
        for i in 0..n - 1 {
            for j in 0..dim {
                let (y0, y1) = (points[i][j], points[i + 1][j]);
                let (m0, m1) = (m[i * dim + j], m[(i + 1) * dim + j]);
                let hi = h[i];
                let base = (i * dim + j) * 4;
                coef[base] = y0;
                coef[base + 1] = (y1 - y0) / hi - hi * (2.0 * m0 + m1) / 6.0;
                coef[base + 2] = m0 / 2.0;
                coef[base + 3] = (m1 - m0) / (6.0 * hi);
            }
        }
        Ok(Self {
            knots: s.to_vec(),
            dim,
            coef,
        })
    }

    /// Not-a-knot spline through a path file's waypoints, its `s` column (if
    /// any) mapped onto [0, 1], else uniform knots (what `popup retime` times).
    pub fn through_waypoints(w: &popup_model::waypoints::Waypoints) -> Result<Self, SplineError> {
        match &w.s {
            Some(s) => {
                let (a, b) = (s[0], s[s.len() - 1]);
                let u: Vec<f64> = s.iter().map(|x| (x - a) / (b - a)).collect();
                Self::not_a_knot(&u, &w.q)
            }
            None => Self::not_a_knot_uniform(&w.q),
        }
    }

    /// Not-a-knot spline through `points` at uniform knots on [0, 1].
    pub fn not_a_knot_uniform(points: &[DVector<f64>]) -> Result<Self, SplineError> {
        let n = points.len();
        if n < 2 {
            return Err(SplineError::TooFewPoints { got: n });
        }
        let s: Vec<f64> = (0..n).map(|i| i as f64 / (n - 1) as f64).collect();
        Self::not_a_knot(&s, points)
    }

    /// Dimension of q.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Knot values.
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }

    /// (first knot, last knot).
    pub fn range(&self) -> (f64, f64) {
        (self.knots[0], self.knots[self.knots.len() - 1])
    }

    fn interval(&self, s: f64) -> usize {
        let last = self.knots.len() - 2;
        // partition_point: number of knots <= s.
        let p = self.knots.partition_point(|&k| k <= s);
        p.saturating_sub(1).min(last)
    }

    /// q(s), q′(s), q″(s) written into the given vectors (resized if needed).
    pub fn eval_into(
        &self,
        s: f64,
        q: &mut DVector<f64>,
        dq: &mut DVector<f64>,
        ddq: &mut DVector<f64>,
    ) {
        for v in [&mut *q, &mut *dq, &mut *ddq] {
            if v.len() != self.dim {
                *v = DVector::zeros(self.dim);
            }
        }
        let i = self.interval(s);
        let t = s - self.knots[i];
        for j in 0..self.dim {
            let c = &self.coef[(i * self.dim + j) * 4..(i * self.dim + j) * 4 + 4];
            q[j] = c[0] + t * (c[1] + t * (c[2] + t * c[3]));
            dq[j] = c[1] + t * (2.0 * c[2] + 3.0 * t * c[3]);
            ddq[j] = 2.0 * c[2] + 6.0 * t * c[3];
        }
    }

    /// (q(s), q′(s), q″(s)).
    pub fn eval_all(&self, s: f64) -> (DVector<f64>, DVector<f64>, DVector<f64>) {
        let mut q = DVector::zeros(self.dim);
        let mut dq = DVector::zeros(self.dim);
        let mut ddq = DVector::zeros(self.dim);
        self.eval_into(s, &mut q, &mut dq, &mut ddq);
        (q, dq, ddq)
    }

    /// q(s).
    pub fn eval(&self, s: f64) -> DVector<f64> {
        self.eval_all(s).0
    }

    /// q′(s).
    pub fn eval_d1(&self, s: f64) -> DVector<f64> {
        self.eval_all(s).1
    }

    /// q″(s).
    pub fn eval_d2(&self, s: f64) -> DVector<f64> {
        self.eval_all(s).2
    }
}

fn validate(s: &[f64], points: &[DVector<f64>]) -> Result<(), SplineError> {
    if points.len() < 2 {
        return Err(SplineError::TooFewPoints { got: points.len() });
    }
    if s.len() != points.len() {
        return Err(SplineError::CountMismatch {
            knots: s.len(),
            points: points.len(),
        });
    }
    let dim = points[0].len();
    for (i, p) in points.iter().enumerate() {
        if p.len() != dim {
            return Err(SplineError::DimensionMismatch {
                index: i,
                got: p.len(),
                expected: dim,
            });
        }
        if let Some(c) = p.iter().position(|v| !v.is_finite()) {
            return Err(SplineError::NonFinite {
                index: i,
                coordinate: c,
            });
        }
    }
    for i in 0..s.len() {
        let ok = s[i].is_finite() && (i == 0 || s[i] > s[i - 1]);
        if !ok {
            return Err(SplineError::KnotsNotIncreasing {
                index: i,
                value: s[i],
                previous: if i == 0 { f64::NAN } else { s[i - 1] },
            });
        }
    }
    Ok(())
}

/// Second derivatives at the knots for n ≥ 4: the standard moment equations
/// h_{i−1}M_{i−1} + 2(h_{i−1}+h_i)M_i + h_i M_{i+1} = 6(δ_i − δ_{i−1}) at the
/// interior knots, with M_0 and M_{n−1} eliminated through the not-a-knot
/// conditions h_1 M_0 − (h_0+h_1) M_1 + h_0 M_2 = 0 (and its mirror), which
/// leaves a tridiagonal system in M_1 … M_{n−2} (solved by the Thomas algorithm
/// for all coordinates at once).
fn second_derivatives(h: &[f64], points: &[DVector<f64>], dim: usize, m: &mut [f64]) {
    let n = points.len();
    let k = n - 2; // unknowns M_1..M_{n-2}
    let mut lower = vec![0.0; k];
    let mut diag = vec![0.0; k];
    let mut upper = vec![0.0; k];
    let mut rhs = vec![0.0; k * dim];
    for r in 0..k {
        let i = r + 1;
        lower[r] = h[i - 1];
        diag[r] = 2.0 * (h[i - 1] + h[i]);
        upper[r] = h[i];
        for j in 0..dim {
            let d0 = (points[i][j] - points[i - 1][j]) / h[i - 1];
            let d1 = (points[i + 1][j] - points[i][j]) / h[i];
            rhs[r * dim + j] = 6.0 * (d1 - d0);
        }
    }
    // M_0 = ((h0+h1) M_1 − h0 M_2) / h1 substituted into the first row.
    let (h0, h1) = (h[0], h[1]);
    diag[0] += lower[0] * (h0 + h1) / h1;
    upper[0] -= lower[0] * h0 / h1;
    lower[0] = 0.0;
    // M_{n−1} = ((a+b) M_{n−2} − b M_{n−3}) / a with a = h_{n−3}, b = h_{n−2}.
    let (a, b) = (h[n - 3], h[n - 2]);
    let last = k - 1;
    diag[last] += upper[last] * (a + b) / a;
    lower[last] -= upper[last] * b / a;
    upper[last] = 0.0;
    // Thomas algorithm.
    for r in 1..k {
        let w = lower[r] / diag[r - 1];
        diag[r] -= w * upper[r - 1];
        for j in 0..dim {
            rhs[r * dim + j] -= w * rhs[(r - 1) * dim + j];
        }
    }
    for j in 0..dim {
        rhs[last * dim + j] /= diag[last];
    }
    for r in (0..last).rev() {
        for j in 0..dim {
            rhs[r * dim + j] = (rhs[r * dim + j] - upper[r] * rhs[(r + 1) * dim + j]) / diag[r];
        }
    }
    for r in 0..k {
        for j in 0..dim {
            m[(r + 1) * dim + j] = rhs[r * dim + j];
        }
    }
    for j in 0..dim {
        let (m1, m2) = (m[dim + j], m[2 * dim + j]);
        m[j] = ((h0 + h1) * m1 - h0 * m2) / h1;
        let (mm2, mm3) = (m[(n - 2) * dim + j], m[(n - 3) * dim + j]);
        m[(n - 1) * dim + j] = ((a + b) * mm2 - b * mm3) / a;
    }
}
