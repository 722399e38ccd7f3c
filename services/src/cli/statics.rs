//! `hydrotwin statics --machine FILE`: the static equilibrium as JSON —
//! position and rotation vector of every node, the outputs (stress
//! resultants, forces, flows) of every element, every pressure.
//!
//! Rotation vectors are printed reduced to `|psi| <= pi`
//! (`hydrotwin_core::math::so3::rescale`: `Psi (psi - 2 pi k) / psi`, the
//! same rotation), as docs/structure.md says: the solver may hold a node's
//! total rotation vector beyond pi at an equilibrium reached by load steps.

use clap::Args;
use hydrotwin_core::math::so3::rescale;
use serde_json::{Map, Value, json};

use super::equilibrium::equilibrium;
use super::machine_arg::load_machine;

/// Arguments of `hydrotwin statics`.
#[derive(Debug, Args)]
pub struct StaticsArgs {
    /// Built-in machine name or description file (.json/.toml).
    #[arg(long)]
    pub machine: String,
    /// Time of the inputs at which to solve (loads that follow inputs are
    /// stepped through their breakpoints up to it), s.
    #[arg(long, default_value_t = 0.0)]
    pub time: f64,
}

/// Runs the command.
pub fn run(args: &StaticsArgs) -> anyhow::Result<String> {
    let machine = load_machine(&args.machine)?;
    let (state, newton_iterations) = equilibrium(&machine, args.time)?;
    let nodes: Vec<Value> = machine
        .structural_nodes
        .iter()
        .map(|n| {
            let d: Vec<f64> = n.dofs.translation.iter().map(|id| state.u[id.0]).collect();
            let [a, b, c] = n.dofs.rotation.map(|id| state.u[id.0]);
            let psi = nalgebra::Vector3::new(a, b, c);
            let r: Vec<f64> = rescale(&psi).unwrap_or(psi).iter().copied().collect();
            json!({
                "id": n.id,
                "position_m": [n.position.x + d[0], n.position.y + d[1], n.position.z + d[2]],
                "displacement_m": d,
                "rotation_vector_rad": r,
            })
        })
        .collect();
    let mut elements = Vec::new();
    for (e, el) in machine.model.elements().iter().enumerate() {
        let specs = el.output_specs();
        if specs.is_empty() {
            continue;
        }
        let values = machine.model.element_outputs(e, state.t, &state.u, &state.v, &state.a);
        let mut outputs = Map::new();
        for (s, v) in specs.iter().zip(values) {
            outputs.insert(s.name.clone(), json!({ "value": v, "unit": s.unit }));
        }
        elements.push(json!({ "id": el.name(), "outputs": outputs }));
    }
    let pressures: Map<String, Value> = machine
        .pressure_nodes
        .iter()
        .map(|p| (p.id.clone(), json!(state.u[p.unknown.0] / 1e5)))
        .collect();
    let out = json!({
        "machine": machine.description.name,
        "time_s": args.time,
        "nodes": nodes,
        "elements": elements,
        "pressures_bar": pressures,
        "newton_iterations": newton_iterations,
    });
    Ok(serde_json::to_string_pretty(&out)?)
}
