//! SVG plots for people: line charts of time series with optional limit lines.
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
}
