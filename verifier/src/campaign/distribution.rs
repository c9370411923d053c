//! Distributions of a campaign spec value: a fixed number, `{ uniform = [lo, hi] }`
//! or `{ normal = [mean, sd] }` with an optional `truncate = [lo, hi]`.
//!
//! Every draw maps one uniform variate u ∈ (0, 1) to a value (inverse
//! transform), so a key consumes exactly one random number:
//!
//! - uniform: x = lo + u·(hi − lo);
//! - normal: x = μ + σ·Φ⁻¹(Φ(α) + u·(Φ(β) − Φ(α))), α, β the standardised ends of
//!   the truncation interval. A normal is always truncated to the key's
//!   admissible range ([`crate::defects::ranges`]), intersected with `truncate`
//!   when given, so a draw is never out of range.

use serde::de::{self, MapAccess, Visitor};
use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::defects::Range;

/// A distribution of one value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Distribution {
    /// Always this value.
    Fixed(f64),
    /// Uniform on [lo, hi].
    Uniform { lo: f64, hi: f64 },
    /// Normal N(mean, sd²), truncated to `truncate` (and to the key's range).
    Normal {
        mean: f64,
        sd: f64,
        truncate: Option<(f64, f64)>,
    },
}

impl Distribution {
    /// Whether a draw consumes a random number (everything but `Fixed`).
    pub fn is_random(&self) -> bool {
        !matches!(self, Distribution::Fixed(_))
    }

    /// The interval a normal is drawn from: `truncate` ∩ the key's range.
    fn normal_interval(&self, range: &Range) -> Option<(f64, f64)> {
        match *self {
            Distribution::Normal { truncate, .. } => {
                let (a, b) = truncate.unwrap_or((f64::NEG_INFINITY, f64::INFINITY));
                Some((a.max(range.lo), b.min(range.hi)))
            }
            _ => None,
        }
    }

    /// Checks the parameters and that every draw lies in `range`; the error
    /// text is what was expected.
    pub fn check(&self, range: &Range) -> Result<(), String> {
        let finite = |v: f64, what: &str| {
            if v.is_finite() {
                Ok(())
            } else {
                Err(format!("a finite {what}"))
            }
        };
        match *self {
            Distribution::Fixed(v) => {
                if range.contains(v) {
                    Ok(())
                } else {
                    Err(range.describe())
                }
            }
            Distribution::Uniform { lo, hi } => {
                finite(lo, "lower bound")?;
                finite(hi, "upper bound")?;
                if lo > hi {
                    return Err("`uniform = [lo, hi]` with lo <= hi".into());
                }
                // An open lower end admits lo itself: u > 0, so x > lo unless lo == hi.
                let lo_ok = range.contains(lo) || (range.lo_open && lo == range.lo && hi > lo);
                if lo_ok && range.contains(hi) {
                    Ok(())
                } else {
                    Err(format!("`uniform` bounds in {}", range.interval()))
                }
            }
            Distribution::Normal { mean, sd, truncate } => {
                finite(mean, "mean")?;
                finite(sd, "standard deviation")?;
                if sd <= 0.0 {
                    return Err("`normal = [mean, sd]` with sd > 0".into());
                }
                if let Some((a, b)) = truncate {
                    finite(a, "truncation bound")?;
                    finite(b, "truncation bound")?;
                    if a >= b {
                        return Err("`truncate = [lo, hi]` with lo < hi".into());
                    }
                }
                let (a, b) = self.normal_interval(range).unwrap_or((0.0, 0.0));
                if a >= b {
                    return Err(format!(
                        "a truncation interval that overlaps {}",
                        range.interval()
                    ));
                }
                // Both ends more than 30 sd on the same side: the draw would be
                // numerically meaningless.
                if (a - mean) / sd > 30.0 || (b - mean) / sd < -30.0 {
                    return Err("a truncation interval within 30 sd of the mean".into());
                }
                Ok(())
            }
        }
    }

