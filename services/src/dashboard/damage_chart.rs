//! Damage over time: the cumulative Palmgren-Miner damage of every hot spot
//! of an asset as a step chart (damage grows at the end of each run and holds
//! in between), in percent. The allowed damage is drawn as a reference line
//! once the worst damage has reached half of it; below that the line would
//! squash the curves against the axis, and the life table states the limit.

use super::chart_frame::{Axis, TickFormat};
use super::line_chart::{ChartSeries, LineChart, LineStyle, ReferenceLine, Shape};
use super::view_model::DamageHistory;

/// The step chart of the damage histories, dates on the x axis.
pub fn damage_chart(histories: &[DamageHistory], allowed_damage: Option<f64>) -> String {
    let percent: Vec<(Vec<f64>, Vec<f64>)> = histories
        .iter()
        .map(|h| {
            let x = h.points.iter().map(|p| p.time_unix_s).collect();
            let y = h.points.iter().map(|p| p.damage * 100.0).collect();
            (x, y)
        })
        .collect();
    let series = histories
        .iter()
        .zip(&percent)
        .map(|(h, (x, y))| ChartSeries {
            name: &h.hot_spot,
            x,
            y,
            band: None,
            style: LineStyle::Solid,
            shape: Shape::Step,
        })
        .collect();
    let worst = histories
        .iter()
        .flat_map(|h| h.points.iter().map(|p| p.damage))
        .filter(|d| d.is_finite())
        .fold(0.0, f64::max);
    let references = allowed_damage
        .filter(|d| d.is_finite() && *d > 0.0 && worst >= 0.5 * d)
        .map(|d| ReferenceLine {
            name: "allowed damage",
            y: d * 100.0,
        })
        .into_iter()
        .collect();
    LineChart {
        title: "Damage over time",
        x_axis: Axis {
            label: "date",
            unit: "UTC",
            ticks: TickFormat::Date,
        },
        y_axis: Axis {
            label: "damage",
            unit: "%",
            ticks: TickFormat::Number,
        },
        series,
        references,
        y_from_zero: true,
    }
    .render()
}
