//! The automatic consistent initial state of a machine with hydraulic
//! cylinders (seed 000 ch. 3.2 and 3.3.3, which did the last three stages
//! by hand):
//!
//! 1. statics of the structure alone with every cylinder as an equivalent
//!    rod of the cylinder's hydraulic stiffness `k_h = B (A_A^2 / V_A + A_B^2 / V_B)`
//!    (`EA = k_h L`; seed ch. 3.1.1), the circuit left out;
//! 2. chamber pressures from the rod force `F` (compression positive):
//!    `A_A p_A - A_B p_B = F` with `p_B` the B node's initial pressure
//!    (seed ch. 3.2: `p = F / A`, B side at its low pressure); the seal's
//!    bristles start undeflected (`z = 0`, no friction at rest);
//! 3. hydraulic steady state of the circuit with the valves at their
//!    initial position, the structure and the chamber pressures held;
//! 4. the coupled residual of the whole machine at that state is checked:
//!    its largest scaled entry (see [`super::initial_residual`]) must stay
//!    below [`INITIAL_RESIDUAL_LIMIT`].
//!
//! Without cylinders the initial state is the static equilibrium of the
//! whole machine.

use crate::machine::structure::StructuralElementSpec;
use crate::machine::{Machine, MachineDescription};
use crate::model::Prescribed;
use crate::solve::{SolveError, State};
use crate::units::Unit;

use super::equilibrium::{initial_residual, static_equilibrium};

/// Largest scaled residual accepted at the start: a correction of 1% of an
/// unknown's scale (0.1 bar of pressure, 10 um of displacement).
pub const INITIAL_RESIDUAL_LIMIT: f64 = 1e-2;

/// A consistent initial state.
#[derive(Clone, Debug, PartialEq)]
pub struct InitialState {
    /// The state (rates zero).
    pub state: State,
    /// Newton iterations of all static stages.
    pub newton_iterations: usize,
    /// Largest scaled residual of the whole machine at the state.
    pub residual_norm: f64,
    /// The unknown where it is attained.
    pub worst_unknown: String,
}

/// Why no initial state was found (stage and cause).
#[derive(Clone, Debug, PartialEq)]
pub struct InitialStateError(pub String);

fn stage(name: &str) -> impl Fn(SolveError) -> InitialStateError + '_ {
    move |e| InitialStateError(format!("{name}: {e}"))
}

/// The description of the structure alone, each cylinder an equivalent rod.
fn structure_with_rods(d: &MachineDescription) -> Result<MachineDescription, InitialStateError> {
    let mut s = d.clone();
    s.hydraulics = Default::default();
    s.cylinders.clear();
    s.limit_switches.clear();
    s.sensors.clear();
    s.hot_spots.clear();
    let bulk = d.fluid.as_ref().map_or(0.0, |f| f.bulk_modulus_mpa * 1e6);
    let position = |id: &str| {
        d.structure
            .nodes
            .iter()
            .find(|n| n.id == id)
            .map(|n| nalgebra::Vector3::from(n.position_m))
    };
    for c in &d.cylinders {
        let (Some(a), Some(b)) = (position(&c.cap_node), position(&c.rod_node)) else {
            return Err(InitialStateError(format!("cylinder {}: end node missing", c.id)));
        };
        let area_a = std::f64::consts::PI / 4.0 * (c.piston_diameter_mm * 1e-3).powi(2);
        let area_b = area_a - std::f64::consts::PI / 4.0 * (c.rod_diameter_mm * 1e-3).powi(2);
        let stroke = c.stroke_mm * 1e-3;
        let x = c.reference_stroke_mm.map_or(0.5 * stroke, |s| s * 1e-3);
        let volume_a = Unit::Litre.to_si(c.dead_volume_a_l) + area_a * x;
        let volume_b = Unit::Litre.to_si(c.dead_volume_b_l) + area_b * (stroke - x);
        let k_h = bulk * (area_a * area_a / volume_a + area_b * area_b / volume_b);
        if !(k_h.is_finite() && k_h > 0.0) {
            return Err(InitialStateError(format!(
                "cylinder {}: no positive hydraulic stiffness for the equivalent rod",
                c.id
            )));
        }
        s.structure.elements.push(StructuralElementSpec::Rod {
            id: c.id.clone(),
            nodes: [c.cap_node.clone(), c.rod_node.clone()],
            ea_n: k_h * (b - a).norm(),
            mass_kg: 0.0,
            extension: None,
        });
    }
    Ok(s)
}

