//! Chart geometry: data extremes land on the plot edges exactly, gaps and
//! empty data never put NaN into the SVG.

use crate::dashboard::chart_frame::{Axis, PLOT_BOTTOM, PLOT_LEFT, PLOT_RIGHT, PLOT_TOP, TickFormat, colour};
use crate::dashboard::damage_chart::{Projection, damage_chart};
use crate::dashboard::histogram_chart::{Bar, Histogram};
use crate::dashboard::line_chart::{ChartSeries, LineChart, LineStyle, Shape};
use crate::dashboard::view_model::{DamageHistory, DamagePoint};

const TIME: Axis = Axis {
    label: "time",
    unit: "s",
    ticks: TickFormat::Number,
};
const STRESS: Axis = Axis {
    label: "stress",
    unit: "MPa",
    ticks: TickFormat::Number,
};

fn series<'a>(x: &'a [f64], y: &'a [f64]) -> ChartSeries<'a> {
    ChartSeries {
        name: "s",
        x,
        y,
        band: None,
        style: LineStyle::Solid,
        shape: Shape::Linear,
        colour: None,
    }
}

fn chart<'a>(series: Vec<ChartSeries<'a>>) -> LineChart<'a> {
    LineChart {
        title: "t",
        x_axis: TIME,
        y_axis: STRESS,
        series,
        references: Vec::new(),
        y_from_zero: false,
    }
}

