//! Input shaping of a sampled trajectory, to end a motion without residual vibration
//! of a lightly damped mode (Singer & Seering, "Preshaping command inputs to reduce
//! system vibration", J. Dyn. Sys. Meas. Control 112, 1990; the ZV and ZVD shapers).
//!
//! A shaper is a train of impulses (t_i, A_i), ΣA_i = 1; the shaped reference is the
//! convolution q_s(t) = Σ A_i q(t − t_i), with q held at its ends outside [0, T]. A
//! mode of frequency ω and damping ζ is left with the residual amplitude
//! V(ω, ζ) = e^{−ζω t_n} |Σ A_i e^{ζω t_i} e^{j ω_d t_i}| of the unshaped one
//! ([`Shaper::residual_ratio`]; ω_d = ω√(1−ζ²)). ZV (two impulses, half a damped
//! period apart) zeroes it at the design mode; ZVD (three, a full period) also zeroes
//! its derivative in ω, for a mode whose frequency changes along the motion. The cost
//! is the shaper's length: half a period (ZV) or a period (ZVD) added to the motion.
//!
//! The shaped joint velocities and accelerations are convex combinations of the
//! planned ones, so box limits on them still hold; the path itself is blended
//! (points at s(t − t_i) averaged), and torques, section moments and the EE path are
//! recomputed on the shaped samples and checked again by the flexible check.

use serde::{Deserialize, Serialize};

use crate::timescale::Sample;

/// Which shaper.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ShaperKind {
    /// Zero vibration: two impulses, half a damped period apart.
    Zv,
    /// Zero vibration and derivative: three impulses over a damped period.
    Zvd,
}

/// An input shaper designed for one mode.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Shaper {
    pub kind: ShaperKind,
    /// Hz, the design mode's undamped frequency.
    pub frequency: f64,
    /// The design mode's damping ratio, in [0, 1).
    pub damping: f64,
    /// (time s, amplitude), times from 0, amplitudes summing to 1.
    pub impulses: Vec<(f64, f64)>,
}

impl Shaper {
    /// The `kind` shaper for the mode (`frequency` Hz > 0, `damping` in [0, 1)), its
    /// impulse times rounded to multiples of `step` s (the sample period; `0` = exact).
    /// K = exp(−ζπ/√(1−ζ²)); ZV: [1, K]/(1+K) at [0, T_d/2]; ZVD: [1, 2K, K²]/(1+K)²
    /// at [0, T_d/2, T_d], T_d = 1/(f√(1−ζ²)).
    pub fn new(kind: ShaperKind, frequency: f64, damping: f64, step: f64) -> Self {
        let z = damping.clamp(0.0, 0.99);
        let root = (1.0 - z * z).sqrt();
        let k = (-z * std::f64::consts::PI / root).exp();
        let half = 0.5 / (frequency * root);
        let round = |t: f64| {
            if step > 0.0 {
                (t / step).round() * step
            } else {
                t
            }
        };
        let impulses = match kind {
            ShaperKind::Zv => vec![(0.0, 1.0 / (1.0 + k)), (round(half), k / (1.0 + k))],
            ShaperKind::Zvd => {
                let d = (1.0 + k) * (1.0 + k);
                vec![
                    (0.0, 1.0 / d),
                    (round(half), 2.0 * k / d),
                    (round(2.0 * half), k * k / d),
                ]
            }
        };
        Self {
            kind,
            frequency,
            damping: z,
            impulses,
        }
    }

    /// s, the time the shaper adds to a motion (its last impulse).
    pub fn length(&self) -> f64 {
        self.impulses.last().map_or(0.0, |i| i.0)
    }

    /// The residual vibration of a mode (`frequency` Hz, `damping`) after the shaped
    /// input, as a fraction of the unshaped one (module doc).
    pub fn residual_ratio(&self, frequency: f64, damping: f64) -> f64 {
        let w = 2.0 * std::f64::consts::PI * frequency;
        let wd = w * (1.0 - damping * damping).max(0.0).sqrt();
        let tn = self.length();
        let (mut c, mut s) = (0.0, 0.0);
        for &(t, a) in &self.impulses {
            let e = (damping * w * (t - tn)).exp();
            c += a * e * (wd * t).cos();
            s += a * e * (wd * t).sin();
        }
        c.hypot(s)
    }

    /// `samples` (at `rate_hz` from t = 0, the last one at the end) shaped: q, q̇, q̈
    /// and s, ṡ, s̈ convolved with the impulses, at the same rate until the end of
    /// the longer motion. Torques, moments and EE figures are cleared (recompute them
    /// on the shaped state).
    pub fn shape(&self, samples: &[Sample], rate_hz: f64) -> Vec<Sample> {
        let Some(last) = samples.last() else {
            return Vec::new();
        };
        let duration = last.t + self.length();
        let at = |t: f64| -> Sample { interpolate(samples, rate_hz, t) };
        let count = (duration * rate_hz).floor() as usize;
        let mut times: Vec<f64> = (0..=count).map(|i| i as f64 / rate_hz).collect();
        if duration - count as f64 / rate_hz > 1e-9 {
            times.push(duration);
        }
        times
            .into_iter()
            .map(|t| {
                let n = last.q.len();
                let mut out =
                    Sample::state(t, 0.0, 0.0, 0.0, vec![0.0; n], vec![0.0; n], vec![0.0; n]);
                for &(ti, a) in &self.impulses {
                    let x = at(t - ti);
                    out.s += a * x.s;
                    out.sd += a * x.sd;
                    out.sdd += a * x.sdd;
                    for j in 0..out.q.len() {
                        out.q[j] += a * x.q[j];
                        out.qd[j] += a * x.qd[j];
                        out.qdd[j] += a * x.qdd[j];
                    }
                }
                out
            })
            .collect()
    }
}

