//! SVG plots for people: line charts of time series and paths
//! ([`chart`]), histograms ([`histogram`]), and the axis rules both share
//! ([`axis`]: scaled to the data, limits on or off the scale, no "-0.0").
//!
//! Plots are rendered with plotters' SVG backend into a string (no fonts
//! needed: text is left to the SVG viewer), so the caller writes them
//! atomically. The legend has its own column at the right edge.

pub mod axis;
pub mod chart;
pub mod histogram;

pub use chart::{render_svg, Band, Chart, Limit, Marker, Outline, Series};
pub use histogram::{render_histogram_svg, Histogram};

use plotters::style::RGBColor;

/// Width of the legend column, px.
pub const LEGEND_WIDTH: u32 = 240;

const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
    RGBColor(188, 189, 34),
];

/// The colour of the `i`-th curve (red is kept for limits).
pub fn color(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// The text nodes of an SVG, trimmed, in order (tests read labels with it).
#[cfg(test)]
pub fn texts(svg: &str) -> Vec<String> {
    svg.split("</text>")
        .filter_map(|chunk| chunk.rfind('>').map(|i| chunk[i + 1..].trim().to_string()))
        .filter(|t| !t.is_empty())
        .collect()
}
