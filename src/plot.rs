//! SVG plots for people: line charts of time series with optional limit
//! lines, and histograms ([`render_histogram_svg`]).
//!
//! Plots are rendered with plotters' SVG backend into a string (no fonts needed:
//! text is left to the SVG viewer), so the caller writes them atomically.

use anyhow::{anyhow, Result};
use plotters::prelude::*;

/// One curve of a chart.
pub struct Series<'a> {
    pub name: String,
    pub points: &'a [(f64, f64)],
}

/// A horizontal reference line (e.g. the allowed moment ratio 1.0).
pub struct Limit {
    pub name: String,
    pub value: f64,
}

/// A chart: title, axis labels, curves, limits.
pub struct Chart<'a> {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series<'a>>,
    pub limits: Vec<Limit>,
    /// Keep x and y at the same scale (for paths in space).
    pub equal_axes: bool,
}

const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
];

fn bounds(chart: &Chart) -> (f64, f64, f64, f64) {
    let mut x = (f64::INFINITY, f64::NEG_INFINITY);
    let mut y = (f64::INFINITY, f64::NEG_INFINITY);
    for s in &chart.series {
        for &(px, py) in s.points {
            if px.is_finite() && py.is_finite() {
                x = (x.0.min(px), x.1.max(px));
                y = (y.0.min(py), y.1.max(py));
            }
        }
    }
    for l in &chart.limits {
        y = (y.0.min(l.value), y.1.max(l.value));
    }
    if !x.0.is_finite() {
        x = (0.0, 1.0);
    }
    if !y.0.is_finite() {
        y = (0.0, 1.0);
    }
    let pad = |lo: f64, hi: f64| {
        let span = (hi - lo).abs().max(1e-9 * (1.0 + lo.abs().max(hi.abs())));
        (lo - 0.05 * span, hi + 0.05 * span)
    };
    let (x0, x1) = pad(x.0, x.1);
    let (y0, y1) = pad(y.0, y.1);
    if chart.equal_axes {
        let cx = 0.5 * (x0 + x1);
        let cy = 0.5 * (y0 + y1);
        let h = 0.5 * (x1 - x0).max(y1 - y0);
        return (cx - h, cx + h, cy - h, cy + h);
    }
    (x0, x1, y0, y1)
}

/// Render a chart as an SVG document.
pub fn render_svg(chart: &Chart, width: u32, height: u32) -> Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        draw(&root, chart).map_err(|e| anyhow!("cannot draw plot '{}': {e}", chart.title))?;
        root.present()
            .map_err(|e| anyhow!("cannot render plot '{}': {e}", chart.title))?;
    }
    Ok(svg)
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    chart: &Chart,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let (x0, x1, y0, y1) = bounds(chart);
    let mut ctx = ChartBuilder::on(root)
        .caption(&chart.title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    ctx.configure_mesh()
        .x_desc(chart.x_label.as_str())
        .y_desc(chart.y_label.as_str())
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    for (i, s) in chart.series.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        ctx.draw_series(LineSeries::new(
            s.points
                .iter()
                .copied()
                .filter(|p| p.0.is_finite() && p.1.is_finite()),
            color.stroke_width(2),
        ))?
        .label(s.name.as_str())
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2)));
    }
    for l in &chart.limits {
        let style = RED.stroke_width(1);
        ctx.draw_series(DashedLineSeries::new(
            vec![(x0, l.value), (x1, l.value)],
            6,
            4,
            style,
        ))?
        .label(l.name.as_str())
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], style));
    }
    if !chart.series.is_empty() || !chart.limits.is_empty() {
        ctx.configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.3))
            .position(SeriesLabelPosition::UpperRight)
            .draw()?;
    }
    Ok(())
}

/// A histogram of sample values with optional vertical limit lines.
pub struct Histogram<'a> {
    pub title: String,
    pub x_label: String,
    /// The values (non-finite ones are left out and counted in the title).
    pub values: &'a [f64],
    /// Number of equal bins between the smallest and largest value.
    pub bins: usize,
    /// Vertical reference lines (e.g. the wrinkling limit 1.0).
    pub limits: Vec<Limit>,
}

/// Bin edges and counts: `bins` equal bins over [min, max] of the finite
/// values (a single value gets a bin of width 1e-9·(1 + |v|) around it).
pub fn bin_counts(values: &[f64], bins: usize) -> (Vec<f64>, Vec<usize>) {
    let finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    let bins = bins.max(1);
    if finite.is_empty() {
        return (vec![0.0, 1.0], vec![0]);
    }
    let lo = finite.iter().copied().fold(f64::INFINITY, f64::min);
    let mut hi = finite.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if hi <= lo {
        hi = lo + 1e-9 * (1.0 + lo.abs());
    }
    let w = (hi - lo) / bins as f64;
    let edges: Vec<f64> = (0..=bins).map(|i| lo + w * i as f64).collect();
    let mut counts = vec![0usize; bins];
    for v in finite {
        let i = (((v - lo) / w) as usize).min(bins - 1);
        counts[i] += 1;
    }
    (edges, counts)
}

