//! The Rerun recording of `hydrotwin modes --rrd`: each mode shape as one
//! cycle of motion about the equilibrium, one mode after the other on the
//! timeline `time` (mode k, counted from 0, from t = k s to k + 1 s), with
//! an event naming each mode and scalars of the mode's number and
//! frequency.
//!
//! The drawn motion is `u(theta) = u_eq + a Re(x e^{i theta})`,
//! `theta = 2 pi (t - k)`, for the shape `x` (real for an undamped mode, the
//! complex eigenvector of a damped one, whose parts move out of phase). The
//! amplitude `a` makes the largest node translation of the shape
//! [`AMPLITUDE_FRACTION`] of the structure's size (the diagonal of the box
//! around its nodes): mode shapes have no physical amplitude.

use hydrotwin_core::machine::Machine;
use hydrotwin_core::solve::State;
use hydrotwin_core::solve::modes::Mode;
use hydrotwin_core::twin::StructureFrames;

use crate::recording::{EventLevel, RecordedEvent, RecordedSegment, RecordingData, RecordingProperties, ScalarSeries};

/// Frames drawn per cycle of a mode.
pub const FRAMES_PER_MODE: usize = 24;

/// Largest node translation drawn, as a fraction of the structure's size.
pub const AMPLITUDE_FRACTION: f64 = 0.05;

/// The recording of the shapes of `modes` (modes without a shape are drawn
/// at rest) about the equilibrium `state` of `machine`.
pub fn mode_recording(machine: &Machine, state: &State, modes: &[Mode]) -> RecordingData {
    let mut frames = StructureFrames::new(machine);
    let size = structure_size(machine);
    let (mut time_s, mut number, mut frequency, mut events) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (k, mode) in modes.iter().enumerate() {
        let largest = mode.shape.as_ref().map_or(0.0, |shape| {
            machine
                .structural_nodes
                .iter()
                .map(|n| {
                    n.dofs
                        .translation
                        .iter()
                        .map(|id| shape.re[id.0].hypot(shape.im[id.0]).powi(2))
                        .sum::<f64>()
                        .sqrt()
                })
                .fold(0.0, f64::max)
        });
        let amplitude = if largest > 0.0 {
            AMPLITUDE_FRACTION * size / largest
        } else {
            0.0
        };
        events.push(RecordedEvent {
            time_s: k as f64,
            level: EventLevel::Info,
            text: format!(
                "mode {}: {:.6} Hz, damping ratio {:.3e}, {:?} (drawn x{amplitude:.3e})",
                k + 1,
                mode.frequency_hz,
                mode.damping_ratio,
                mode.kind
            ),
        });
        for j in 0..FRAMES_PER_MODE {
            let theta = 2.0 * std::f64::consts::PI * j as f64 / FRAMES_PER_MODE as f64;
            let mut drawn = state.clone();
            if let Some(shape) = &mode.shape {
                let (c, s) = (theta.cos(), theta.sin());
                for (u, (re, im)) in drawn.u.iter_mut().zip(shape.re.iter().zip(&shape.im)) {
                    *u += amplitude * (re * c - im * s);
                }
            }
            frames.push(machine, &drawn);
            time_s.push(k as f64 + j as f64 / FRAMES_PER_MODE as f64);
            number.push((k + 1) as f64);
            frequency.push(mode.frequency_hz);
        }
    }
    RecordingData {
        name: format!("{} modes", machine.description.name),
        properties: RecordingProperties::default().with("machine", machine.description.name.as_str()),
        time_s,
        node_names: frames.node_names.clone(),
        positions_m: frames.positions_m,
        segments: frames
            .segments
            .iter()
            .map(|s| RecordedSegment {
                element: s.element.clone(),
                nodes: s.nodes,
                kind: s.kind.into(),
                stress_pa: None,
            })
            .collect(),
        scalars: vec![
            ScalarSeries {
                path: "modes/mode_number".into(),
                values: number,
            },
            ScalarSeries {
                path: "modes/frequency_hz".into(),
                values: frequency,
            },
        ],
        events,
        layout: Default::default(),
    }
}

/// The diagonal of the box around the structural nodes, m (1 m without nodes
/// or when they coincide).
fn structure_size(machine: &Machine) -> f64 {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for n in &machine.structural_nodes {
        for k in 0..3 {
            lo[k] = lo[k].min(n.position[k]);
            hi[k] = hi[k].max(n.position[k]);
        }
    }
    let d = (0..3).map(|k| (hi[k] - lo[k]).powi(2)).sum::<f64>().sqrt();
    if d.is_finite() && d > 0.0 { d } else { 1.0 }
}
