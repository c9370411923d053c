//! Deterministic sampling.
//!
//! Sample i of a campaign with seed S has the seed
//!
//! ```text
//! seed_i = mix(S + (i + 1)·γ),  γ = 0x9E3779B97F4A7C15 (mod 2⁶⁴),
//! mix(z) = z₃ with z₁ = (z ⊕ z≫30)·0xBF58476D1CE4E5B9, z₂ = (z₁ ⊕ z₁≫27)·0x94D049BB133111EB,
//!          z₃ = z₂ ⊕ z₂≫31
//! ```
//!
//! i.e. the (i+1)-th output of SplitMix64 seeded with S (Steele, Lea & Flood
//! 2014), so any sample can be drawn without drawing the ones before it.
//!
//! Each value of the spec is drawn from its own ChaCha8 stream: the generator
//! `ChaCha8Rng::seed_from_u64(seed_i)` (rand_chacha 0.3) with
//! `set_stream(fnv1a64(key path))`, first 64-bit output u₆₄, mapped to
//! u = (⌊u₆₄ / 2¹¹⌋ + ½) / 2⁵³ ∈ (0, 1) and through the inverse transform of
//! [`super::distribution`]. A sample's defects therefore depend only on
//! seed_i and the spec, and a key's draw does not change when other keys are
//! added to or removed from the spec.

use std::collections::BTreeMap;
use std::path::Path;

use rand::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::error::CampaignError;
use super::spec::CampaignSpec;
use crate::defects::{
    DefectFile, Defects, EncoderOffset, Friction, LengthError, Misalignment, PayloadError,
};

const GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;

/// SplitMix64's output function.
pub fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The seed of sample `index` of a campaign with seed `campaign_seed`.
pub fn sample_seed(campaign_seed: u64, index: usize) -> u64 {
    mix64(campaign_seed.wrapping_add((index as u64).wrapping_add(1).wrapping_mul(GAMMA)))
}

