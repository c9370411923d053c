//! Line charts of time series (or paths in a plane): scaled to the data,
//! limits drawn on top of the curves and labelled on the line, shaded
//! phases, point markers, outlines of bodies, and the legend in its own
//! column beside the plot so it never covers data.

use anyhow::{anyhow, Result};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::axis::{decimals, finite_range, limit_on_scale, padded, short, tick_label};
use super::{color, LEGEND_WIDTH};

/// One curve of a chart.
pub struct Series<'a> {
    pub name: String,
    pub points: &'a [(f64, f64)],
    /// Drawn thin and grey, and left out of the axis range (values beyond
    /// the range are drawn on its edge): context, not the checked quantity.
    pub faded: bool,
}

impl<'a> Series<'a> {
    pub fn new(name: impl Into<String>, points: &'a [(f64, f64)]) -> Self {
        Series {
            name: name.into(),
            points,
            faded: false,
        }
    }
    /// A context curve (see [`Series::faded`]).
    pub fn faded(name: impl Into<String>, points: &'a [(f64, f64)]) -> Self {
        Series {
            faded: true,
            ..Series::new(name, points)
        }
    }
}

/// A horizontal reference line (e.g. the allowed moment ratio 1.0).
pub struct Limit {
    pub name: String,
    pub value: f64,
}

/// A shaded span of x (a phase of the run: "capture", "hold").
pub struct Band {
    pub name: String,
    pub x0: f64,
    pub x1: f64,
}

/// A labelled point (start, goal).
pub struct Marker {
    pub name: String,
    pub x: f64,
    pub y: f64,
}

/// A closed outline (a scene body projected onto the plot's plane).
pub struct Outline {
    pub name: String,
    pub points: Vec<(f64, f64)>,
}

/// A chart: title, axis labels, curves, limits, phases, markers, outlines.
#[derive(Default)]
pub struct Chart<'a> {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series<'a>>,
    pub limits: Vec<Limit>,
    pub bands: Vec<Band>,
    pub markers: Vec<Marker>,
    pub outlines: Vec<Outline>,
    /// Keep x and y at the same scale (for paths in space).
    pub equal_axes: bool,
}

/// The axis ranges: the data of the curves that are not faded (markers and
/// outlines included), limits only when [`limit_on_scale`] puts them there.
fn ranges(chart: &Chart) -> (f64, f64, f64, f64) {
    let solid = || chart.series.iter().filter(|s| !s.faded);
    let pts = || {
        solid()
            .flat_map(|s| s.points.iter().copied())
            .chain(chart.markers.iter().map(|m| (m.x, m.y)))
            .chain(chart.outlines.iter().flat_map(|o| o.points.iter().copied()))
            .filter(|p| p.0.is_finite() && p.1.is_finite())
    };
    let any_solid = pts().next().is_some();
    let all = || {
        chart
            .series
            .iter()
            .flat_map(|s| s.points.iter().copied())
            .filter(|p| p.0.is_finite() && p.1.is_finite())
    };
    let x = if any_solid {
        finite_range(pts().map(|p| p.0))
    } else {
        finite_range(all().map(|p| p.0))
    };
    let mut x = x.unwrap_or((0.0, 1.0));
    for b in &chart.bands {
        if b.x0.is_finite() && b.x1.is_finite() {
            x = (x.0.min(b.x0), x.1.max(b.x1));
        }
    }
    let y = if any_solid {
        finite_range(pts().map(|p| p.1))
    } else {
        finite_range(all().map(|p| p.1))
    };
    let mut y = y.unwrap_or((0.0, 1.0));
    let data = y;
    for l in &chart.limits {
        if limit_on_scale(l.value, data.0, data.1) {
            y = (y.0.min(l.value), y.1.max(l.value));
        }
    }
    let (x0, x1) = if chart.equal_axes {
        let s = 0.05 * (x.1 - x.0).max(1e-9);
        (x.0 - s, x.1 + s)
    } else {
        (x.0, x.1)
    };
    let (y0, y1) = if chart.equal_axes {
        let s = 0.05 * (y.1 - y.0).max(1e-9);
        (y.0 - s, y.1 + s)
    } else {
        padded(y.0, y.1)
    };
    if chart.equal_axes {
        let cx = 0.5 * (x0 + x1);
        let cy = 0.5 * (y0 + y1);
        let h = 0.5 * (x1 - x0).max(y1 - y0);
        return (cx - h, cx + h, cy - h, cy + h);
    }
    let x1 = if x1 > x0 { x1 } else { x0 + 1.0 };
    (x0, x1, y0, y1)
}

