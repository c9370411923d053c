//! Violation episodes: intervals where a monitored value exceeds its limit.

use crate::report::{Violation, ViolationKind};

/// At most this many episodes are kept per (kind, place); later ones extend the last.
const MAX_EPISODES: usize = 20;

#[derive(Debug, Clone)]
struct Track {
    kind: ViolationKind,
    at: String,
    open: bool,
    episodes: Vec<Violation>,
}

/// Collects episodes of `value > limit` per (kind, place).
#[derive(Debug, Clone, Default)]
pub struct Episodes {
    tracks: Vec<Track>,
}

impl Episodes {
    /// Feeds one observation.
    pub fn observe(&mut self, kind: ViolationKind, at: &str, t: f64, value: f64, limit: f64) {
        let exceeded = value > limit || value.is_nan();
        let idx = self
            .tracks
            .iter()
            .position(|tr| tr.kind == kind && tr.at == at);
        if !exceeded {
            if let Some(i) = idx {
                self.tracks[i].open = false;
            }
            return;
        }
        let i = match idx {
            Some(i) => i,
            None => {
                self.tracks.push(Track {
                    kind,
                    at: at.to_string(),
                    open: false,
                    episodes: Vec::new(),
                });
                self.tracks.len() - 1
            }
        };
        let tr = &mut self.tracks[i];
        if !tr.open && tr.episodes.len() < MAX_EPISODES {
            tr.episodes.push(Violation {
                kind,
                at: at.to_string(),
                t_start: t,
                t_end: t,
                t_worst: t,
                value,
                limit,
            });
        }
        tr.open = true;
        if let Some(e) = tr.episodes.last_mut() {
            e.t_end = t;
            if value > e.value || value.is_nan() {
                e.value = value;
                e.t_worst = t;
            }
        }
    }

    /// All episodes, by kind, place, then start time.
    pub fn into_violations(self) -> Vec<Violation> {
        let mut v: Vec<Violation> = self.tracks.into_iter().flat_map(|t| t.episodes).collect();
        v.sort_by(|a, b| {
            (a.kind, &a.at)
                .cmp(&(b.kind, &b.at))
                .then(a.t_start.total_cmp(&b.t_start))
        });
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn episodes_split_and_keep_worst() {
        let mut e = Episodes::default();
        for (t, v) in [(0.0, 0.5), (0.1, 1.2), (0.2, 1.5), (0.3, 0.9), (0.4, 1.1)] {
            e.observe(ViolationKind::Wrinkling, "link1", t, v, 1.0);
        }
        let v = e.into_violations();
        assert_eq!(v.len(), 2);
        assert_eq!(
            (v[0].t_start, v[0].t_end, v[0].t_worst, v[0].value),
            (0.1, 0.2, 0.2, 1.5)
        );
        assert_eq!(v[1].t_start, 0.4);
    }
}
