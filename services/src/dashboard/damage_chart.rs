//! Damage over time: the cumulative Palmgren-Miner damage of every hot spot
//! of an asset as a step chart (damage grows at the end of each run and holds
//! in between), in percent. The allowed damage is drawn as a reference line
//! once the worst damage has reached half of it; below that the line would
//! squash the curves against the axis, and the life table states the limit.
//! With a projection, the hot spot that ends first continues as a dashed
//! line in its colour at its present damage rate to the allowed damage on
//! its end-of-life date, and the allowed damage is drawn.

use super::chart_frame::{Axis, TickFormat};
use super::line_chart::{ChartSeries, LineChart, LineStyle, ReferenceLine, Shape};
use hydrotwin_core::fatigue::CivilDate;

use super::view_model::{DamageHistory, HotSpotLife};

/// Projections further out than this many years are not drawn: they would
/// squash the history into the left edge (the life table gives the date).
pub const LONGEST_PROJECTION_YEARS: f64 = 50.0;

/// The projection of the hot spot with the least remaining life, when its
/// end-of-life date (`YYYY-MM-DD`) is known and within
/// [`LONGEST_PROJECTION_YEARS`] of its last damage point.
pub fn worst_projection<'a>(lives: &'a [HotSpotLife], histories: &[DamageHistory]) -> Option<Projection<'a>> {
    let worst = lives
        .iter()
        .filter(|l| l.end_of_life.is_some() && l.remaining_hours.is_some())
        .min_by(|a, b| {
            a.remaining_hours
                .partial_cmp(&b.remaining_hours)
                .unwrap_or(std::cmp::Ordering::Equal)
        })?;
    let end = CivilDate::parse(worst.end_of_life.as_deref()?)?.days_since_epoch() as f64 * 86_400.0;
    let last = histories
        .iter()
        .find(|h| h.hot_spot == worst.name)?
        .points
        .last()?
        .time_unix_s;
    (end - last <= LONGEST_PROJECTION_YEARS * 365.25 * 86_400.0).then_some(Projection {
        hot_spot: &worst.name,
        end_of_life_unix_s: end,
    })
}

/// Where a hot spot's damage reaches the allowed damage at its present rate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Projection<'a> {
    pub hot_spot: &'a str,
    /// The end-of-life date, Unix s.
    pub end_of_life_unix_s: f64,
}

/// The step chart of the damage histories, dates on the x axis, with an
/// optional projection to the end of life.
pub fn damage_chart(
    histories: &[DamageHistory],
    allowed_damage: Option<f64>,
    projection: Option<Projection>,
) -> String {
    let percent: Vec<(Vec<f64>, Vec<f64>)> = histories
        .iter()
        .map(|h| {
            let x = h.points.iter().map(|p| p.time_unix_s).collect();
            let y = h.points.iter().map(|p| p.damage * 100.0).collect();
            (x, y)
        })
        .collect();
    // the projection: from the hot spot's last point to the allowed damage
    let projected: Option<(usize, [f64; 2], [f64; 2], String)> =
        projection.zip(allowed_damage).and_then(|(p, allowed)| {
            let k = histories.iter().position(|h| h.hot_spot == p.hot_spot)?;
            let last = histories[k].points.last()?;
            (p.end_of_life_unix_s > last.time_unix_s && allowed.is_finite()).then(|| {
                (
                    k,
                    [last.time_unix_s, p.end_of_life_unix_s],
                    [last.damage * 100.0, allowed * 100.0],
                    format!("{}: at today's rate to the end of life", p.hot_spot),
                )
            })
        });
    let mut series: Vec<ChartSeries> = histories
        .iter()
        .zip(&percent)
        .map(|(h, (x, y))| ChartSeries {
            name: &h.hot_spot,
            x,
            y,
            band: None,
            style: LineStyle::Solid,
            shape: Shape::Step,
            colour: None,
        })
        .collect();
    if let Some((k, x, y, name)) = &projected {
        series.push(ChartSeries {
            name,
            x,
            y,
            band: None,
            style: LineStyle::Dashed,
            shape: Shape::Linear,
            colour: Some(*k),
        });
    }
    let worst = histories
        .iter()
        .flat_map(|h| h.points.iter().map(|p| p.damage))
        .filter(|d| d.is_finite())
        .fold(0.0, f64::max);
    let references = allowed_damage
        .filter(|d| d.is_finite() && *d > 0.0 && (worst >= 0.5 * d || projected.is_some()))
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
