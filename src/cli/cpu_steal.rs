//! The share of CPU time the host stole from this (virtual) machine during a
//! measurement, from the aggregate `cpu` line of `/proc/stat` (Linux): on a
//! shared host the same run takes longer when the share is high, so the
//! benches print it beside their figures.

/// Cumulative CPU times of the aggregate `cpu` line, in clock ticks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CpuTimes {
    /// All fields summed (user … steal; guest time is already in user).
    pub total: u64,
    /// The 8th field, `steal`.
    pub steal: u64,
}

/// Parses the `cpu  user nice system idle iowait irq softirq steal …` line.
pub fn parse_cpu_line(line: &str) -> Option<CpuTimes> {
    let mut it = line.split_whitespace();
    if it.next()? != "cpu" {
        return None;
    }
    let v: Vec<u64> = it.take(8).map(|f| f.parse().ok()).collect::<Option<_>>()?;
    if v.len() < 8 {
        return None;
    }
    Some(CpuTimes {
        total: v.iter().sum(),
        steal: v[7],
    })
}

/// The times now, or `None` where `/proc/stat` cannot be read.
pub fn now() -> Option<CpuTimes> {
    let text = std::fs::read_to_string("/proc/stat").ok()?;
    parse_cpu_line(text.lines().next()?)
}

/// Stolen share of the CPU time between two readings, 0..1.
pub fn steal_share(before: CpuTimes, after: CpuTimes) -> Option<f64> {
    let total = after.total.checked_sub(before.total)?;
    let steal = after.steal.checked_sub(before.steal)?;
    (total > 0).then(|| steal as f64 / total as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steal_share_from_two_proc_stat_lines() {
        let a = parse_cpu_line("cpu  3131786 120940 127951 766331 8844 0 1481 132651 0 0").unwrap();
        let b = parse_cpu_line("cpu  3132786 120940 127951 766331 8844 0 1481 132901 0 0").unwrap();
        assert_eq!(a.steal, 132651);
        // 1000 user ticks + 250 stolen: 20 % of the CPU time.
        assert!((steal_share(a, b).unwrap() - 0.2).abs() < 1e-12);
        assert_eq!(parse_cpu_line("cpu0 1 2 3 4 5 6 7 8"), None);
        assert_eq!(parse_cpu_line("cpu 1 2 3"), None);
        assert_eq!(steal_share(b, a), None);
    }
}