/// Render a histogram as an SVG document.
pub fn render_histogram_svg(h: &Histogram, width: u32, height: u32) -> Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        draw_histogram(&root, h).map_err(|e| anyhow!("cannot draw plot '{}': {e}", h.title))?;
        root.present()
            .map_err(|e| anyhow!("cannot render plot '{}': {e}", h.title))?;
    }
    Ok(svg)
}

fn draw_histogram<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    h: &Histogram,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let (edges, counts) = bin_counts(h.values, h.bins);
    let (mut x0, mut x1) = (edges[0], edges[edges.len() - 1]);
    for l in &h.limits {
        if l.value.is_finite() {
            x0 = x0.min(l.value);
            x1 = x1.max(l.value);
        }
    }
    let pad = 0.05 * (x1 - x0);
    let ymax = counts.iter().copied().max().unwrap_or(0).max(1) as f64 * 1.1;
    let skipped = h.values.iter().filter(|v| !v.is_finite()).count();
    let title = if skipped > 0 {
        format!("{} ({} n/a)", h.title, skipped)
    } else {
        h.title.clone()
    };
    let mut ctx = ChartBuilder::on(root)
        .caption(&title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d((x0 - pad)..(x1 + pad), 0.0..ymax)?;
    ctx.configure_mesh()
        .x_desc(h.x_label.as_str())
        .y_desc("samples")
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    let color = PALETTE[0];
    ctx.draw_series(counts.iter().enumerate().map(|(i, c)| {
        Rectangle::new(
            [(edges[i], 0.0), (edges[i + 1], *c as f64)],
            color.mix(0.7).filled(),
        )
    }))?
    .label(format!("{} samples", h.values.len() - skipped))
    .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 18, y + 5)], color.filled()));
    for l in &h.limits {
        let style = RED.stroke_width(1);
        ctx.draw_series(DashedLineSeries::new(
            vec![(l.value, 0.0), (l.value, ymax)],
            6,
            4,
            style,
        ))?
        .label(l.name.as_str())
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], style));
    }
    ctx.configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.3))
        .position(SeriesLabelPosition::UpperRight)
        .draw()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn renders_curves_and_limit_into_svg() {
        let pts: Vec<(f64, f64)> = (0..50)
            .map(|i| (i as f64 * 0.1, (i as f64 * 0.1).sin()))
            .collect();
        let chart = Chart {
            title: "ratio".into(),
            x_label: "t [s]".into(),
            y_label: "M/M_allow [-]".into(),
            series: vec![Series {
                name: "link1_root".into(),
                points: &pts,
            }],
            limits: vec![Limit {
                name: "limit".into(),
                value: 1.0,
            }],
            equal_axes: false,
        };
        let svg = render_svg(&chart, 640, 400).unwrap();
        assert!(svg.starts_with("<svg"));
        assert!(svg.contains("link1_root") && svg.contains("limit"));
        assert!(svg.contains("<polyline"), "no curve drawn");
        // Deterministic: same data, same bytes.
        assert_eq!(svg, render_svg(&chart, 640, 400).unwrap());
    }

    #[test]
    fn histogram_bins_every_finite_value_once() {
        let v = [0.0, 0.1, 0.2, 0.95, 1.0, f64::NAN];
        let (edges, counts) = bin_counts(&v, 4);
        assert_eq!(edges.len(), 5);
        assert_eq!(counts, [3, 0, 0, 2]);
        assert_eq!(counts.iter().sum::<usize>(), 5);
        let (_, one) = bin_counts(&[2.0, 2.0], 3);
        assert_eq!(one, [2, 0, 0]);
        let h = Histogram {
            title: "max M/M_w".into(),
            x_label: "M/M_w [-]".into(),
            values: &v,
            bins: 4,
            limits: vec![Limit {
                name: "wrinkling".into(),
                value: 1.0,
            }],
        };
        let svg = render_histogram_svg(&h, 640, 400).unwrap();
        assert!(svg.starts_with("<svg") && svg.contains("(1 n/a)"));
        assert!(svg.contains("5 samples") && svg.contains("wrinkling"));
        assert_eq!(svg, render_histogram_svg(&h, 640, 400).unwrap());
    }
}