/// The state at `t` of a trajectory sampled at `rate_hz`: held at rest at its ends,
/// linear between samples (exact on the sample times, which the shaper's rounded
/// delays hit).
fn interpolate(samples: &[Sample], rate_hz: f64, t: f64) -> Sample {
    let first = &samples[0];
    let last = &samples[samples.len() - 1];
    let rest = |x: &Sample| {
        let n = x.q.len();
        Sample::state(t, x.s, 0.0, 0.0, x.q.clone(), vec![0.0; n], vec![0.0; n])
    };
    if t <= first.t {
        return rest(first);
    }
    if t >= last.t {
        return rest(last);
    }
    let i = ((t * rate_hz).floor() as usize).min(samples.len() - 2);
    let (a, b) = (&samples[i], &samples[i + 1]);
    let u = ((t - a.t) / (b.t - a.t)).clamp(0.0, 1.0);
    let mix = |x: &[f64], y: &[f64]| -> Vec<f64> {
        x.iter().zip(y).map(|(p, q)| p + u * (q - p)).collect()
    };
    Sample::state(
        t,
        a.s + u * (b.s - a.s),
        a.sd + u * (b.sd - a.sd),
        a.sdd + u * (b.sdd - a.sdd),
        mix(&a.q, &b.q),
        mix(&a.qd, &b.qd),
        mix(&a.qdd, &b.qdd),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zv_zeroes_its_mode_and_follows_the_closed_form_off_it() {
        let zv = Shaper::new(ShaperKind::Zv, 0.1, 0.0, 0.0);
        assert!((zv.length() - 5.0).abs() < 1e-12);
        assert!(zv.residual_ratio(0.1, 0.0) < 1e-12);
        // undamped ZV: V = |cos(π f / (2 f0))|
        for f in [0.08, 0.11, 0.2] {
            let v = zv.residual_ratio(f, 0.0);
            let closed = (std::f64::consts::PI * f / (2.0 * 0.1)).cos().abs();
            assert!((v - closed).abs() < 1e-12, "{f}: {v} vs {closed}");
        }
        let zvd = Shaper::new(ShaperKind::Zvd, 0.1, 0.0, 0.0);
        assert!((zvd.length() - 10.0).abs() < 1e-12);
        // undamped ZVD: V = cos²(π f / (2 f0)); at 5 % off, far below ZV
        let v = zvd.residual_ratio(0.105, 0.0);
        assert!((v - (std::f64::consts::PI * 0.105 / 0.2).cos().powi(2)).abs() < 1e-12);
        assert!(v < 0.1 * zv.residual_ratio(0.105, 0.0));
        // damped ZV zeroes its damped mode
        let d = Shaper::new(ShaperKind::Zv, 0.1, 0.05, 0.0);
        assert!(d.residual_ratio(0.1, 0.05) < 1e-12);
        let sum: f64 = d.impulses.iter().map(|i| i.1).sum();
        assert!((sum - 1.0).abs() < 1e-15);
    }

    /// A ramp-to-rest command on an undamped oscillator x'' = ω²(u − x): the shaped
    /// command leaves it at rest (residual 1e-4 of the unshaped one with the delay on
    /// the sample grid), the unshaped one rings.
    #[test]
    fn shaped_ramp_leaves_an_oscillator_at_rest() {
        let rate = 100.0;
        let f0 = 0.25;
        let w = 2.0 * std::f64::consts::PI * f0;
        // a smooth-start ramp of 1 rad over 3 s (constant velocity after a jump)
        let n = 300;
        let samples: Vec<Sample> = (0..=n)
            .map(|i| {
                let t = i as f64 / rate;
                Sample::state(
                    t,
                    t / 3.0,
                    1.0 / 3.0,
                    0.0,
                    vec![t / 3.0],
                    vec![1.0 / 3.0],
                    vec![0.0],
                )
            })
            .collect();
        let residual = |cmd: &[Sample]| {
            // exact integration of x'' = ω²(u − x) for u linear between samples
            let (mut x, mut v) = (0.0, 0.0);
            let h = 1.0 / rate;
            for k in 0..cmd.len() - 1 {
                let (u0, u1) = (cmd[k].q[0], cmd[k + 1].q[0]);
                let du = (u1 - u0) / h;
                // e = x − u − (response to the ramp slope); homogeneous part rotates
                let (e, ev) = (x - u0, v - du);
                let (c, s) = ((w * h).cos(), (w * h).sin());
                let e1 = e * c + ev / w * s;
                let ev1 = -e * w * s + ev * c;
                x = e1 + u1;
                v = ev1 + du;
            }
            let end = cmd[cmd.len() - 1].q[0];
            for _ in 0..1000 {
                let (e, ev) = (x - end, v);
                let (c, s) = ((w * h).cos(), (w * h).sin());
                x = e * c + ev / w * s + end;
                v = -e * w * s + ev * c;
            }
            ((x - end).powi(2) + (v / w).powi(2)).sqrt()
        };
        let plain = residual(&samples);
        let shaper = Shaper::new(ShaperKind::Zv, f0, 0.0, 1.0 / rate);
        let shaped = shaper.shape(&samples, rate);
        assert!((shaped.last().unwrap().t - (3.0 + 2.0)).abs() < 1e-9);
        assert!((shaped.last().unwrap().q[0] - 1.0).abs() < 1e-12);
        let after = residual(&shaped);
        assert!(plain > 0.05, "unshaped residual {plain}");
        assert!(
            after < 1e-4 * plain.max(1.0),
            "shaped {after} vs plain {plain}"
        );
    }
}
