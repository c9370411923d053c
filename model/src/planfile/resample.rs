//! A plan's samples at a fixed rate, as `popup export` uploads them: q and
//! q̇ by cubic Hermite interpolation between samples (C¹, exact at the
//! samples), q̈ and τ linearly.

use super::PlanSample;

/// One exported time step (joint side, SI units, before scaling).
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// s
    pub t: f64,
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub qdd: Vec<f64>,
    /// N·m (N for a prismatic joint); `None` when the plan has no torques.
    pub tau: Option<Vec<f64>>,
}

/// Cubic Hermite interpolation of (q, q̇) between two samples at time `t`.
fn hermite(a: &PlanSample, b: &PlanSample, t: f64) -> (Vec<f64>, Vec<f64>) {
    let h = b.t - a.t;
    if h <= 0.0 {
        return (a.q.clone(), a.qd.clone());
    }
    let u = ((t - a.t) / h).clamp(0.0, 1.0);
    let (u2, u3) = (u * u, u * u * u);
    let (h00, h10, h01, h11) = (
        2.0 * u3 - 3.0 * u2 + 1.0,
        u3 - 2.0 * u2 + u,
        -2.0 * u3 + 3.0 * u2,
        u3 - u2,
    );
    let (d00, d10, d01, d11) = (
        6.0 * u2 - 6.0 * u,
        3.0 * u2 - 4.0 * u + 1.0,
        -6.0 * u2 + 6.0 * u,
        3.0 * u2 - 2.0 * u,
    );
    let q = (0..a.q.len())
        .map(|j| h00 * a.q[j] + h10 * h * a.qd[j] + h01 * b.q[j] + h11 * h * b.qd[j])
        .collect();
    let qd = (0..a.q.len())
        .map(|j| (d00 * a.q[j] + d01 * b.q[j]) / h + d10 * a.qd[j] + d11 * b.qd[j])
        .collect();
    (q, qd)
}

/// Linear interpolation between two samples' vectors (accelerations, torques).
fn lerp(a: &[f64], b: &[f64], u: f64) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x + u * (y - x)).collect()
}

/// The plan resampled at `rate` Hz from t = 0 to its last sample (included):
/// q and q̇ by cubic Hermite interpolation, q̈ and τ linearly between samples
/// (τ only when every sample has one per joint).
pub fn resample(samples: &[PlanSample], rate: f64) -> Vec<Row> {
    let Some(last) = samples.last() else {
        return Vec::new();
    };
    let nq = last.q.len();
    let has_tau = samples.iter().all(|s| s.tau.len() == nq);
    let n = (last.t * rate).floor() as usize;
    let mut out = Vec::with_capacity(n + 2);
    let row = |a: &PlanSample, b: &PlanSample, t: f64| {
        let (q, qd) = hermite(a, b, t);
        let h = b.t - a.t;
        let u = if h > 0.0 {
            ((t - a.t) / h).clamp(0.0, 1.0)
        } else {
            0.0
        };
        Row {
            t,
            q,
            qd,
            qdd: lerp(&a.qdd, &b.qdd, u),
            tau: has_tau.then(|| lerp(&a.tau, &b.tau, u)),
        }
    };
    let mut k = 0;
    for i in 0..=n {
        let t = i as f64 / rate;
        while k + 2 < samples.len() && samples[k + 1].t < t {
            k += 1;
        }
        let b = &samples[(k + 1).min(samples.len() - 1)];
        out.push(row(&samples[k], b, t));
    }
    if out.last().is_some_and(|r| r.t < last.t - 1e-12) {
        out.push(row(last, last, last.t));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planfile::EeSample;

    fn sample(t: f64, q: f64, qd: f64) -> PlanSample {
        PlanSample {
            t,
            q: vec![q],
            qd: vec![qd],
            qdd: vec![0.0],
            tau: vec![],
            sections: vec![],
            ee: EeSample {
                position: [0.0; 3],
                quaternion: [0.0, 0.0, 0.0, 1.0],
                speed: 0.0,
                angular_speed: 0.0,
                accel: 0.0,
                angular_accel: 0.0,
            },
        }
    }

    /// Hermite interpolation reproduces a cubic exactly: q = t³, q̇ = 3t².
    #[test]
    fn resampling_reproduces_a_cubic() {
        let samples: Vec<_> = (0..=10)
            .map(|i| i as f64 * 0.1)
            .map(|t| sample(t, t * t * t, 3.0 * t * t))
            .collect();
        let rows = resample(&samples, 37.0);
        assert_eq!(rows.first().unwrap().t, 0.0);
        assert!((rows.last().unwrap().t - 1.0).abs() < 1e-12);
        for r in rows {
            let t = r.t;
            assert!((r.q[0] - t * t * t).abs() < 1e-12, "t = {t}");
            assert!((r.qd[0] - 3.0 * t * t).abs() < 1e-10, "t = {t}");
            assert!(r.tau.is_none(), "samples without torques export none");
        }
    }
}
