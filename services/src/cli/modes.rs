//! `hydrotwin modes --machine FILE [--count N] [--method M] [--rrd FILE]`:
//! natural frequencies, damping ratios and mode shapes of the whole coupled
//! system (structure, cylinders and hydraulics) linearised about its static
//! equilibrium, lowest first, each with its kind (oscillatory, decaying,
//! growing, neutral) and a note on what the kinds and damping ratios mean.
//!
//! A conservative structure (no damping, no hydraulics) is solved as the
//! symmetric problem `K phi = omega^2 M phi` (exactly zero damping, equal
//! frequencies for equal stiffnesses); the rest through the balanced state
//! matrix (`hydrotwin_core::solve::modes`). Shapes are printed per node and
//! unknown (`"shape": {"tip": {"ux": ..., "rz": ...}}`), the imaginary part
//! of a damped mode's complex shape beside it (`shape_imag`).

use std::collections::BTreeMap;

use anyhow::Context;
use clap::{Args, ValueEnum};
use hydrotwin_core::model::Model;
use hydrotwin_core::solve::modes::{Method, ModeKind, ModesOptions, linearized_spectrum_with};
use serde_json::{Value, json};

use super::equilibrium::equilibrium;
use super::machine_arg::load_machine;
use super::mode_recording::mode_recording;
use crate::recording::{RecordingOptions, UpAxis, save_rrd};

/// Which eigensolver `modes` uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum MethodArg {
    /// Symmetric `K phi = omega^2 M phi` when the linearisation is
    /// conservative (no damping, second-order unknowns only), the balanced
    /// state matrix otherwise.
    Auto,
    /// The symmetric problem (damping left out; structures only).
    Symmetric,
    /// The balanced state matrix (damping and hydraulics included).
    StateMatrix,
}

impl From<MethodArg> for Method {
    fn from(m: MethodArg) -> Self {
        match m {
            MethodArg::Auto => Method::Auto,
            MethodArg::Symmetric => Method::Symmetric,
            MethodArg::StateMatrix => Method::StateMatrix,
        }
    }
}

/// Arguments of `hydrotwin modes`.
#[derive(Debug, Args)]
pub struct ModesArgs {
    /// Built-in machine name or description file (.json/.toml).
    #[arg(long)]
    pub machine: String,
    /// How many modes to print (lowest first); a large conservative model
    /// computes only these (shift-invert subspace iteration).
    #[arg(long, default_value_t = 10)]
    pub count: usize,
    /// Time of the inputs at which the equilibrium is taken, s.
    #[arg(long, default_value_t = 0.0)]
    pub time: f64,
    /// Eigensolver.
    #[arg(long, value_enum, default_value_t = MethodArg::Auto)]
    pub method: MethodArg,
    /// Also write a Rerun recording (.rrd) of the printed modes: one cycle
    /// of each shape after the other on the timeline (mode k from t = k s),
    /// drawn with its largest node translation at 5 % of the structure's size.
    #[arg(long)]
    pub rrd: Option<String>,
}

/// What the kinds and the damping ratio mean, printed with the modes.
pub const MODES_NOTE: &str = "damping_ratio is -Re(lambda)/|lambda|: 1 for a real decaying eigenvalue, \
0 for an undamped vibration, negative only for a growing mode (kind `growing`: the equilibrium is unstable). \
frequency_hz is the undamped natural frequency |lambda|/2pi, damped_frequency_hz the frequency of the free \
oscillation Im(lambda)/2pi. \
kind `neutral` is an eigenvalue 0 (|lambda| below neutral_below_rad_s, the round-off of this spectrum): \
not a vibration and not an instability but a family of equilibria - a conserved quantity of the states, such as \
the oil trapped in a closed chamber (pressure and piston position both describe it) or the stuck LuGre bristle \
(dz/dt = v at rest), or a direction without stiffness; carried_by names the unknowns it moves; \
its damping_ratio is not defined and printed as null. \
method `symmetric` solved K phi = omega^2 M phi (a conservative structure: damping ratios exactly 0), \
`state_matrix` the balanced first-order system. \
shape gives the mode shape per node and unknown in SI units (m, rad, Pa, ...), scaled so that its largest \
component relative to the unknown's scale equals that scale; shape_imag is the imaginary part of a damped \
mode's complex shape (its phase), absent when the shape is real.";

/// A shape vector grouped by node: `node.unknown` names become
/// `{node: {unknown: value}}`; a name without a dot is `{name: {"value": v}}`.
/// Prescribed unknowns (always 0) are left out.
fn per_node(model: &Model, values: &[f64]) -> Value {
    let mut nodes: BTreeMap<String, BTreeMap<String, f64>> = BTreeMap::new();
    for (i, spec) in model.unknowns.specs().iter().enumerate() {
        if model.is_prescribed(i) {
            continue;
        }
        let (node, unknown) = spec.name.rsplit_once('.').unwrap_or((spec.name.as_str(), "value"));
        nodes
            .entry(node.to_string())
            .or_default()
            .insert(unknown.to_string(), values[i]);
    }
    json!(nodes)
}

/// Runs the command.
pub fn run(args: &ModesArgs) -> anyhow::Result<String> {
    let machine = load_machine(&args.machine)?;
    let (state, _) = equilibrium(&machine, args.time)?;
    let options = ModesOptions {
        count: Some(args.count),
        method: args.method.into(),
        shapes: true,
    };
    let spectrum = linearized_spectrum_with(&machine.model, state.t, &state.u, &state.v, &state.a, &options)
        .with_context(|| format!("modes of machine {}", machine.description.name))?;
    let list: Vec<_> = spectrum
        .modes
        .iter()
        .take(args.count)
        .map(|m| {
            let mut mode = json!({
                "frequency_hz": m.frequency_hz,
                "damped_frequency_hz": m.damped_frequency_hz,
                "damping_ratio": (m.kind != ModeKind::Neutral).then_some(m.damping_ratio),
                "kind": m.kind,
                "oscillatory": m.oscillatory,
            });
            if !m.carried_by.is_empty() {
                mode["carried_by"] = json!(m.carried_by);
            }
            if let Some(shape) = &m.shape {
                mode["shape"] = per_node(&machine.model, &shape.re);
                if shape.im.iter().any(|x| *x != 0.0) {
                    mode["shape_imag"] = per_node(&machine.model, &shape.im);
                }
            }
            mode
        })
        .collect();
    if let Some(path) = &args.rrd {
        let shown: Vec<_> = spectrum.modes.iter().take(args.count).cloned().collect();
        let data = mode_recording(&machine, &state, &shown);
        let options = RecordingOptions {
            up_axis: machine
                .description
                .structure
                .gravity_m_s2
                .map_or(UpAxis::Y, UpAxis::from_gravity),
            ..RecordingOptions::default()
        };
        save_rrd(std::path::Path::new(path), &data, &options).context("--rrd")?;
    }
    Ok(serde_json::to_string_pretty(&json!({
        "machine": machine.description.name,
        "method": spectrum.method,
        "modes": list,
        "neutral_below_rad_s": spectrum.neutral_below_rad_s,
        "rrd": args.rrd,
        "note": MODES_NOTE,
    }))?)
}