/// The `d` attributes of every `<path class="{class}"`.
fn path_data(svg: &str, class: &str) -> Vec<String> {
    let marker = format!(r#"<path class="{class}" d=""#);
    svg.match_indices(&marker)
        .map(|(i, _)| {
            let rest = &svg[i + marker.len()..];
            rest[..rest.find('"').unwrap()].to_string()
        })
        .collect()
}

/// (x, y) pairs of a path made of `M`, `L` and `Z` commands.
fn path_points(d: &str) -> Vec<(f64, f64)> {
    let numbers: Vec<f64> = d
        .split(|c: char| c == 'M' || c == 'L' || c == 'Z' || c.is_whitespace())
        .filter(|s| !s.is_empty())
        .map(|s| s.parse().unwrap())
        .collect();
    numbers.chunks(2).map(|p| (p[0], p[1])).collect()
}

fn extremes(points: &[(f64, f64)]) -> (f64, f64, f64, f64) {
    let xs = points.iter().map(|p| p.0);
    let ys = points.iter().map(|p| p.1);
    (
        xs.clone().fold(f64::INFINITY, f64::min),
        xs.fold(f64::NEG_INFINITY, f64::max),
        ys.clone().fold(f64::INFINITY, f64::min),
        ys.fold(f64::NEG_INFINITY, f64::max),
    )
}

/// The smallest and largest x and y of the data map onto the plot's left,
/// right, bottom and top edges exactly (SVG y grows downwards), wherever in
/// the series they occur; every point is inside the plot.
#[test]
fn line_path_maps_data_extremes_to_plot_edges_exactly() {
    let x = [3.0, -2.0, 0.5, 7.0, 1.0];
    let y = [4.0, 0.0, 11.0, -3.0, 2.5];
    let svg = chart(vec![series(&x, &y)]).render();
    let paths = path_data(&svg, "series");
    assert_eq!(paths.len(), 1);
    let points = path_points(&paths[0]);
    assert_eq!(points.len(), 5);
    assert_eq!(extremes(&points), (PLOT_LEFT, PLOT_RIGHT, PLOT_TOP, PLOT_BOTTOM));
    // x = 3 lies at 5/9 of the width: 60 + 408 * 5/9 = 286.67 (two decimals).
    assert_eq!(points[0].0, 286.67);
}

/// With a min/max band the band's extremes, not the line's, set the y scale:
/// the band outline reaches the top and bottom edges, the line stays inside.
#[test]
fn min_max_band_sets_the_y_extent() {
    let x = [0.0, 1.0, 2.0];
    let y = [5.0, 6.0, 5.5];
    let lo = [4.0, 1.0, 5.0];
    let hi = [6.0, 9.0, 6.0];
    let mut s = series(&x, &y);
    s.band = Some((&lo, &hi));
    let svg = chart(vec![s]).render();
    let band = path_points(&path_data(&svg, "band")[0]);
    assert_eq!(band.len(), 6);
    assert_eq!(extremes(&band), (PLOT_LEFT, PLOT_RIGHT, PLOT_TOP, PLOT_BOTTOM));
    let (_, _, line_top, line_bottom) = extremes(&path_points(&path_data(&svg, "series")[0]));
    assert!(line_top > PLOT_TOP && line_bottom < PLOT_BOTTOM);
}

/// Series without data, or with only non-finite samples, render the "no data"
/// state; a NaN inside a series breaks the line into two runs. No NaN or inf
/// reaches the SVG in any case.
#[test]
fn empty_and_non_finite_data_never_write_nan() {
    let empty = chart(vec![series(&[], &[])]).render();
    assert!(empty.contains("No data") && empty.contains("chart empty"));
    assert!(chart(Vec::new()).render().contains("No data"));
    let nan = [f64::NAN, f64::INFINITY];
    assert!(chart(vec![series(&[0.0, 1.0], &nan)]).render().contains("No data"));

    let x = [0.0, 1.0, 2.0, 3.0, 4.0];
    let y = [1.0, 2.0, f64::NAN, 3.0, 1.0];
    let svg = chart(vec![series(&x, &y)]).render();
    let d = &path_data(&svg, "series")[0];
    assert_eq!(d.matches('M').count(), 2, "{d}");
    // A flat series is drawn across the middle of the plot.
    let flat = chart(vec![series(&[2.0], &[7.0])]).render();
    let p = path_points(&path_data(&flat, "series")[0]);
    assert_eq!(p[0].1, (PLOT_TOP + PLOT_BOTTOM) / 2.0);
    // Rust writes non-finite floats as `NaN`, `inf` and `-inf`.
    for text in [&empty, &svg, &flat] {
        assert!(!text.contains("NaN") && !text.contains("inf"), "{text}");
    }
}

/// A step series holds each value until the next sample: two segments per step,
/// the first horizontal.
#[test]
fn step_shape_holds_the_value_until_the_next_sample() {
    let x = [0.0, 1.0, 2.0];
    let y = [0.0, 1.0, 2.0];
    let mut s = series(&x, &y);
    s.shape = Shape::Step;
    let svg = chart(vec![s]).render();
    let p = path_points(&path_data(&svg, "series")[0]);
    assert_eq!(p.len(), 5);
    assert_eq!(p[1].1, p[0].1);
    assert_eq!(p[2].0, p[1].0);
    assert_eq!(p[4], (PLOT_RIGHT, PLOT_TOP));
}

/// The tallest bar spans the full plot height from the zero baseline; the
/// first bar starts at the left edge, the last ends one unit (the gap) before
/// the right edge; empty histograms say so.
#[test]
fn histogram_bars_span_the_plot() {
    let histogram = Histogram {
        title: "ranges",
        x_axis: STRESS,
        count_label: "cycles",
        bars: vec![
            Bar {
                lower: 10.0,
                upper: 20.0,
                count: 4.0,
            },
            Bar {
                lower: 20.0,
                upper: 30.0,
                count: 0.5,
            },
        ],
    };
    let svg = histogram.render();
    let rects: Vec<(f64, f64, f64, f64)> = svg
        .match_indices(r#"<rect class="bar""#)
        .map(|(i, _)| {
            let tag = &svg[i..i + svg[i..].find('>').unwrap()];
            let attr = |name: &str| -> f64 {
                let start = tag.find(&format!(r#" {name}=""#)).unwrap() + name.len() + 3;
                tag[start..start + tag[start..].find('"').unwrap()].parse().unwrap()
            };
            (attr("x"), attr("y"), attr("width"), attr("height"))
        })
        .collect();
    assert_eq!(rects.len(), 2);
    assert_eq!(rects[0].0, PLOT_LEFT);
    assert_eq!(rects[0].1, PLOT_TOP);
    assert_eq!(rects[0].1 + rects[0].3, PLOT_BOTTOM);
    assert_eq!(rects[1].0 + rects[1].2, PLOT_RIGHT - 1.0);
    // 0.5 of 4 cycles: one eighth of the height.
    assert!((rects[1].3 - (PLOT_BOTTOM - PLOT_TOP) / 8.0).abs() < 0.01);

    let empty = Histogram {
        bars: Vec::new(),
        ..histogram
    };
    assert!(empty.render().contains("No cycles counted"));
}

/// Damage is drawn in percent from 0 % with dates on the x axis; the allowed damage
/// line appears once the worst damage reaches half of it, or with a projection.
#[test]
fn damage_chart_shows_dates_and_the_allowed_damage_near_the_limit() {
    let history = |damage: f64| {
        vec![DamageHistory {
            hot_spot: "lug".into(),
            points: vec![
                DamagePoint {
                    time_unix_s: 1_735_689_600.0,
                    damage: 0.01,
                },
                DamagePoint {
                    time_unix_s: 1_738_368_000.0,
                    damage,
                },
            ],
        }]
    };
    let far = damage_chart(&history(0.1), Some(1.0), None);
    assert!(far.contains("2025-01-") && far.contains("damage [%]"));
    assert!(!far.contains(r#"class="reference""#));
    assert!(
        far.contains(r#"dominant-baseline="middle">0</text>"#),
        "the damage axis starts at 0 %"
    );
    let near = damage_chart(&history(0.6), Some(1.0), None);
    assert!(near.contains(r#"class="reference""#) && near.contains("allowed damage"));
    assert!(damage_chart(&[], Some(1.0), None).contains("No data"));
    // the projection: dashed, in the hot spot's colour, to the allowed damage
    // on the end-of-life date, which the axis then reaches
    let projected = damage_chart(
        &history(0.1),
        Some(1.0),
        Some(Projection {
            hot_spot: "lug",
            end_of_life_unix_s: 1_893_456_000.0,
        }),
    );
    assert!(
        projected.contains(r#"stroke-dasharray="6 4""#) && projected.contains("at today&#39;s rate to the end of life")
    );
    assert_eq!(
        projected.matches(&format!(r#"stroke="{}""#, colour(0))).count(),
        2,
        "{projected}"
    );
    assert!(projected.contains(r#"class="reference""#));
    assert!(
        projected.contains(r#"stroke-dasharray="6 4""#) && projected.contains(" L468.00 12.00\""),
        "the projection ends at the allowed damage on the right edge: {projected}"
    );
    // five years: a tick every second 1 January (1-2-5 steps of about a quarter of the span)
    for year in ["2026", "2028", "2030"] {
        assert!(
            projected.contains(&format!(">{year}</text>")),
            "a span of years ticks in years: {year}"
        );
    }
    assert!(!projected.contains(">2027</text>") && !projected.contains("-07-01"));
}
