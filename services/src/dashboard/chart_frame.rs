//! The frame every chart shares: SVG size, plot area, axes with ticks, tick
//! labels and unit-bearing axis titles, the colour palette and the "no data"
//! state. Charts scale with the page width (`viewBox`), so one drawing reads
//! on a desktop and on a phone.

use super::escape::escape_html;
use super::number_format::tick_label;
use super::scale::{Extent, LinearScale, nice_step};
use crate::calendar::date_of_unix_seconds;

/// SVG user units: width and height of the drawing.
pub const WIDTH: f64 = 480.0;
pub const HEIGHT: f64 = 270.0;
/// The plot area inside the drawing (axes on its left and bottom edges).
pub const PLOT_LEFT: f64 = 60.0;
pub const PLOT_RIGHT: f64 = 468.0;
pub const PLOT_TOP: f64 = 12.0;
pub const PLOT_BOTTOM: f64 = 222.0;

/// Twelve colours, distinct on white: the Okabe-Ito set without its black
/// and yellow (distinguishable with the common colour-vision deficiencies),
/// then six darker ones of Paul Tol's "muted" scheme; a chart with more
/// series starts again.
pub const PALETTE: [&str; 12] = [
    "#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#332288", "#117733", "#882255", "#AA4499",
    "#999933", "#661100",
];

/// The colour of the `index`-th series.
pub fn colour(index: usize) -> &'static str {
    PALETTE[index % PALETTE.len()]
}

/// How an axis labels its ticks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TickFormat {
    /// Plain numbers.
    Number,
    /// The values are Unix seconds; ticks fall on whole days and read `YYYY-MM-DD`.
    Date,
}

/// An axis title with its unit, e.g. `time` and `s` -> "time [s]".
#[derive(Clone, Copy, Debug)]
pub struct Axis<'a> {
    pub label: &'a str,
    pub unit: &'a str,
    pub ticks: TickFormat,
}

impl Axis<'_> {
    fn title(&self) -> String {
        if self.unit.is_empty() {
            escape_html(self.label)
        } else {
            format!("{} [{}]", escape_html(self.label), escape_html(self.unit))
        }
    }
}

/// A coordinate for an SVG attribute, two decimals (callers pass finite values).
pub fn coord(value: f64) -> String {
    format!("{value:.2}")
}

/// The scales of a plot over the data extents.
#[derive(Clone, Copy, Debug)]
pub struct Frame {
    pub x: LinearScale,
    pub y: LinearScale,
}

impl Frame {
    /// Scales that map `x` onto [PLOT_LEFT, PLOT_RIGHT] and `y` onto [PLOT_BOTTOM, PLOT_TOP].
    pub fn new(x: Extent, y: Extent) -> Frame {
        Frame {
            x: LinearScale::new(x, PLOT_LEFT, PLOT_RIGHT),
            y: LinearScale::new(y, PLOT_BOTTOM, PLOT_TOP),
        }
    }

    /// Grid lines, tick marks, tick labels and axis titles.
    pub fn axes(&self, x_axis: &Axis, y_axis: &Axis) -> String {
        let mut svg = String::new();
        let (y_ticks, y_step) = self.y.ticks(5);
        for value in y_ticks {
            let y = coord(self.y.map(value));
            svg.push_str(&format!(
                r#"<line class="grid" x1="{l}" y1="{y}" x2="{r}" y2="{y}"/><text class="tick" x="{tx}" y="{y}" text-anchor="end" dominant-baseline="middle">{label}</text>"#,
                l = coord(PLOT_LEFT),
                r = coord(PLOT_RIGHT),
                tx = coord(PLOT_LEFT - 6.0),
                label = tick_label(value, y_step),
            ));
        }
        for (value, label) in self.x_ticks(x_axis.ticks) {
            let x = coord(self.x.map(value));
            svg.push_str(&format!(
                r#"<line class="tick-mark" x1="{x}" y1="{b}" x2="{x}" y2="{b5}"/><text class="tick" x="{x}" y="{ty}" text-anchor="middle">{label}</text>"#,
                b = coord(PLOT_BOTTOM),
                b5 = coord(PLOT_BOTTOM + 5.0),
                ty = coord(PLOT_BOTTOM + 19.0),
            ));
        }
        svg.push_str(&format!(
            r#"<line class="axis" x1="{l}" y1="{b}" x2="{r}" y2="{b}"/><line class="axis" x1="{l}" y1="{t}" x2="{l}" y2="{b}"/>"#,
            l = coord(PLOT_LEFT),
            r = coord(PLOT_RIGHT),
            t = coord(PLOT_TOP),
            b = coord(PLOT_BOTTOM),
        ));
        svg.push_str(&format!(
            r#"<text class="axis-title" x="{x}" y="{y}" text-anchor="middle">{title}</text>"#,
            x = coord((PLOT_LEFT + PLOT_RIGHT) / 2.0),
            y = coord(HEIGHT - 8.0),
            title = x_axis.title(),
        ));
        svg.push_str(&format!(
            r#"<text class="axis-title" x="0" y="0" text-anchor="middle" transform="translate(14 {y}) rotate(-90)">{title}</text>"#,
            y = coord((PLOT_TOP + PLOT_BOTTOM) / 2.0),
            title = y_axis.title(),
        ));
        svg
    }

