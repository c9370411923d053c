//! Axis ranges and tick labels: scaled to the data, limits placed on or
//! off the scale by one rule, numbers without "-0.0".

/// Smallest and largest finite value of `values` (`None` if there is none).
pub fn finite_range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// Whether a reference line at `limit` belongs on an axis whose data span
/// `[lo, hi]`: inside the span, or outside it by at most twice the span
/// (so the data keep at least a third of the axis). A limit far above
/// tiny data (a moment ratio of 0.003 against 1.0) is left off the scale
/// and named in the legend instead, so the data are not a flat line.
pub fn limit_on_scale(limit: f64, lo: f64, hi: f64) -> bool {
    if !limit.is_finite() {
        return false;
    }
    let span = (hi - lo).max(1e-12 * (1.0 + lo.abs().max(hi.abs())));
    (lo - 2.0 * span..=hi + 2.0 * span).contains(&limit)
}

/// Pads `[lo, hi]` by 5 % on each side (a zero-width span gets a width
/// relative to its value). Non-negative data that start near zero keep 0
/// as the lower end, so ratios and errors are read from zero.
pub fn padded(lo: f64, hi: f64) -> (f64, f64) {
    let span = (hi - lo)
        .abs()
        .max(1e-9 * (1.0 + lo.abs().max(hi.abs())))
        .max(if hi == lo { 0.1 * hi.abs() } else { 0.0 });
    let from_zero = lo >= 0.0 && lo <= 0.5 * hi;
    let lo2 = if from_zero { 0.0 } else { lo - 0.05 * span };
    (lo2, hi + 0.05 * span)
}

/// Decimals that tell ticks on an axis of width `span` apart (about ten
/// ticks): 0 for spans ≥ 10, 1 for spans ≥ 1, …
pub fn decimals(span: f64) -> usize {
    if !(span.is_finite() && span > 0.0) {
        return 1;
    }
    let step = span / 10.0;
    (-step.log10().floor()).clamp(0.0, 12.0) as usize
}

/// A tick label with `decimals` places; a value that rounds to zero is
/// written "0" (never "-0.0"), very large or small magnitudes in exponent form.
pub fn tick_label(v: f64, decimals: usize) -> String {
    if !v.is_finite() {
        return String::new();
    }
    let scale = 10f64.powi(decimals as i32);
    if (v * scale).round() == 0.0 {
        return "0".into();
    }
    if v.abs() >= 1e6 || decimals > 6 {
        return format!("{v:.2e}");
    }
    format!("{v:.decimals$}")
}

/// A value for a legend or a note: four significant digits, no "-0".
pub fn short(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    if !v.is_finite() {
        return format!("{v}");
    }
    let a = v.abs();
    if !(1e-3..1e6).contains(&a) {
        return format!("{v:.3e}");
    }
    let d = (3 - a.log10().floor() as i32).clamp(0, 6) as usize;
    let s = format!("{v:.d$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tiny_curve_pushes_a_far_limit_off_the_scale() {
        // Debris capture: max M/M_w 0.003 against the limit 1.0.
        assert!(!limit_on_scale(1.0, 0.0, 0.003));
        // Debris transport: the curve reaches the limit.
        assert!(limit_on_scale(1.0, 0.0, 0.999));
        // README sweep, flexible 0.353: the limit is within twice the span.
        assert!(limit_on_scale(1.0, 0.0, 0.353));
        assert!(!limit_on_scale(1.0, 0.0, 0.3));
        assert!(!limit_on_scale(f64::NAN, 0.0, 1.0));
    }

    #[test]
    fn ticks_never_read_minus_zero() {
        assert_eq!(tick_label(-0.0, 1), "0");
        assert_eq!(tick_label(-1e-17, 1), "0");
        assert_eq!(tick_label(-0.04, 1), "0");
        assert_eq!(tick_label(-0.06, 1), "-0.1");
        assert_eq!(tick_label(0.25, 2), "0.25");
        assert_eq!(decimals(100.0), 0);
        assert_eq!(decimals(2.0), 1);
        assert_eq!(decimals(0.004), 4);
    }

    #[test]
    fn padding_keeps_zero_for_ratios_and_pads_both_sides_otherwise() {
        assert_eq!(padded(0.001, 0.5).0, 0.0);
        let (lo, hi) = padded(-1.0, 1.0);
        assert!((lo + 1.1).abs() < 1e-12 && (hi - 1.1).abs() < 1e-12);
        let (lo, hi) = padded(2.0, 2.0);
        assert!(lo < 2.0 && hi > 2.0);
        assert_eq!(short(0.0031234), "0.003123");
        assert_eq!(short(1.0), "1");
        assert_eq!(short(29.65), "29.65");
    }
}