    /// The value for the uniform variate `u` ∈ (0, 1) (parameters checked).
    pub fn draw(&self, u: f64, range: &Range) -> f64 {
        match *self {
            Distribution::Fixed(v) => v,
            Distribution::Uniform { lo, hi } => lo + u * (hi - lo),
            Distribution::Normal { mean, sd, .. } => {
                let (a, b) = self.normal_interval(range).unwrap_or((mean, mean));
                let (alpha, beta) = ((a - mean) / sd, (b - mean) / sd);
                let z = if alpha > 0.0 {
                    // Upper tail: draw −Z on [−β, −α] (lower tail, where Φ keeps its
                    // relative precision).
                    -truncated_standard_normal(-beta, -alpha, 1.0 - u)
                } else {
                    truncated_standard_normal(alpha, beta, u)
                };
                (mean + sd * z).clamp(a, b)
            }
        }
    }
}

/// Φ⁻¹(Φ(α) + u·(Φ(β) − Φ(α))).
fn truncated_standard_normal(alpha: f64, beta: f64, u: f64) -> f64 {
    let (pa, pb) = (normal_cdf(alpha), normal_cdf(beta));
    normal_quantile(pa + u * (pb - pa)).clamp(alpha, beta)
}

/// Standard normal CDF Φ(x) = erfc(−x/√2)/2.
pub fn normal_cdf(x: f64) -> f64 {
    if x == f64::NEG_INFINITY {
        return 0.0;
    }
    if x == f64::INFINITY {
        return 1.0;
    }
    0.5 * erfc(-x / std::f64::consts::SQRT_2)
}

/// Complementary error function: `libm::erfc` (the fdlibm algorithm, error
/// below 1 ulp; relative precision kept in the tail).
fn erfc(x: f64) -> f64 {
    libm::erfc(x)
}

