//! Histograms of campaign samples: integer counts on the y axis, limits as
//! vertical lines labelled on the line, the legend beside the plot.

use anyhow::{anyhow, Result};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::axis::{decimals, short, tick_label};
use super::chart::{draw_legend, Entry, Limit};
use super::{color, LEGEND_WIDTH};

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

/// Render a histogram as an SVG document (`width` includes the legend).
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
    let (w, _) = root.dim_in_pixel();
    let (plot_area, legend_area) = root.split_horizontally(w.saturating_sub(LEGEND_WIDTH));
    let (edges, counts) = bin_counts(h.values, h.bins);
    let (mut x0, mut x1) = (edges[0], edges[edges.len() - 1]);
    for l in &h.limits {
        if l.value.is_finite() {
            x0 = x0.min(l.value);
            x1 = x1.max(l.value);
        }
    }
    let pad = 0.05 * (x1 - x0);
    // Counts are whole numbers: an integer axis, so ticks never read "9.0".
    let ymax = counts.iter().copied().max().unwrap_or(0).max(1);
    let ymax = (ymax + ymax.div_ceil(10)) as i64;
    let skipped = h.values.iter().filter(|v| !v.is_finite()).count();
    let title = if skipped > 0 {
        format!("{} ({} n/a)", h.title, skipped)
    } else {
        h.title.clone()
    };
    let dx = decimals(x1 - x0 + 2.0 * pad);
    let mut ctx = ChartBuilder::on(&plot_area)
        .caption(&title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d((x0 - pad)..(x1 + pad), 0i64..ymax)?;
    ctx.configure_mesh()
        .x_desc(h.x_label.as_str())
        .y_desc("samples")
        .x_label_formatter(&|v| tick_label(*v, dx))
        .y_labels((ymax as usize + 1).min(11))
        .y_label_formatter(&|v| format!("{v}"))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    let c = color(0);
    ctx.draw_series(counts.iter().enumerate().map(|(i, n)| {
        Rectangle::new(
            [(edges[i], 0i64), (edges[i + 1], *n as i64)],
            c.mix(0.7).filled(),
        )
    }))?;
    let mut entries = vec![Entry {
        text: format!("{} samples", h.values.len() - skipped),
        style: c.mix(0.7).filled(),
        dashed: false,
        filled: true,
    }];
    let red = RGBColor(200, 0, 0);
    let font = ("sans-serif", 12).into_font();
    for l in &h.limits {
        let style = red.stroke_width(2);
        ctx.draw_series(DashedLineSeries::new(
            vec![(l.value, 0i64), (l.value, ymax)],
            8,
            5,
            style,
        ))?;
        ctx.draw_series(std::iter::once(Text::new(
            format!(" {} = {}", l.name, short(l.value)),
            (l.value, ymax),
            font.color(&red).pos(Pos::new(HPos::Left, VPos::Top)),
        )))?;
        entries.push(Entry {
            text: format!("{} = {}", l.name, short(l.value)),
            style,
            dashed: true,
            filled: false,
        });
    }
    draw_legend(&legend_area, 48, &entries)
}

#[cfg(test)]
mod tests {
    use super::*;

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
        let svg = render_histogram_svg(&h, 900, 400).unwrap();
        assert!(svg.starts_with("<svg") && svg.contains("(1 n/a)"));
        assert!(svg.contains("5 samples") && svg.contains("wrinkling = 1"));
        assert_eq!(svg, render_histogram_svg(&h, 900, 400).unwrap());
    }

    #[test]
    fn counts_are_labelled_as_whole_numbers() {
        let v: Vec<f64> = (0..17).map(|i| (i % 3) as f64).collect();
        let h = Histogram {
            title: "t".into(),
            x_label: "x".into(),
            values: &v,
            bins: 3,
            limits: vec![],
        };
        let svg = render_histogram_svg(&h, 900, 400).unwrap();
        let t = crate::plot::texts(&svg);
        assert!(t.iter().any(|x| x == "6"), "no tick at 6 samples: {t:?}");
        // Counts 0..7 on the y axis, never "7.0" (the x axis ends at 2).
        assert!(t.iter().any(|x| x == "7"), "{t:?}");
        assert!(
            !t.iter().any(|x| x == "7.0" || x == "6.0"),
            "fractional counts: {t:?}"
        );
    }
}