/// 64-bit FNV-1a of a key path (the ChaCha stream of that key).
pub fn fnv1a64(text: &str) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// The uniform variate in (0, 1) of `key` for a sample seed.
pub fn uniform_for(seed: u64, key: &str) -> f64 {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(fnv1a64(key));
    ((rng.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
}

/// A drawn sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    pub index: usize,
    pub seed: u64,
    /// Drawn value of every random key (key path → value in the key's unit).
    pub drawn: BTreeMap<String, f64>,
    /// The sample as a defect file (`popup verify --defects` reads it).
    pub file: DefectFile,
}

impl Sample {
    /// The combined defects of a run, `source` recorded as their file.
    pub fn defects(&self, source: &Path) -> Defects {
        Defects::combine(&[(source.to_path_buf(), self.file.clone())])
    }

    /// The defect file as TOML, with a header saying where it comes from.
    pub fn to_toml(&self, header: &str) -> Result<String, CampaignError> {
        let body = toml::to_string(&self.file).map_err(|e| CampaignError::Write {
            file: format!("sample {}", self.index).into(),
            message: e.to_string(),
        })?;
        let mut s = String::new();
        for line in header.lines() {
            s.push_str("# ");
            s.push_str(line);
            s.push('\n');
        }
        s.push_str(&body);
        Ok(s)
    }
}

/// Draws sample `index` of `spec` for the campaign seed (deterministic).
pub fn draw(
    spec: &CampaignSpec,
    campaign_seed: u64,
    index: usize,
    spec_file: &Path,
) -> Result<Sample, CampaignError> {
    let seed = sample_seed(campaign_seed, index);
    let keys = spec.keys();
    let mut values = Vec::with_capacity(keys.len());
    let mut drawn = BTreeMap::new();
    for k in &keys {
        let v = if k.dist.is_random() {
            let v = k.dist.draw(uniform_for(seed, &k.key), &k.range);
            drawn.insert(k.key.clone(), v);
            v
        } else {
            k.dist.draw(0.5, &k.range)
        };
        values.push(v);
    }
    // Values in the order of `CampaignSpec::keys`.
    let mut it = values.into_iter();
    let mut next = || it.next().unwrap_or(f64::NAN);
    let misalignment = spec
        .misalignment
        .iter()
        .map(|m| Misalignment {
            joint: m.joint.clone(),
            axis: m.axis,
            angle_deg: next(),
        })
        .collect();
    let length_error = spec
        .length_error
        .iter()
        .map(|l| LengthError {
            link: l.link.clone(),
            scale: l.scale.map(|_| next()),
            delta: l.delta.map(|_| next()),
        })
        .collect();
    let stiffness_scale = spec.stiffness_scale.map(|_| next());
    let pressure_scale = spec.pressure_scale.map(|_| next());
    let payload = spec.payload.as_ref().map(|p| PayloadError {
        mass_scale: p.mass_scale.map(|_| next()),
        mass_delta: p.mass_delta.map(|_| next()),
        com_offset: p.com_offset.map(|_| [next(), next(), next()]),
    });
    let encoder_offset = spec
        .encoder_offset
        .iter()
        .map(|e| EncoderOffset {
            joint: e.joint.clone(),
            offset: next(),
        })
        .collect();
    let friction = spec
        .friction
        .iter()
        .map(|f| Friction {
            joint: f.joint.clone(),
            viscous: f.viscous.map_or(0.0, |_| next()),
            coulomb: f.coulomb.map_or(0.0, |_| next()),
        })
        .collect();
    let file = DefectFile {
        description: format!("campaign sample {index} (seed {seed})"),
        misalignment,
        length_error,
        stiffness_scale,
        pressure_scale,
        payload,
        encoder_offset,
        friction,
    };
    file.validate(spec_file)
        .map_err(|source| CampaignError::Sample {
            index,
            seed,
            source,
        })?;
    Ok(Sample {
        index,
        seed,
        drawn,
        file,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec() -> CampaignSpec {
        CampaignSpec::parse(
            r#"
pressure_scale = { uniform = [0.9, 1.1] }
stiffness_scale = { normal = [1.0, 0.1], truncate = [0.8, 1.2] }
[[misalignment]]
joint = "link1_mount_to_tube"
axis = [0.0, 1.0, 0.0]
angle_deg = { uniform = [-4.0, 4.0] }
[[friction]]
joint = "joint1"
coulomb = 0.5
"#,
            Path::new("s.toml"),
        )
        .unwrap()
    }

    #[test]
    fn splitmix64_reference_outputs() {
        // SplitMix64 seeded with 0: first outputs 0xE220A8397B1DCDAF, 0x6E789E6AA1B965F4.
        assert_eq!(sample_seed(0, 0), 0xE220_A839_7B1D_CDAF);
        assert_eq!(sample_seed(0, 1), 0x6E78_9E6A_A1B9_65F4);
        assert_ne!(sample_seed(1, 0), sample_seed(0, 0));
    }

    #[test]
    fn samples_depend_only_on_their_seed() {
        let s = spec();
        let a = draw(&s, 7, 3, Path::new("s")).unwrap();
        let b = draw(&s, 7, 3, Path::new("s")).unwrap();
        assert_eq!(a, b);
        assert_eq!(a.seed, sample_seed(7, 3));
        let c = draw(&s, 7, 4, Path::new("s")).unwrap();
        let d = draw(&s, 8, 3, Path::new("s")).unwrap();
        assert_ne!(a.drawn, c.drawn);
        assert_ne!(a.drawn, d.drawn);
        // Fixed values are not "drawn" but are in the file.
        assert_eq!(a.drawn.len(), 3);
        assert_eq!(a.file.friction[0].coulomb, 0.5);
        // Draws stay in their distributions' support.
        for i in 0..200 {
            let x = draw(&s, 1, i, Path::new("s")).unwrap();
            let ang = x.file.misalignment[0].angle_deg;
            let p = x.file.pressure_scale.unwrap();
            let k = x.file.stiffness_scale.unwrap();
            assert!((-4.0..=4.0).contains(&ang) && (0.9..=1.1).contains(&p));
            assert!((0.8..=1.2).contains(&k));
        }
    }

    #[test]
    fn a_key_keeps_its_draw_when_others_are_added() {
        let s = spec();
        let mut t = s.clone();
        t.misalignment.clear();
        let a = draw(&s, 5, 0, Path::new("s")).unwrap();
        let b = draw(&t, 5, 0, Path::new("s")).unwrap();
        assert_eq!(a.drawn["pressure_scale"], b.drawn["pressure_scale"]);
    }

    #[test]
    fn uniform_draws_have_the_right_mean_and_spread() {
        // 4000 draws of U(0, 1): mean 0.5 ± 3·0.289/√4000 = ±0.014, variance 1/12.
        let n = 4000;
        let u: Vec<f64> = (0..n)
            .map(|i| uniform_for(sample_seed(42, i), "k"))
            .collect();
        let mean = u.iter().sum::<f64>() / n as f64;
        let var = u.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!((mean - 0.5).abs() < 0.014, "{mean}");
        assert!((var - 1.0 / 12.0).abs() < 0.005, "{var}");
        assert!(u.iter().all(|x| *x > 0.0 && *x < 1.0));
    }

    #[test]
    fn the_written_defect_file_round_trips() {
        let s = spec();
        let x = draw(&s, 9, 2, Path::new("s")).unwrap();
        let text = x.to_toml("campaign test\nsample 2").unwrap();
        assert!(text.starts_with("# campaign test\n# sample 2\n"), "{text}");
        let back = DefectFile::parse(&text, Path::new("w.toml")).unwrap();
        assert_eq!(back, x.file);
    }
}
