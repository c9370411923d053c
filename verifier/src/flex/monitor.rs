//! Wrinkling/collapse monitor: the worst bending-moment ratios M/M_w and
//! M/M_c per link, with the time and place where they occurred.

use super::error::{positive, FlexError};
use super::link::StationLoad;

/// Admissible moments of a link (Sec. 2.3.1: M_w first wrinkle, M_c collapse).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkLimits {
    /// Wrinkling moment M_w, N·m.
    pub wrinkling: f64,
    /// Collapse moment M_c, N·m.
    pub collapse: f64,
}

/// The worst bending load seen on one link.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadPeak {
    /// Largest |M_b|/M_w seen (|M_b| = √(M_y² + M_z²)).
    pub ratio_wrinkling: f64,
    /// Largest |M_b|/M_c seen.
    pub ratio_collapse: f64,
    /// Simulated time of the peak, s.
    pub time: f64,
    /// Position along the link of the peak, m (0 = root, extrapolated).
    pub x: f64,
    /// The bending moment magnitude there, N·m.
    pub moment: f64,
}

#[derive(Debug, Clone, PartialEq)]
struct Entry {
    name: String,
    limits: LinkLimits,
    peak: Option<LoadPeak>,
}

/// Records the worst M/M_w and M/M_c per link.
///
/// The first virtual joint sits at ℓ/2, not at the clamped root where the
/// moment is largest; with `extrapolate_root` the bending moments of the first
/// two stations are extrapolated linearly to x = 0 (exact for a tip load, the
/// distributed inertia load adds O(ℓ²)) and counted as a station at x = 0.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadMonitor {
    entries: Vec<Entry>,
    /// Extrapolate the bending moment to the root section (x = 0).
    pub extrapolate_root: bool,
}

impl Default for LoadMonitor {
    fn default() -> Self {
        Self {
            entries: Vec::new(),
            extrapolate_root: true,
        }
    }
}

impl LoadMonitor {
    /// Registers a link; returns its index for [`Self::record`].
    pub fn add_link(&mut self, name: &str, limits: LinkLimits) -> Result<usize, FlexError> {
        positive(name, "wrinkling moment", limits.wrinkling)?;
        positive(name, "collapse moment", limits.collapse)?;
        self.entries.push(Entry {
            name: name.to_string(),
            limits,
            peak: None,
        });
        Ok(self.entries.len() - 1)
    }

    /// Feeds the station loads of link `index` at time `t`.
    /// An unknown index is ignored (returns false).
    pub fn record(&mut self, index: usize, t: f64, loads: &[StationLoad]) -> bool {
        let extrapolate = self.extrapolate_root;
        let Some(e) = self.entries.get_mut(index) else {
            return false;
        };
        let mut consider = |x: f64, m: f64| {
            let better = e.peak.is_none_or(|p| m > p.moment);
            if better {
                e.peak = Some(LoadPeak {
                    ratio_wrinkling: m / e.limits.wrinkling,
                    ratio_collapse: m / e.limits.collapse,
                    time: t,
                    x,
                    moment: m,
                });
            }
        };
        for l in loads {
            consider(l.x, l.bending());
        }
        if extrapolate && loads.len() >= 2 && loads[1].x > loads[0].x {
            let (a, b) = (&loads[0], &loads[1]);
            let s = a.x / (b.x - a.x);
            let my = a.moment[1] + s * (a.moment[1] - b.moment[1]);
            let mz = a.moment[2] + s * (a.moment[2] - b.moment[2]);
            consider(0.0, my.hypot(mz));
        }
        true
    }

    /// The peak of link `index` so far.
    pub fn peak(&self, index: usize) -> Option<LoadPeak> {
        self.entries.get(index).and_then(|e| e.peak)
    }

    /// (name, peak) of every link.
    pub fn peaks(&self) -> impl Iterator<Item = (&str, Option<LoadPeak>)> {
        self.entries.iter().map(|e| (e.name.as_str(), e.peak))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn load(x: f64, mz: f64) -> StationLoad {
        StationLoad {
            x,
            moment: [0.0, 0.0, mz],
            deflection: [0.0; 3],
        }
    }

    #[test]
    fn keeps_worst_ratio_with_time_and_place() {
        let mut m = LoadMonitor::default();
        let i = m
            .add_link(
                "link1",
                LinkLimits {
                    wrinkling: 10.0,
                    collapse: 20.0,
                },
            )
            .unwrap();
        // Tip load F = 1 on L = 4: M(x) = 4 − x.
        m.record(i, 0.1, &[load(0.2, 3.8), load(0.6, 3.4)]);
        m.record(i, 0.2, &[load(0.2, -1.9), load(0.6, -1.7)]);
        let p = m.peak(i).unwrap();
        assert_eq!(p.time, 0.1);
        assert_eq!(p.x, 0.0);
        assert!((p.moment - 4.0).abs() < 1e-12);
        assert!((p.ratio_wrinkling - 0.4).abs() < 1e-12);
        assert!((p.ratio_collapse - 0.2).abs() < 1e-12);
        assert!(!m.record(7, 0.0, &[]));
    }

    #[test]
    fn rejects_zero_limits() {
        let mut m = LoadMonitor::default();
        assert!(m
            .add_link(
                "l",
                LinkLimits {
                    wrinkling: 0.0,
                    collapse: 1.0
                }
            )
            .is_err());
    }
}
