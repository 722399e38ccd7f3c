//! The viewer layout sent with every recording (a Rerun blueprint, made
//! the default and active for it), so that a recording opens on a layout
//! made for a hydraulic machine instead of the viewer's automatic one:
//!
//! ```text
//! +---------------------------+----------------------------------------+
//! |                           | <cylinder> chamber pressures (one plot  |
//! |                           |   per cylinder, side by side)          |
//! |   Structure (3D, 3/5 of   +----------------------------------------+
//! |   the width)              | Hot-spot stress (every hot spot)       |
//! |                           +----------------------------------------+
//! |                           | Valve commands (spools) | over Events  |
//! |                           +----------------------------------------+
//! |                           | Other series: one tab per folder       |
//! +---------------------------+----------------------------------------+
//! ```
//!
//! Automatic views and layout are off, so the viewer adds no plots of its
//! own; every series is still shown, in the tabs of its folder. All views
//! share the timeline `time`, so the valve commands and the events log
//! scroll together with the 3D view and the plots.

use std::collections::BTreeSet;

use rerun::blueprint::{
    Blueprint, ContainerLike, Grid, Horizontal, Spatial3DView, Tabs, TextLogView, TimeSeriesView, Vertical,
};

use super::data::RecordingData;
use super::entity_paths;
use super::layout::{RecordingLayout, SeriesGroup};

/// Names of the views and containers (the Python test reads them back).
pub mod names {
    /// The 3D view of the structure.
    pub const STRUCTURE: &str = "Structure";
    /// The container of the cylinders' pressure plots.
    pub const CYLINDER_PRESSURES: &str = "Cylinder pressures";
    /// The plot of every pressure, when the machine has no cylinders.
    pub const PRESSURES: &str = "Pressures";
    /// The plot of every hot-spot stress.
    pub const HOT_SPOT_STRESS: &str = "Hot-spot stress";
    /// The container of the valve commands over the events.
    pub const VALVES_AND_EVENTS: &str = "Valves and events";
    /// The plot of the valve commands and spool positions.
    pub const VALVE_COMMANDS: &str = "Valve commands";
    /// The text log of the input events.
    pub const EVENTS: &str = "Events";
    /// The tabs of every folder of series.
    pub const OTHER_SERIES: &str = "Other series";

    /// The pressure plot of one cylinder.
    pub fn cylinder_pressures(cylinder: &str) -> String {
        format!("{cylinder} chamber pressures")
    }
}

/// Share of the window's width the 3D view takes.
const STRUCTURE_SHARE: f32 = 3.0;
/// Share of the plots' column.
const PLOTS_SHARE: f32 = 2.0;

/// An entity path as a view's content query.
fn query(path: &str) -> String {
    format!("/{}", path.trim_start_matches('/'))
}

/// Every series under `folder/`.
fn folder_query(folder: &str) -> String {
    format!("/{folder}/**")
}

fn plot(name: &str, contents: Vec<String>) -> ContainerLike {
    TimeSeriesView::new(name).with_contents(contents).into()
}

fn group_plot(group: &SeriesGroup, name: String) -> ContainerLike {
    plot(&name, group.paths.iter().map(|p| query(p)).collect())
}

/// The folders (`pressures`, `flows`, ...) the recording's series are in.
fn folders(data: &RecordingData) -> BTreeSet<&str> {
    data.scalars
        .iter()
        .filter_map(|s| s.path.split_once('/').map(|(folder, _)| folder))
        .collect()
}

/// One plot per cylinder, side by side; every pressure in one plot when
/// the machine has no cylinder (or no pressures at all: none).
fn pressures(data: &RecordingData, layout: &RecordingLayout) -> Option<ContainerLike> {
    match layout.cylinder_pressures.as_slice() {
        [] => folders(data)
            .contains("pressures")
            .then(|| plot(names::PRESSURES, vec![folder_query("pressures")])),
        [one] => Some(group_plot(one, names::cylinder_pressures(&one.name))),
        many => Some(
            Grid::new(many.iter().map(|g| group_plot(g, names::cylinder_pressures(&g.name))))
                .with_name(names::CYLINDER_PRESSURES)
                .into(),
        ),
    }
}

/// The valve commands over the events log.
fn valves_and_events(data: &RecordingData, layout: &RecordingLayout) -> Option<ContainerLike> {
    let commands: Vec<String> = if layout.valve_signals.is_empty() {
        folders(data)
            .contains("signals")
            .then(|| folder_query("signals"))
            .into_iter()
            .collect()
    } else {
        layout
            .valve_signals
            .iter()
            .flat_map(|g| g.paths.iter().map(|p| query(p)))
            .collect()
    };
    let mut contents = Vec::new();
    if !commands.is_empty() {
        contents.push(plot(names::VALVE_COMMANDS, commands));
    }
    if !data.events.is_empty() {
        contents.push(
            TextLogView::new(names::EVENTS)
                .with_origin(query(entity_paths::EVENTS))
                .into(),
        );
    }
    (!contents.is_empty()).then(|| Vertical::new(contents).with_name(names::VALVES_AND_EVENTS).into())
}

/// One tab per folder of series, every series of the folder in it.
fn other_series(data: &RecordingData) -> Option<ContainerLike> {
    let tabs: Vec<ContainerLike> = folders(data)
        .into_iter()
        .map(|folder| plot(folder, vec![folder_query(folder)]))
        .collect();
    (!tabs.is_empty()).then(|| Tabs::new(tabs).with_name(names::OTHER_SERIES).into())
}

/// The blueprint of a recording of `data` laid out by `layout`.
pub fn blueprint(data: &RecordingData, layout: &RecordingLayout) -> Blueprint {
    let stress = folders(data)
        .contains("stress")
        .then(|| plot(names::HOT_SPOT_STRESS, vec![folder_query("stress")]));
    let column: Vec<ContainerLike> = [
        pressures(data, layout),
        stress,
        valves_and_events(data, layout),
        other_series(data),
    ]
    .into_iter()
    .flatten()
    .collect();
    let plots: ContainerLike = Vertical::new(column).into();
    let root: ContainerLike = if data.positions_m.is_empty() {
        plots
    } else {
        let structure = Spatial3DView::new(names::STRUCTURE).with_origin(query(entity_paths::STRUCTURE));
        Horizontal::new([structure.into(), plots])
            .with_column_shares([STRUCTURE_SHARE, PLOTS_SHARE])
            .into()
    };
    Blueprint::new(root).with_auto_views(false).with_auto_layout(false)
}
