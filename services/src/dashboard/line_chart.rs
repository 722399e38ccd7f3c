//! Line chart: several series over one x axis, optional min/max band per
//! series (decimated data: the band keeps the peaks of every bucket), solid
//! or dashed lines (measured vs model), linear or step shape, and horizontal
//! reference lines (the allowed damage). Non-finite samples break the line
//! and are never written into the SVG.

use super::chart_frame::{Axis, Frame, colour, coord, figure, no_data, svg_open};
use super::chart_frame::{PLOT_LEFT, PLOT_RIGHT};
use super::escape::escape_html;
use super::scale::Extent;

/// How a series is stroked.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LineStyle {
    Solid,
    Dashed,
}

/// How consecutive samples are joined.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// Straight segments between samples.
    Linear,
    /// The value holds until the next sample, then jumps (cumulative damage).
    Step,
}

/// One series: `y[i]` at `x[i]`; `band` = (min, max) per sample when decimated.
#[derive(Clone, Copy, Debug)]
pub struct ChartSeries<'a> {
    pub name: &'a str,
    pub x: &'a [f64],
    pub y: &'a [f64],
    pub band: Option<(&'a [f64], &'a [f64])>,
    pub style: LineStyle,
    pub shape: Shape,
    /// Palette index of its colour (`None`: its place among the series), so
    /// that a projection can wear the colour of the series it continues.
    pub colour: Option<usize>,
}

/// A horizontal line across the plot at `y`, named in the legend.
#[derive(Clone, Copy, Debug)]
pub struct ReferenceLine<'a> {
    pub name: &'a str,
    pub y: f64,
}

/// A line chart: title, axes, series and reference lines.
#[derive(Clone, Debug)]
pub struct LineChart<'a> {
    pub title: &'a str,
    pub x_axis: Axis<'a>,
    pub y_axis: Axis<'a>,
    pub series: Vec<ChartSeries<'a>>,
    pub references: Vec<ReferenceLine<'a>>,
    /// Start the y axis at zero (quantities that grow from zero, like damage).
    pub y_from_zero: bool,
}

impl ChartSeries<'_> {
    /// The samples where x and y (and the band, if any) are finite.
    fn finite_points(&self) -> impl Iterator<Item = Option<(usize, f64, f64)>> + '_ {
        let n = self.x.len().min(self.y.len());
        (0..n).map(move |i| {
            let (x, y) = (self.x[i], self.y[i]);
            (x.is_finite() && y.is_finite()).then_some((i, x, y))
        })
    }

    fn band_at(&self, i: usize) -> Option<(f64, f64)> {
        let (lo, hi) = self.band?;
        let (lo, hi) = (*lo.get(i)?, *hi.get(i)?);
        (lo.is_finite() && hi.is_finite()).then_some((lo, hi))
    }

    fn x_extent(&self) -> Option<Extent> {
        Extent::of(self.finite_points().flatten().map(|(_, x, _)| x))
    }

    fn y_extent(&self) -> Option<Extent> {
        let line = Extent::of(self.finite_points().flatten().map(|(_, _, y)| y));
        let band = Extent::of(
            self.finite_points()
                .flatten()
                .filter_map(|(i, _, _)| self.band_at(i))
                .flat_map(|(lo, hi)| [lo, hi]),
        );
        Extent::union(line, band)
    }
}

impl LineChart<'_> {
    /// The chart as an HTML `<figure>` holding the SVG and the legend.
    pub fn render(&self) -> String {
        let x_extent = self.series.iter().fold(None, |e, s| Extent::union(e, s.x_extent()));
        let y_data = self.series.iter().fold(None, |e, s| Extent::union(e, s.y_extent()));
        let (Some(x_extent), Some(y_data)) = (x_extent, y_data) else {
            return no_data(self.title, "No data");
        };
        let y_extent = self
            .references
            .iter()
            .filter(|r| r.y.is_finite())
            .fold(y_data, |e, r| e.including(r.y));
        let y_extent = if self.y_from_zero {
            y_extent.including(0.0)
        } else {
            y_extent
        };
        let frame = Frame::new(x_extent, y_extent);

        let mut svg = svg_open(self.title);
        svg.push_str(&frame.axes(&self.x_axis, &self.y_axis));
        let mut legend = Vec::new();
        for (index, series) in self.series.iter().enumerate() {
            let c = colour(series.colour.unwrap_or(index));
            if series.band.is_some() {
                for d in band_paths(series, &frame) {
                    svg.push_str(&format!(r#"<path class="band" d="{d}" fill="{c}"/>"#));
                }
            }
            let d = line_path(series, &frame);
            if !d.is_empty() {
                let dash = if series.style == LineStyle::Dashed {
                    r#" stroke-dasharray="6 4""#
                } else {
                    ""
                };
                svg.push_str(&format!(
                    r#"<path class="series" d="{d}" stroke="{c}"{dash}><title>{}</title></path>"#,
                    escape_html(series.name)
                ));
            }
            legend.push((series.name.to_string(), c, series.style == LineStyle::Dashed));
        }
        for reference in self.references.iter().filter(|r| r.y.is_finite()) {
            let y = coord(frame.y.map(reference.y));
            svg.push_str(&format!(
                r#"<line class="reference" x1="{l}" y1="{y}" x2="{r}" y2="{y}"><title>{}</title></line>"#,
                escape_html(reference.name),
                l = coord(PLOT_LEFT),
                r = coord(PLOT_RIGHT),
            ));
            legend.push((reference.name.to_string(), "#444", true));
        }
        svg.push_str("</svg>");
        figure(self.title, &svg, &legend)
    }
}

/// The `d` attribute of a series' line: `M` at the start of every run of
/// finite samples, `L` to each next sample (two per sample for a step).
pub fn line_path(series: &ChartSeries, frame: &Frame) -> String {
    let mut d = String::new();
    let mut previous_y: Option<f64> = None;
    for point in series.finite_points() {
        match point {
            None => previous_y = None,
            Some((_, x, y)) => {
                let (px, py) = (coord(frame.x.map(x)), coord(frame.y.map(y)));
                match previous_y {
                    None => d.push_str(&format!("M{px} {py}")),
                    Some(prev) if series.shape == Shape::Step => {
                        d.push_str(&format!(" L{px} {} L{px} {py}", coord(frame.y.map(prev))))
                    }
                    Some(_) => d.push_str(&format!(" L{px} {py}")),
                }
                previous_y = Some(y);
            }
        }
    }
    d
}

/// Closed outlines of the min/max band, one per run of finite samples: along
/// the maxima forwards, back along the minima.
fn band_paths(series: &ChartSeries, frame: &Frame) -> Vec<String> {
    let mut runs: Vec<Vec<(f64, f64, f64)>> = vec![Vec::new()];
    for point in series.finite_points() {
        match point.and_then(|(i, x, _)| series.band_at(i).map(|(lo, hi)| (x, lo, hi))) {
            Some(sample) => runs.last_mut().expect("at least one run").push(sample),
            None => runs.push(Vec::new()),
        }
    }
    runs.into_iter()
        .filter(|run| run.len() >= 2)
        .map(|run| {
            let upper = run
                .iter()
                .map(|&(x, _, hi)| format!("{} {}", coord(frame.x.map(x)), coord(frame.y.map(hi))));
            let lower = run
                .iter()
                .rev()
                .map(|&(x, lo, _)| format!("{} {}", coord(frame.x.map(x)), coord(frame.y.map(lo))));
            let points: Vec<String> = upper.chain(lower).collect();
            format!("M{} Z", points.join(" L"))
        })
        .collect()
}