    /// x tick values with their labels.
    fn x_ticks(&self, format: TickFormat) -> Vec<(f64, String)> {
        match format {
            TickFormat::Number => {
                let (ticks, step) = self.x.ticks(5);
                ticks.into_iter().map(|v| (v, tick_label(v, step))).collect()
            }
            TickFormat::Date => {
                const DAY: f64 = 86_400.0;
                let Extent { min, max } = self.x.domain();
                if max - min > 2.0 * 365.25 * DAY {
                    return year_ticks(min, max);
                }
                let step = nice_step((max - min) / DAY / 3.0).max(1.0).round() * DAY;
                let first = (min / step).ceil() as i64;
                let last = (max / step).floor() as i64;
                (first..=last)
                    .map(|k| k as f64 * step)
                    .map(|v| (v, date_of_unix_seconds(v)))
                    .collect()
            }
        }
    }
}

/// Ticks on the 1 January of every 1, 2, 5, 10, ... years across `min..max`
/// (Unix s), labelled with the year: a span of years reads in years.
fn year_ticks(min: f64, max: f64) -> Vec<(f64, String)> {
    let year_of = |t: f64| date_of_unix_seconds(t)[..4].parse::<i64>().unwrap_or(1970);
    let new_year = |y: i64| {
        hydrotwin_core::fatigue::CivilDate::parse(&format!("{y:04}-01-01"))
            .map(|d| d.days_since_epoch() as f64 * 86_400.0)
    };
    let (first, last) = (year_of(min), year_of(max));
    let step = (nice_step((last - first) as f64 / 4.0).max(1.0).round() as i64).max(1);
    (first..=last)
        .filter(|y| y.rem_euclid(step) == 0)
        .filter_map(|y| new_year(y).map(|t| (t, y)))
        .filter(|(t, _)| (min..=max).contains(t))
        .map(|(t, y)| (t, y.to_string()))
        .collect()
}

/// The opening `<svg>` tag with an accessible name.
pub fn svg_open(title: &str) -> String {
    format!(
        r#"<svg class="plot" viewBox="0 0 {w} {h}" role="img" aria-label="{title}" xmlns="http://www.w3.org/2000/svg">"#,
        w = WIDTH,
        h = HEIGHT,
        title = escape_html(title),
    )
}

/// A chart in a `<figure>` with its caption and an optional legend below.
pub fn figure(title: &str, svg: &str, legend: &[(String, &str, bool)]) -> String {
    let mut html = format!(
        r#"<figure class="chart"><figcaption>{}</figcaption>{svg}"#,
        escape_html(title)
    );
    if !legend.is_empty() {
        html.push_str(r#"<ul class="legend">"#);
        for (name, colour, dashed) in legend {
            let class = if *dashed { "swatch dashed" } else { "swatch" };
            html.push_str(&format!(
                r#"<li><span class="{class}" style="border-color:{colour}"></span>{}</li>"#,
                escape_html(name)
            ));
        }
        html.push_str("</ul>");
    }
    html.push_str("</figure>");
    html
}

/// The chart of a data set with nothing to draw: the frame and a clear message.
pub fn no_data(title: &str, message: &str) -> String {
    let svg = format!(
        r#"{open}<rect class="frame" x="{l}" y="{t}" width="{w}" height="{h}"/><text class="no-data" x="{cx}" y="{cy}" text-anchor="middle" dominant-baseline="middle">{message}</text></svg>"#,
        open = svg_open(title),
        l = coord(PLOT_LEFT),
        t = coord(PLOT_TOP),
        w = coord(PLOT_RIGHT - PLOT_LEFT),
        h = coord(PLOT_BOTTOM - PLOT_TOP),
        cx = coord((PLOT_LEFT + PLOT_RIGHT) / 2.0),
        cy = coord((PLOT_TOP + PLOT_BOTTOM) / 2.0),
        message = escape_html(message),
    );
    figure(title, &svg, &[]).replacen(r#"class="chart""#, r#"class="chart empty""#, 1)
}