/// Stages 1-4 of the module docs.
pub fn initial_state(machine: &Machine) -> Result<InitialState, InitialStateError> {
    let d = &machine.description;
    if d.cylinders.is_empty() {
        let eq = static_equilibrium(machine, 0.0).map_err(stage("static equilibrium"))?;
        let (residual_norm, worst_unknown) = initial_residual(machine, &eq.state).map_err(stage("residual check"))?;
        return Ok(InitialState {
            state: eq.state,
            newton_iterations: eq.report.newton_iterations,
            residual_norm,
            worst_unknown,
        });
    }
    let build = |desc: MachineDescription| {
        let mut m = Machine::build(desc).map_err(|e| InitialStateError(e.to_string()))?;
        m.model.signals = machine.model.signals.clone();
        Ok::<_, InitialStateError>(m)
    };
    // 1. the structure with rods
    let rods = build(structure_with_rods(d)?)?;
    let structure = static_equilibrium(&rods, 0.0).map_err(stage("statics with the cylinders as rods"))?;
    let mut u = machine.initial.u.clone();
    for (full, part) in machine.structural_nodes.iter().zip(&rods.structural_nodes) {
        for (a, b) in full.dofs.ids().iter().zip(part.dofs.ids()) {
            u[a.0] = structure.state.u[b.0];
        }
    }
    // 2. chamber pressures from the rod forces
    let mut held = Vec::new();
    for c in &d.cylinders {
        let rod = rods
            .model
            .element_index(&c.id)
            .ok_or_else(|| InitialStateError(format!("cylinder {}: equivalent rod missing", c.id)))?;
        let s = &structure.state;
        let tension = rods.model.element_outputs(rod, 0.0, &s.u, &s.v, &s.a)[0];
        let area_a = std::f64::consts::PI / 4.0 * (c.piston_diameter_mm * 1e-3).powi(2);
        let area_b = area_a - std::f64::consts::PI / 4.0 * (c.rod_diameter_mm * 1e-3).powi(2);
        let node = |id: &str| machine.pressure_nodes.iter().find(|p| p.id == id);
        let (Some(pa), Some(pb)) = (node(&c.chamber_a), node(&c.chamber_b)) else {
            return Err(InitialStateError(format!("cylinder {}: chamber node missing", c.id)));
        };
        let p_b = u[pb.unknown.0];
        let p_a = (-tension + area_b * p_b) / area_a;
        if !machine.model.is_prescribed(pa.unknown.0) {
            u[pa.unknown.0] = p_a;
        }
        held.extend([pa.unknown, pb.unknown]);
        if let Some(z) = machine.model.unknowns.find(&format!("{}.z", c.id)) {
            u[z.0] = 0.0;
            held.push(z);
        }
    }
    // 3. hydraulic steady state with structure and chambers held
    let mut circuit = build(d.clone())?;
    for n in &machine.structural_nodes {
        held.extend(n.dofs.ids());
    }
    for id in held {
        if !circuit.model.is_prescribed(id.0) {
            circuit
                .model
                .prescribe(id, Prescribed::Constant(u[id.0]))
                .map_err(|e| InitialStateError(e.to_string()))?;
        }
    }
    circuit.initial = State::at_rest(0.0, u);
    let hydraulic = static_equilibrium(&circuit, 0.0).map_err(stage("hydraulic steady state"))?;
    // 4. the coupled check
    let state = hydraulic.state;
    let (residual_norm, worst_unknown) = initial_residual(machine, &state).map_err(stage("residual check"))?;
    if residual_norm > INITIAL_RESIDUAL_LIMIT {
        return Err(InitialStateError(format!(
            "coupled residual check: scaled residual {residual_norm:.3e} at unknown {worst_unknown} exceeds \
             {INITIAL_RESIDUAL_LIMIT:e}"
        )));
    }
    Ok(InitialState {
        state,
        newton_iterations: structure.report.newton_iterations + hydraulic.report.newton_iterations,
        residual_norm,
        worst_unknown,
    })
}
