//! A not-a-knot cubic interpolant of vector samples, used only to *check* that
//! decimated knots reproduce the dense IK solution (the trajectory spline
//! itself belongs to `planner::spline`).

use nalgebra::{DMatrix, DVector};

/// Not-a-knot cubic spline through `(x_i, y_i)` with vector values; for three
/// points it is the interpolating parabola, for two the straight line.
#[derive(Debug, Clone, PartialEq)]
pub struct NotAKnotCubic {
    x: Vec<f64>,
    /// n×dim sample values.
    y: DMatrix<f64>,
    /// n×dim second derivatives at the knots.
    m: DMatrix<f64>,
}

impl NotAKnotCubic {
    /// Interpolant through `x` (strictly increasing, ≥ 2 points) and `y` (all of
    /// the same length). Returns `None` for bad input.
    pub fn new(x: &[f64], y: &[DVector<f64>]) -> Option<Self> {
        let n = x.len();
        if n < 2
            || y.len() != n
            || x.windows(2)
                .any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
        {
            return None;
        }
        let dim = y[0].len();
        if y.iter().any(|v| v.len() != dim) {
            return None;
        }
        let yy = DMatrix::from_fn(n, dim, |i, d| y[i][d]);
        let m = match n {
            2 => DMatrix::zeros(2, dim),
            3 => {
                // parabola: constant second derivative 2·f[x0, x1, x2]
                let (h0, h1) = (x[1] - x[0], x[2] - x[1]);
                DMatrix::from_fn(3, dim, |_, d| {
                    let s0 = (yy[(1, d)] - yy[(0, d)]) / h0;
                    let s1 = (yy[(2, d)] - yy[(1, d)]) / h1;
                    2.0 * (s1 - s0) / (h0 + h1)
                })
            }
            _ => {
                let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
                let mut a = DMatrix::zeros(n, n);
                let mut b = DMatrix::zeros(n, dim);
                // not-a-knot at x_1: third derivative continuous
                a[(0, 0)] = h[1];
                a[(0, 1)] = -(h[0] + h[1]);
                a[(0, 2)] = h[0];
                for i in 1..n - 1 {
                    a[(i, i - 1)] = h[i - 1];
                    a[(i, i)] = 2.0 * (h[i - 1] + h[i]);
                    a[(i, i + 1)] = h[i];
                    for d in 0..dim {
                        b[(i, d)] = 6.0
                            * ((yy[(i + 1, d)] - yy[(i, d)]) / h[i]
                                - (yy[(i, d)] - yy[(i - 1, d)]) / h[i - 1]);
                    }
                }
                // not-a-knot at x_{n-2}
                a[(n - 1, n - 3)] = h[n - 2];
                a[(n - 1, n - 2)] = -(h[n - 3] + h[n - 2]);
                a[(n - 1, n - 1)] = h[n - 3];
                a.lu().solve(&b)?
            }
        };
        Some(NotAKnotCubic {
            x: x.to_vec(),
            y: yy,
            m,
        })
    }

    /// Value at `x` (extrapolated by the end pieces outside the knot range).
    pub fn eval(&self, x: f64) -> DVector<f64> {
        let n = self.x.len();
        let i = self.x[1..n - 1].partition_point(|&k| k <= x);
        let h = self.x[i + 1] - self.x[i];
        let t = x - self.x[i];
        DVector::from_fn(self.y.ncols(), |d, _| {
            let (y0, y1) = (self.y[(i, d)], self.y[(i + 1, d)]);
            let (m0, m1) = (self.m[(i, d)], self.m[(i + 1, d)]);
            let slope = (y1 - y0) / h - h * (2.0 * m0 + m1) / 6.0;
            y0 + t * (slope + t * (0.5 * m0 + t * (m1 - m0) / (6.0 * h)))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reproduces_a_cubic_exactly_on_a_nonuniform_grid() {
        let f =
            |x: f64| DVector::from_vec(vec![1.0 - 2.0 * x + 0.5 * x * x - 3.0 * x * x * x, x * x]);
        let xs = [0.0, 0.1, 0.35, 0.4, 0.7, 1.0];
        let ys: Vec<_> = xs.iter().map(|&x| f(x)).collect();
        let c = NotAKnotCubic::new(&xs, &ys).unwrap();
        for k in 0..=50 {
            let x = k as f64 / 50.0;
            assert!((c.eval(x) - f(x)).amax() < 1e-12, "x = {x}");
        }
    }

    #[test]
    fn three_points_give_the_parabola_two_the_line() {
        let f = |x: f64| DVector::from_vec(vec![2.0 + x - 4.0 * x * x]);
        let xs = [0.0, 0.3, 1.0];
        let c = NotAKnotCubic::new(&xs, &xs.map(f)).unwrap();
        assert!((c.eval(0.77) - f(0.77)).amax() < 1e-13);
        let l = NotAKnotCubic::new(&[0.0, 2.0], &[f(0.0), f(2.0)]).unwrap();
        let mid = (f(0.0) + f(2.0)) * 0.5;
        assert!((l.eval(1.0) - mid).amax() < 1e-14);
        assert!(NotAKnotCubic::new(&[0.0, 0.0], &[f(0.0), f(1.0)]).is_none());
    }

    #[test]
    fn converges_fourth_order_on_a_smooth_function() {
        let err = |n: usize| {
            let xs: Vec<f64> = (0..n).map(|i| i as f64 / (n - 1) as f64).collect();
            let ys: Vec<_> = xs
                .iter()
                .map(|&x| DVector::from_vec(vec![(3.0 * x).sin()]))
                .collect();
            let c = NotAKnotCubic::new(&xs, &ys).unwrap();
            (0..=400)
                .map(|k| k as f64 / 400.0)
                .map(|x| (c.eval(x)[0] - (3.0 * x).sin()).abs())
                .fold(0.0, f64::max)
        };
        let (e1, e2) = (err(41), err(81));
        let order = (e1 / e2).log2();
        assert!(
            order > 3.5 && order < 4.5,
            "order {order}, errors {e1:e} {e2:e}"
        );
    }
}