/// Standard normal quantile Φ⁻¹(p), p ∈ (0, 1): Acklam's rational
/// approximation (relative error 1.15·10⁻⁹) refined by one Halley step on
/// [`normal_cdf`] (then close to full precision). p outside (0, 1) gives ∓∞.
pub fn normal_quantile(p: f64) -> f64 {
    if p <= 0.0 {
        return f64::NEG_INFINITY;
    }
    if p >= 1.0 {
        return f64::INFINITY;
    }
    const A: [f64; 6] = [
        -3.969_683_028_665_376e1,
        2.209_460_984_245_205e2,
        -2.759_285_104_469_687e2,
        1.383_577_518_672_69e2,
        -3.066_479_806_614_716e1,
        2.506_628_277_459_239,
    ];
    const B: [f64; 5] = [
        -5.447_609_879_822_406e1,
        1.615_858_368_580_409e2,
        -1.556_989_798_598_866e2,
        6.680_131_188_771_972e1,
        -1.328_068_155_288_572e1,
    ];
    const C: [f64; 6] = [
        -7.784_894_002_430_293e-3,
        -3.223_964_580_411_365e-1,
        -2.400_758_277_161_838,
        -2.549_732_539_343_734,
        4.374_664_141_464_968,
        2.938_163_982_698_783,
    ];
    const D: [f64; 4] = [
        7.784_695_709_041_462e-3,
        3.224_671_290_700_398e-1,
        2.445_134_137_142_996,
        3.754_408_661_907_416,
    ];
    let p_low = 0.024_25;
    let x = if p < p_low {
        let q = (-2.0 * p.ln()).sqrt();
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    } else if p <= 1.0 - p_low {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    } else {
        let q = (-2.0 * (1.0 - p).ln()).sqrt();
        -(((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    // One Halley step: e = Φ(x) − p, u = e·√(2π)·exp(x²/2).
    let e = normal_cdf(x) - p;
    let u = e * (2.0 * std::f64::consts::PI).sqrt() * (0.5 * x * x).exp();
    let refined = x - u / (1.0 + 0.5 * x * u);
    if refined.is_finite() {
        refined
    } else {
        x
    }
}

// --- TOML/JSON form -------------------------------------------------------

impl Serialize for Distribution {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match *self {
            Distribution::Fixed(v) => s.serialize_f64(v),
            Distribution::Uniform { lo, hi } => {
                let mut m = s.serialize_map(Some(1))?;
                m.serialize_entry("uniform", &[lo, hi])?;
                m.end()
            }
            Distribution::Normal { mean, sd, truncate } => {
                let mut m = s.serialize_map(Some(if truncate.is_some() { 2 } else { 1 }))?;
                m.serialize_entry("normal", &[mean, sd])?;
                if let Some((a, b)) = truncate {
                    m.serialize_entry("truncate", &[a, b])?;
                }
                m.end()
            }
        }
    }
}

struct DistVisitor;

const KEYS: &[&str] = &["uniform", "normal", "truncate"];

impl<'de> Visitor<'de> for DistVisitor {
    type Value = Distribution;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str(
            "a number, `{ uniform = [lo, hi] }` or `{ normal = [mean, sd] }` \
             (optionally with `truncate = [lo, hi]`)",
        )
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Distribution, E> {
        Ok(Distribution::Fixed(v))
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Distribution, E> {
        Ok(Distribution::Fixed(v as f64))
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Distribution, E> {
        Ok(Distribution::Fixed(v as f64))
    }

    fn visit_map<M: MapAccess<'de>>(self, mut map: M) -> Result<Distribution, M::Error> {
        let (mut uniform, mut normal, mut truncate) = (None, None, None);
        while let Some(key) = map.next_key::<String>()? {
            let slot = match key.as_str() {
                "uniform" => &mut uniform,
                "normal" => &mut normal,
                "truncate" => &mut truncate,
                other => return Err(de::Error::unknown_field(other, KEYS)),
            };
            if slot.is_some() {
                return Err(de::Error::custom(format!("duplicate key `{key}`")));
            }
            *slot = Some(map.next_value::<[f64; 2]>()?);
        }
        match (uniform, normal, truncate) {
            (Some([lo, hi]), None, None) => Ok(Distribution::Uniform { lo, hi }),
            (None, Some([mean, sd]), t) => Ok(Distribution::Normal {
                mean,
                sd,
                truncate: t.map(|[a, b]| (a, b)),
            }),
            (Some(_), None, Some(_)) => Err(de::Error::custom(
                "`truncate` applies to `normal` only (a uniform is already bounded)",
            )),
            _ => Err(de::Error::custom(
                "exactly one of `uniform = [lo, hi]` or `normal = [mean, sd]`",
            )),
        }
    }
}

impl<'de> Deserialize<'de> for Distribution {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(DistVisitor)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::defects::ranges;

    #[derive(Debug, Deserialize, Serialize, PartialEq)]
    struct W {
        d: Distribution,
    }

    fn parse(s: &str) -> Result<Distribution, String> {
        toml::from_str::<W>(s)
            .map(|w| w.d)
            .map_err(|e| e.to_string())
    }

    #[test]
    fn parses_the_three_forms_and_round_trips() {
        assert_eq!(parse("d = 1.5").unwrap(), Distribution::Fixed(1.5));
        assert_eq!(parse("d = 2").unwrap(), Distribution::Fixed(2.0));
        assert_eq!(
            parse("d = { uniform = [-4.0, 4.0] }").unwrap(),
            Distribution::Uniform { lo: -4.0, hi: 4.0 }
        );
        let n = parse("d = { normal = [1.0, 0.1], truncate = [0.8, 1.2] }").unwrap();
        assert_eq!(
            n,
            Distribution::Normal {
                mean: 1.0,
                sd: 0.1,
                truncate: Some((0.8, 1.2))
            }
        );
        for d in [
            n,
            Distribution::Fixed(0.25),
            Distribution::Uniform { lo: 0.9, hi: 1.1 },
        ] {
            let text = toml::to_string(&W { d }).unwrap();
            assert_eq!(parse(&text).unwrap(), d, "{text}");
        }
    }

    #[test]
    fn rejects_unknown_and_conflicting_keys() {
        let e = parse("d = { unifrom = [0.0, 1.0] }").unwrap_err();
        assert!(e.contains("unifrom") && e.contains("uniform"), "{e}");
        let e = parse("d = { uniform = [0.0, 1.0], normal = [0.0, 1.0] }").unwrap_err();
        assert!(e.contains("exactly one"), "{e}");
        let e = parse("d = { uniform = [0.0, 1.0], truncate = [0.0, 1.0] }").unwrap_err();
        assert!(e.contains("applies to `normal` only"), "{e}");
        assert!(parse("d = \"x\"").is_err());
    }

    #[test]
    fn checks_parameters_against_the_key_range() {
        let r = ranges::PRESSURE_SCALE; // (0, 10]
        assert!(Distribution::Uniform { lo: 0.9, hi: 1.1 }.check(&r).is_ok());
        assert!(Distribution::Uniform { lo: 0.0, hi: 1.1 }.check(&r).is_ok());
        assert!(Distribution::Uniform { lo: 1.1, hi: 0.9 }
            .check(&r)
            .is_err());
        assert!(Distribution::Uniform { lo: -0.1, hi: 1.1 }
            .check(&r)
            .is_err());
        assert!(Distribution::Fixed(0.0).check(&r).is_err());
        let n = |mean, sd, truncate| Distribution::Normal { mean, sd, truncate };
        assert!(n(1.0, 0.1, None).check(&r).is_ok());
        assert!(n(1.0, 0.0, None).check(&r).is_err());
        assert!(n(1.0, 0.1, Some((20.0, 30.0))).check(&r).is_err());
        assert!(n(1.0, 0.1, Some((1.2, 1.1))).check(&r).is_err());
    }

    #[test]
    fn cdf_and_quantile_match_tabulated_values() {
        // Φ(1.96) = 0.97500210485178, Φ(−1) = 0.15865525393146, Φ(0) = 0.5.
        assert!((normal_cdf(1.96) - 0.975_002_104_851_78).abs() < 1e-13);
        assert!((normal_cdf(-1.0) - 0.158_655_253_931_46).abs() < 1e-13);
        assert_eq!(normal_cdf(0.0), 0.5);
        // Lower tail keeps its relative precision: Φ(−10) = 7.6198530241605e-24.
        assert!((normal_cdf(-10.0) / 7.619_853_024_160_5e-24 - 1.0).abs() < 1e-12);
        // Φ⁻¹(0.975) = 1.959963984540054, Φ⁻¹(0.001) = −3.090232306167814.
        assert!((normal_quantile(0.975) - 1.959_963_984_540_054).abs() < 1e-12);
        assert!((normal_quantile(0.001) + 3.090_232_306_167_814).abs() < 1e-12);
        for p in [1e-20, 1e-9, 0.01, 0.3, 0.5, 0.77, 0.999] {
            let back = normal_cdf(normal_quantile(p));
            assert!((back / p - 1.0).abs() < 1e-12, "{p}: {back}");
        }
    }

    #[test]
    fn draws_stay_in_their_interval_and_follow_the_distribution() {
        let r = ranges::MISALIGNMENT_ANGLE_DEG;
        let u = Distribution::Uniform { lo: -4.0, hi: 4.0 };
        assert_eq!(u.draw(0.5, &r), 0.0);
        assert_eq!(u.draw(0.25, &r), -2.0);
        let n = Distribution::Normal {
            mean: 0.0,
            sd: 2.0,
            truncate: None,
        };
        // Truncation at ±45 deg (22.5 sd) is immaterial: the median and quartiles
        // of N(0, 2²) are 0 and ±1.34898.
        assert!(n.draw(0.5, &r).abs() < 1e-9);
        assert!((n.draw(0.75, &r) - 2.0 * 0.674_490).abs() < 1e-5);
        // A truncated normal stays inside, and its median is Φ⁻¹ of the middle.
        let t = Distribution::Normal {
            mean: 0.0,
            sd: 1.0,
            truncate: Some((1.0, 2.0)),
        };
        for k in 1..100 {
            let x = t.draw(k as f64 / 100.0, &r);
            assert!((1.0..=2.0).contains(&x), "{x}");
        }
        let mid = normal_quantile(0.5 * (normal_cdf(1.0) + normal_cdf(2.0)));
        assert!((t.draw(0.5, &r) - mid).abs() < 1e-6);
        // A far-tail truncation (upper side) is computed by reflection.
        let far = Distribution::Normal {
            mean: 0.0,
            sd: 1.0,
            truncate: Some((9.0, 10.0)),
        };
        let x = far.draw(0.5, &r);
        assert!(x > 9.0 && x < 9.2, "{x}");
    }
}