/// Render a chart as an SVG document (`width` includes the legend column).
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

/// A legend row: a sample of the line (or a box) and its text.
pub(super) struct Entry {
    pub text: String,
    pub style: ShapeStyle,
    pub dashed: bool,
    pub filled: bool,
}

/// The legend column at the right edge, one row per entry.
pub(super) fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    top: i32,
    entries: &[Entry],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let font = ("sans-serif", 13).into_font().color(&BLACK);
    let mut y = top;
    for e in entries {
        if e.filled {
            area.draw(&Rectangle::new([(4, y - 5), (24, y + 5)], e.style))?;
        } else if e.dashed {
            area.draw(&PathElement::new(vec![(4, y), (10, y)], e.style))?;
            area.draw(&PathElement::new(vec![(16, y), (24, y)], e.style))?;
        } else {
            area.draw(&PathElement::new(vec![(4, y), (24, y)], e.style))?;
        }
        // Long notes wrap onto a second line.
        let (first, rest) = wrap(&e.text, WRAP);
        area.draw(&Text::new(
            first,
            (30, y),
            font.pos(Pos::new(HPos::Left, VPos::Center)),
        ))?;
        y += 18;
        if let Some(rest) = rest {
            area.draw(&Text::new(
                rest,
                (30, y),
                font.pos(Pos::new(HPos::Left, VPos::Center)),
            ))?;
            y += 18;
        }
    }
    Ok(())
}

/// Characters per legend line (13 px text in the legend column).
const WRAP: usize = 30;

/// Splits `s` at the last space before `n` characters (one break at most).
fn wrap(s: &str, n: usize) -> (String, Option<String>) {
    if s.chars().count() <= n {
        return (s.to_string(), None);
    }
    let cut = s
        .char_indices()
        .take_while(|(i, _)| *i <= n)
        .filter(|(_, c)| *c == ' ')
        .map(|(i, _)| i)
        .last();
    match cut {
        Some(i) => (s[..i].to_string(), Some(s[i + 1..].to_string())),
        None => (s.to_string(), None),
    }
}

