//! Bar histogram: counts per bin of a value range (rainflow cycles per
//! stress-range bin). Half cycles count 0.5, so counts are real numbers.

use super::chart_frame::{Axis, Frame, TickFormat, colour, coord, figure, no_data, svg_open};
use super::escape::escape_html;
use super::number_format::fixed;
use super::scale::Extent;

/// One bar: `count` values fell in `[lower, upper)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bar {
    pub lower: f64,
    pub upper: f64,
    pub count: f64,
}

/// A histogram with its axes.
#[derive(Clone, Debug)]
pub struct Histogram<'a> {
    pub title: &'a str,
    pub x_axis: Axis<'a>,
    pub count_label: &'a str,
    pub bars: Vec<Bar>,
}

impl Histogram<'_> {
    /// The histogram as an HTML `<figure>`; a clear message when no bin has a count.
    pub fn render(&self) -> String {
        let bars: Vec<Bar> = self
            .bars
            .iter()
            .copied()
            .filter(|b| b.lower.is_finite() && b.upper.is_finite() && b.count.is_finite() && b.upper > b.lower)
            .collect();
        let x_extent = Extent::of(bars.iter().flat_map(|b| [b.lower, b.upper]));
        let y_max = bars.iter().map(|b| b.count).fold(0.0, f64::max);
        let Some(x_extent) = x_extent.filter(|_| y_max > 0.0) else {
            return no_data(self.title, "No cycles counted");
        };
        let frame = Frame::new(x_extent, Extent { min: 0.0, max: y_max });
        let y_axis = Axis {
            label: self.count_label,
            unit: "",
            ticks: TickFormat::Number,
        };
        let mut svg = svg_open(self.title);
        svg.push_str(&frame.axes(&self.x_axis, &y_axis));
        for bar in bars.iter().filter(|b| b.count > 0.0) {
            let (left, right) = (frame.x.map(bar.lower), frame.x.map(bar.upper));
            let top = frame.y.map(bar.count);
            let base = frame.y.map(0.0);
            // A 1-unit gap between neighbouring bars, never a negative width.
            let width = (right - left - 1.0).max(0.5);
            svg.push_str(&format!(
                r#"<rect class="bar" x="{x}" y="{y}" width="{w}" height="{h}" fill="{c}"><title>{lo}–{hi} {unit}: {n}</title></rect>"#,
                x = coord(left),
                y = coord(top),
                w = coord(width),
                h = coord(base - top),
                c = colour(0),
                lo = fixed(Some(bar.lower), 1),
                hi = fixed(Some(bar.upper), 1),
                unit = escape_html(self.x_axis.unit),
                n = fixed(Some(bar.count), 1),
            ));
        }
        svg.push_str("</svg>");
        figure(self.title, &svg, &[])
    }
}
