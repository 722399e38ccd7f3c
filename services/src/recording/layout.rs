//! Which series the viewer shows together: the chamber pressures of each
//! cylinder, and the valve commands and spool positions. Found from the
//! machine description and kept as entity paths, so the blueprint (see
//! `blueprint.rs`) names series the recording really holds.

use hydrotwin_core::machine::MachineDescription;
use hydrotwin_core::machine::hydraulics::ComponentSpec;

use super::data::RecordingData;
use super::entity_paths;

/// Series plotted together under one name.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SeriesGroup {
    /// What the group is (`lift-cylinder`).
    pub name: String,
    /// Entity paths of its series (`pressures/p_chamber-a_bar`).
    pub paths: Vec<String>,
}

/// The groups of a recording's layout; empty groups fall back to whole
/// folders (every pressure, every signal).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RecordingLayout {
    /// Per hydraulic cylinder, in the machine's order: its A and B chamber pressures.
    pub cylinder_pressures: Vec<SeriesGroup>,
    /// Per directional valve: its command (with a delay) and spool position.
    pub valve_signals: Vec<SeriesGroup>,
}

impl RecordingLayout {
    /// The layout of `data`, a run of the machine `description`: only
    /// series the recording holds are named.
    pub fn of_machine(description: &MachineDescription, data: &RecordingData) -> Self {
        let held = |path: &String| data.scalars.iter().any(|s| &s.path == path);
        let group = |name: &str, names: Vec<String>| {
            let paths: Vec<String> = names
                .iter()
                .map(|n| entity_paths::scalar(n, &data.node_names))
                .filter(held)
                .collect();
            (!paths.is_empty()).then(|| SeriesGroup {
                name: name.to_string(),
                paths,
            })
        };
        let cylinder_pressures = description
            .cylinders
            .iter()
            .filter_map(|c| {
                group(
                    &c.id,
                    vec![format!("p_{}_bar", c.chamber_a), format!("p_{}_bar", c.chamber_b)],
                )
            })
            .collect();
        let valve_signals = description
            .hydraulics
            .components
            .iter()
            .filter_map(|c| match c {
                ComponentSpec::DirectionalValve(v) => group(
                    &v.id,
                    vec![format!("{}_command_frac", v.id), format!("{}_spool_frac", v.id)],
                ),
                _ => None,
            })
            .collect();
        Self {
            cylinder_pressures,
            valve_signals,
        }
    }
}

#[cfg(test)]
mod tests {
    use hydrotwin_core::machine::builtin;

    use super::*;
    use crate::recording::ScalarSeries;

    /// A recording of every quantity the built machine reports (one value each).
    fn recording_of(name: &str) -> (MachineDescription, RecordingData) {
        let machine = builtin::find(name).unwrap().build().unwrap();
        let node_names: Vec<String> = machine.structural_nodes.iter().map(|n| n.id.clone()).collect();
        let data = RecordingData {
            scalars: machine
                .quantities
                .iter()
                .map(|q| ScalarSeries {
                    path: entity_paths::scalar(&q.name, &node_names),
                    values: vec![0.0],
                })
                .collect(),
            node_names,
            ..RecordingData::default()
        };
        (machine.description, data)
    }

    /// The hooklift (seed 001) has two cylinders on their own chamber nodes
    /// and one directional valve with spool dynamics and no delay: a group
    /// per cylinder with its cap and rod chambers, and the valve's spool.
    #[test]
    fn hooklift_cylinders_get_their_own_chamber_pressures() {
        let (description, data) = recording_of("hooklift");
        let layout = RecordingLayout::of_machine(&description, &data);
        assert_eq!(
            layout.cylinder_pressures,
            [
                SeriesGroup {
                    name: "cylinder-l".into(),
                    paths: vec!["pressures/p_cap-l_bar".into(), "pressures/p_rod-l_bar".into()],
                },
                SeriesGroup {
                    name: "cylinder-r".into(),
                    paths: vec!["pressures/p_cap-r_bar".into(), "pressures/p_rod-r_bar".into()],
                },
            ]
        );
        assert_eq!(
            layout.valve_signals,
            [SeriesGroup {
                name: "main-valve".into(),
                paths: vec!["signals/main-valve_spool_frac".into()],
            }]
        );
    }

    /// A rod variant of cmm-lift has no hydraulic cylinder: no cylinder
    /// group (the blueprint then plots every pressure together).
    #[test]
    fn a_machine_without_cylinders_has_no_cylinder_groups() {
        let (description, data) = recording_of("cmm-lift-rod-linear");
        let layout = RecordingLayout::of_machine(&description, &data);
        assert!(layout.cylinder_pressures.is_empty(), "{layout:?}");
        assert_eq!(layout.valve_signals.len(), 1, "{layout:?}");
    }
}