/// A curve that does not change (several joints at rest draw on top of
/// each other): named with its value so a hidden curve is still read.
fn constant_value(points: &[(f64, f64)]) -> Option<f64> {
    let (lo, hi) = finite_range(points.iter().map(|p| p.1))?;
    let tol = 1e-9 * (1.0 + lo.abs().max(hi.abs()));
    (hi - lo <= tol && points.len() > 1).then_some(lo)
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    chart: &Chart,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let (w, _) = root.dim_in_pixel();
    let (plot_area, legend_area) = root.split_horizontally(w.saturating_sub(LEGEND_WIDTH));
    let (x0, x1, y0, y1) = ranges(chart);
    let (dx, dy) = (decimals(x1 - x0), decimals(y1 - y0));
    let mut ctx = ChartBuilder::on(&plot_area)
        .caption(&chart.title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    ctx.configure_mesh()
        .x_desc(chart.x_label.as_str())
        .y_desc(chart.y_label.as_str())
        .x_label_formatter(&|v| tick_label(*v, dx))
        .y_label_formatter(&|v| tick_label(*v, dy))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    let mut entries = Vec::new();
    let clamp = |(x, y): (f64, f64)| (x.clamp(x0, x1), y.clamp(y0, y1));
    let font = ("sans-serif", 12).into_font();
    for (i, b) in chart.bands.iter().enumerate() {
        let shade = RGBColor(120, 120, 200).mix(0.10 + 0.06 * (i % 2) as f64);
        ctx.draw_series(std::iter::once(Rectangle::new(
            [clamp((b.x0, y0)), clamp((b.x1, y1))],
            shade.filled(),
        )))?;
        ctx.draw_series(std::iter::once(Text::new(
            b.name.clone(),
            clamp((0.5 * (b.x0 + b.x1), y1)),
            font.color(&RGBColor(60, 60, 120))
                .pos(Pos::new(HPos::Center, VPos::Top)),
        )))?;
    }
    for o in &chart.outlines {
        let grey = RGBColor(110, 110, 110);
        let mut pts = o.points.clone();
        if let Some(p) = pts.first().copied() {
            pts.push(p);
        }
        ctx.draw_series(std::iter::once(Polygon::new(
            pts.clone(),
            grey.mix(0.15).filled(),
        )))?;
        ctx.draw_series(std::iter::once(PathElement::new(pts, grey.stroke_width(1))))?;
        if let Some((cx, cy)) = centroid(&o.points) {
            ctx.draw_series(std::iter::once(Text::new(
                o.name.clone(),
                clamp((cx, cy)),
                font.color(&grey).pos(Pos::new(HPos::Center, VPos::Center)),
            )))?;
        }
    }
    if !chart.outlines.is_empty() {
        entries.push(Entry {
            text: "scene bodies (outlines)".into(),
            style: RGBColor(110, 110, 110).mix(0.4).filled(),
            dashed: false,
            filled: true,
        });
    }
    let mut solid_index = 0;
    for s in &chart.series {
        let (style, faded_note) = if s.faded {
            (RGBColor(150, 150, 150).stroke_width(1), true)
        } else {
            let c = color(solid_index);
            solid_index += 1;
            (c.stroke_width(2), false)
        };
        let pts: Vec<(f64, f64)> = s
            .points
            .iter()
            .copied()
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect();
        let clipped = pts.iter().any(|p| p.1 > y1 || p.1 < y0);
        ctx.draw_series(LineSeries::new(pts.iter().map(|p| clamp(*p)), style))?;
        let mut text = s.name.clone();
        // A constant coordinate of a path is no news; a resting joint is.
        if let Some(v) = constant_value(s.points).filter(|_| !chart.equal_axes) {
            let v = if v.abs() < 1e-9 { 0.0 } else { v };
            text += &format!(" (constant {})", short(v));
        }
        if faded_note && clipped {
            text += " (off scale: drawn on the edge)";
        }
        entries.push(Entry {
            text,
            style,
            dashed: false,
            filled: false,
        });
    }
    for (i, m) in chart.markers.iter().enumerate() {
        ctx.draw_series(std::iter::once(Circle::new(
            clamp((m.x, m.y)),
            5,
            BLACK.filled(),
        )))?;
        // Alternate sides, so a start and a goal close together stay legible.
        let (text, side) = if i % 2 == 0 {
            (format!("{} ", m.name), HPos::Right)
        } else {
            (format!(" {}", m.name), HPos::Left)
        };
        ctx.draw_series(std::iter::once(Text::new(
            text,
            clamp((m.x, m.y)),
            font.color(&BLACK).pos(Pos::new(side, VPos::Bottom)),
        )))?;
    }
    // Limits last: on top of every curve, thick enough to be seen on one.
    let limit_color = RGBColor(200, 0, 0);
    for l in &chart.limits {
        let style = limit_color.stroke_width(2);
        let on_scale = l.value >= y0 && l.value <= y1;
        if on_scale {
            ctx.draw_series(DashedLineSeries::new(
                vec![(x0, l.value), (x1, l.value)],
                8,
                5,
                style,
            ))?;
            // Labelled at the left end (phase names sit at the top right).
            ctx.draw_series(std::iter::once(Text::new(
                format!(" {} = {}", l.name, short(l.value)),
                (x0, l.value),
                font.color(&limit_color)
                    .pos(Pos::new(HPos::Left, VPos::Bottom)),
            )))?;
        }
        let peak = finite_range(
            chart
                .series
                .iter()
                .filter(|s| !s.faded)
                .flat_map(|s| s.points.iter().map(|p| p.1)),
        );
        let text = match (on_scale, peak) {
            (true, _) => format!("{} = {}", l.name, short(l.value)),
            (false, Some((lo, hi))) => format!(
                "{} = {} (off scale; data {} to {})",
                l.name,
                short(l.value),
                short(lo),
                short(hi)
            ),
            (false, None) => format!("{} = {} (off scale)", l.name, short(l.value)),
        };
        entries.push(Entry {
            text,
            style,
            dashed: true,
            filled: false,
        });
    }
    for (i, b) in chart.bands.iter().enumerate() {
        entries.push(Entry {
            text: format!("{}: {}-{}", b.name, short(b.x0), short(b.x1)),
            style: RGBColor(120, 120, 200)
                .mix(0.25 + 0.1 * (i % 2) as f64)
                .filled(),
            dashed: false,
            filled: true,
        });
    }
    draw_legend(&legend_area, 48, &entries)
}

fn centroid(points: &[(f64, f64)]) -> Option<(f64, f64)> {
    if points.is_empty() {
        return None;
    }
    let n = points.len() as f64;
    let (sx, sy) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), p| (a + p.0, b + p.1));
    Some((sx / n, sy / n))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The legend's text, wrapped lines joined again.
    fn legend(svg: &str) -> String {
        crate::plot::texts(svg).join(" ")
    }

    fn ratio_chart(pts: &[(f64, f64)]) -> Chart<'_> {
        Chart {
            title: "ratio".into(),
            x_label: "t [s]".into(),
            y_label: "M/M_allow [-]".into(),
            series: vec![Series::new("link1_root", pts)],
            limits: vec![Limit {
                name: "limit".into(),
                value: 1.0,
            }],
            ..Default::default()
        }
    }

    #[test]
    fn renders_curves_and_limit_into_svg() {
        let pts: Vec<(f64, f64)> = (0..50)
            .map(|i| (i as f64 * 0.1, (i as f64 * 0.1).sin()))
            .collect();
        let chart = ratio_chart(&pts);
        let svg = render_svg(&chart, 900, 400).unwrap();
        assert!(svg.starts_with("<svg"));
        assert!(svg.contains("link1_root") && svg.contains("limit = 1"));
        assert!(svg.contains("<polyline"), "no curve drawn");
        // Deterministic: same data, same bytes.
        assert_eq!(svg, render_svg(&chart, 900, 400).unwrap());
    }

    #[test]
    fn a_tiny_ratio_is_scaled_to_its_data_and_the_limit_named_off_scale() {
        // The debris capture's moment ratio peaks at 0.003.
        let pts: Vec<(f64, f64)> = (0..50)
            .map(|i| (i as f64, 0.003 * (i as f64 / 49.0)))
            .collect();
        let chart = ratio_chart(&pts);
        let (_, _, y0, y1) = ranges(&chart);
        assert_eq!(y0, 0.0);
        assert!(
            y1 < 0.004 && y1 > 0.003,
            "axis to {y1}, not scaled to the data"
        );
        let svg = render_svg(&chart, 900, 400).unwrap();
        assert!(legend(&svg).contains("limit = 1 (off scale; data 0 to 0.003)"));
    }

    #[test]
    fn a_curve_at_its_limit_keeps_the_limit_on_the_axis() {
        let pts: Vec<(f64, f64)> = (0..50).map(|i| (i as f64, (i as f64 / 49.0))).collect();
        let (_, _, _, y1) = ranges(&ratio_chart(&pts));
        assert!(y1 >= 1.0);
    }

    #[test]
    fn faded_context_does_not_set_the_scale() {
        let checked: Vec<(f64, f64)> = (0..10).map(|i| (i as f64, 0.001 * i as f64)).collect();
        let after: Vec<(f64, f64)> = (10..20).map(|i| (i as f64, 0.1 * i as f64)).collect();
        let chart = Chart {
            series: vec![
                Series::new("EE error", &checked),
                Series::faded("after the plan", &after),
            ],
            bands: vec![Band {
                name: "capture".into(),
                x0: 9.0,
                x1: 19.0,
            }],
            ..Default::default()
        };
        let (x0, x1, _, y1) = ranges(&chart);
        assert!(y1 < 0.01, "faded curve set the scale: {y1}");
        assert!(x0 <= 0.0 && x1 >= 19.0, "band outside the x range");
        let svg = render_svg(&chart, 900, 400).unwrap();
        assert!(legend(&svg).contains("after the plan (off scale: drawn on the edge)"));
        assert!(legend(&svg).contains("capture: 9-19"));
    }

    #[test]
    fn resting_joints_are_named_with_their_value() {
        let moving: Vec<(f64, f64)> = (0..10).map(|i| (i as f64, i as f64)).collect();
        let rest: Vec<(f64, f64)> = (0..10).map(|i| (i as f64, -1.2e-16)).collect();
        let chart = Chart {
            series: vec![Series::new("joint1", &moving), Series::new("joint4", &rest)],
            ..Default::default()
        };
        let svg = render_svg(&chart, 900, 400).unwrap();
        let t = crate::plot::texts(&svg);
        assert!(t.iter().any(|x| x == "joint4 (constant 0)"));
        assert!(!legend(&svg).contains("joint1 (constant"));
        assert!(!t.iter().any(|x| x == "-0" || x == "-0.0"), "{t:?}");
    }

    #[test]
    fn legend_text_wraps_once_at_a_space() {
        let (a, b) = wrap("wrinkling = 1 (off scale; data 0 to 0.003)", 26);
        assert_eq!(a, "wrinkling = 1 (off scale;");
        assert_eq!(b.as_deref(), Some("data 0 to 0.003)"));
        // About 6.5 px a character at 13 px, after the 30 px line sample.
        assert!(WRAP * 13 / 2 + 30 <= super::super::LEGEND_WIDTH as usize);
        assert_eq!(wrap("short", 26), ("short".to_string(), None));
    }
}
