//! Reusable reference circuits.
//!
//! [`fig17_circuit`] builds the hydraulic circuit of seed 000 Figure 17
//! with the parameters of its Table 1: a constant-flow pump (14.1 l/min)
//! into volume V1 with the pressure relief valve (150 bar at full pump
//! flow), transmission line 1 (PQ) to the P port of the 4/3 valve, line 3
//! (Q) from port A through orifice 7 to the cylinder's A side, line 2 (Q)
//! from the cylinder's B side through orifice 6 to port B, and line 4
//! (PQ) from port T to the tank. Orifices 6 and 7 at the Q-model line ends
//! are first-order orifices (eq. 90, length one diameter), as in the thesis'
//! Q-model elements (eq. 92): a zeroth-order law at a zero-volume junction
//! with near-zero flow makes Newton flip between `+dp` and `-dp` on the
//! square-root branch. The 4/3 valve's P-A and B-T paths have the
//! areas of orifices 3 and 5 (radius 1 mm); the valve opens at 0.05 s over
//! 0.1 s and closes at 2 s over 0.1 s. Every line is 2 m x 4 mm. Fixed
//! volumes stand in for the cylinder chambers.
//!
//! ```text
//!  tank -> pump -> [V1] --line 1--> P  .-- 4/3 --.  A --line 3--> (or. 7) -> [V_A]
//!                   |                  |         |
//!                  PRV -> tank     tank <--line 4-- T   B <--line 2-- (or. 6) <- [V_B]
//! ```

use crate::model::{Field, Interpolation, Model, Order, Prescribed, Signal, UnknownId};

use super::directional_valve::{Centre, DirectionalValve, DirectionalValveParams, PortOpenings};
use super::error::HydError;
use super::fluid::Fluid;
use super::line::{EndKind, LineEnd, LineParams, TransmissionLine};
use super::orifice::{CD_SHARP, InertialOrifice, OrificeLaw, RE_TRANSITION};
use super::pump::{Pump, PumpFlow};
use super::relief_valve::{ReliefValve, ReliefValveParams};
use super::spool::SpoolResponse;
use super::volume::FixedVolume;

/// Litres per minute in m^3/s.
pub const LPM: f64 = 1e-3 / 60.0;

/// Parameters of the Figure 17 circuit; [`Fig17Params::default`] is Table 1.
#[derive(Clone, Debug, PartialEq)]
pub struct Fig17Params {
    /// Fluid (Table 1: 780 kg/m^3, 1.1 GPa, 1.6e-4 m^2/s).
    pub fluid: Fluid,
    /// Pump flow, m^3/s (14.1 l/min).
    pub pump_flow: f64,
    /// Inlet pressure of the relief valve at full pump flow, Pa (150 bar).
    pub relief_pressure: f64,
    /// Line length, m (2 m each).
    pub line_length: f64,
    /// Line inner diameter, m (4 mm each).
    pub line_diameter: f64,
    /// Modes per line.
    pub line_modes: usize,
    /// Radius of the valve's P-A / P-B path (orifice 3), m (1 mm).
    pub valve_radius_pa: f64,
    /// Radius of the valve's B-T / A-T path (orifice 5), m (1 mm).
    pub valve_radius_bt: f64,
    /// Radius of orifice 7 (line 3 to the A side), m (3.5 mm).
    pub radius_7: f64,
    /// Radius of orifice 6 (B side to line 2), m (3.5 mm).
    pub radius_6: f64,
    /// Valve opening: start, duration; closing: start, duration, s.
    pub valve_timing: [f64; 4],
    /// Volume V1 at the pump, m^3.
    pub volume_pump: f64,
    /// Fixed volume in place of the cylinder's A side, m^3.
    pub volume_a: f64,
    /// Fixed volume in place of the cylinder's B side, m^3.
    pub volume_b: f64,
}

impl Default for Fig17Params {
    fn default() -> Self {
        Self {
            fluid: Fluid::seed000_table1(),
            pump_flow: 14.1 * LPM,
            relief_pressure: 150e5,
            line_length: 2.0,
            line_diameter: 4e-3,
            line_modes: 4,
            valve_radius_pa: 1e-3,
            valve_radius_bt: 1e-3,
            radius_7: 3.5e-3,
            radius_6: 3.5e-3,
            valve_timing: [0.05, 0.1, 2.0, 0.1],
            volume_pump: 2e-4,
            volume_a: 2.4e-3,
            volume_b: 1.5e-3,
        }
    }
}

/// The built circuit: the model and its named pressure nodes.
#[derive(Debug)]
pub struct Fig17Circuit {
    /// The model (tank prescribed at 0).
    pub model: Model,
    /// Tank.
    pub tank: UnknownId,
    /// Volume V1 at the pump (system pressure).
    pub pump: UnknownId,
    /// Valve ports P, T, A, B.
    pub ports: [UnknownId; 4],
    /// Ends of lines 3 and 2 at the cylinder orifices.
    pub line_ends: [UnknownId; 2],
    /// The A and B volumes.
    pub chambers: [UnknownId; 2],
    /// Relief valve spool position.
    pub prv_spool: UnknownId,
    /// Directional valve spool position.
    pub valve_spool: UnknownId,
    /// Relief valve parameters (with the cracking pressure chosen for
    /// [`Fig17Params::relief_pressure`]).
    pub relief: ReliefValveParams,
}

/// Relief valve data (not in Table 1; a 10 mm spool with one 6 mm port of
/// seed 000 Figure 11): mass 0.05 kg, spring 2e5 N/m, damping 140 N s/m.
pub fn fig17_relief_valve(fluid: &Fluid, p_full: f64, q_full: f64) -> Result<ReliefValveParams, HydError> {
    let spool_area = std::f64::consts::PI * 0.25 * 0.01f64.powi(2);
    let port = 6e-3;
    let mut p = ReliefValveParams {
        mass: 0.05,
        damping: 140.0,
        spring: 2e5,
        area_inlet: spool_area,
        area_outlet: spool_area,
        opening_pressure: 0.0,
        full_stroke: port,
        max_area: std::f64::consts::PI * 0.25 * port * port,
        leakage: 1e-12,
        law: OrificeLaw::new("relief valve prv", fluid, CD_SHARP, port, RE_TRANSITION)?,
    };
    p.opening_pressure = p.opening_pressure_for(p_full, q_full);
    Ok(p)
}

/// Builds the Figure 17 circuit.
pub fn fig17_circuit(p: &Fig17Params) -> Result<Fig17Circuit, HydError> {
    let mut m = Model::new();
    let fluid = p.fluid;
    let model_err = |e: crate::model::ModelError| HydError::InvalidTable {
        component: "fig17 circuit".into(),
        field: "model",
        reason: e.to_string(),
    };
    let node = |m: &mut Model, name: &str, order: Order| m.unknowns.add(name, order, Field::Pressure, 1e6);
    let tank = node(&mut m, "p_tank", Order::First);
    let pump = node(&mut m, "p_pump", Order::First);
    let port_p = node(&mut m, "p_port_p", Order::Algebraic);
    let port_t = node(&mut m, "p_port_t", Order::Algebraic);
    let port_a = node(&mut m, "p_port_a", Order::Algebraic);
    let port_b = node(&mut m, "p_port_b", Order::Algebraic);
    let end_a = node(&mut m, "p_line3_end", Order::Algebraic);
    let end_b = node(&mut m, "p_line2_end", Order::Algebraic);
    let cyl_a = node(&mut m, "p_chamber_a", Order::First);
    let cyl_b = node(&mut m, "p_chamber_b", Order::First);
    let prv_x = m.unknowns.add("prv.x", Order::First, Field::Spool, 1e-3);
    let prv_v = m.unknowns.add("prv.v", Order::First, Field::Spool, 1e-1);
    let dv_x = m.unknowns.add("valve.x", Order::First, Field::Spool, 1.0);
    let dv_v = m.unknowns.add("valve.v", Order::First, Field::Spool, 10.0);
    let q7 = m.unknowns.add("orifice-7.q", Order::First, Field::Flow, 1e-4);
    let q6 = m.unknowns.add("orifice-6.q", Order::First, Field::Flow, 1e-4);

    let [t_open, d_open, t_close, d_close] = p.valve_timing;
    let command = Signal::table(
        vec![t_open, t_open + d_open, t_close, t_close + d_close],
        vec![0.0, 1.0, 1.0, 0.0],
        Interpolation::Linear,
    )
    .map_err(|e| HydError::InvalidTable {
        component: "fig17 circuit".into(),
        field: "valve_timing",
        reason: e.to_string(),
    })?;
    let sig = m.signals.add("valve_command", command);
    m.prescribe(tank, Prescribed::Constant(0.0)).map_err(model_err)?;

    let relief = fig17_relief_valve(&fluid, p.relief_pressure, p.pump_flow)?;
    let line = LineParams {
        length: p.line_length,
        radius: 0.5 * p.line_diameter,
        modes: p.line_modes,
        window: true,
        reference_pressure: 0.0,
    };
    let vol = |n: UnknownId| LineEnd {
        node: n,
        kind: EndKind::Volume,
    };
    let orf = |n: UnknownId| LineEnd {
        node: n,
        kind: EndKind::Orifice,
    };
    let area = |r: f64| std::f64::consts::PI * r * r;
    let valve = DirectionalValveParams {
        law: OrificeLaw::new(
            "directional valve",
            &fluid,
            CD_SHARP,
            2.0 * p.valve_radius_pa,
            RE_TRANSITION,
        )?,
        areas: [
            area(p.valve_radius_pa),
            area(p.valve_radius_bt),
            area(p.valve_radius_pa),
            area(p.valve_radius_bt),
        ],
        leakage: 1e-10,
        openings: PortOpenings::Geometry {
            overlap: 0.0,
            fillet: 0.1,
        },
        centre: Centre::Closed,
        spool: SpoolResponse {
            omega: 300.0,
            zeta: 0.8,
            delay: 0.0,
            min: -1.0,
            max: 1.0,
        },
    };

    let mut elements: Vec<Box<dyn crate::model::Element>> = vec![
        Box::new(Pump::new(
            "pump",
            tank,
            pump,
            PumpFlow::Constant(p.pump_flow),
            0.0,
            None,
        )?),
        Box::new(FixedVolume::new("v1", pump, p.volume_pump, fluid)?),
        Box::new(ReliefValve::new("prv", pump, tank, prv_x, prv_v, relief)?),
        Box::new(DirectionalValve::new(
            "valve",
            [port_p, port_t, port_a, port_b],
            [dv_x, dv_v],
            sig,
            valve,
        )?),
        Box::new(InertialOrifice::new(
            "orifice-7",
            end_a,
            cyl_a,
            q7,
            area(p.radius_7),
            2.0 * p.radius_7,
            CD_SHARP,
            &fluid,
        )?),
        Box::new(InertialOrifice::new(
            "orifice-6",
            cyl_b,
            end_b,
            q6,
            area(p.radius_6),
            2.0 * p.radius_6,
            CD_SHARP,
            &fluid,
        )?),
        Box::new(FixedVolume::new("chamber-a", cyl_a, p.volume_a, fluid)?),
        Box::new(FixedVolume::new("chamber-b", cyl_b, p.volume_b, fluid)?),
    ];
    elements.push(Box::new(TransmissionLine::new(
        "line-1",
        &mut m.unknowns,
        line,
        &fluid,
        vol(pump),
        orf(port_p),
    )?));
    elements.push(Box::new(TransmissionLine::new(
        "line-3",
        &mut m.unknowns,
        line,
        &fluid,
        orf(port_a),
        orf(end_a),
    )?));
    elements.push(Box::new(TransmissionLine::new(
        "line-2",
        &mut m.unknowns,
        line,
        &fluid,
        orf(end_b),
        orf(port_b),
    )?));
    elements.push(Box::new(TransmissionLine::new(
        "line-4",
        &mut m.unknowns,
        line,
        &fluid,
        orf(port_t),
        vol(tank),
    )?));
    for e in elements {
        m.add_element(e).map_err(model_err)?;
    }
    Ok(Fig17Circuit {
        model: m,
        tank,
        pump,
        ports: [port_p, port_t, port_a, port_b],
        line_ends: [end_a, end_b],
        chambers: [cyl_a, cyl_b],
        prv_spool: prv_x,
        valve_spool: dv_x,
        relief,
    })
}

impl Fig17Circuit {
    /// A starting guess for the static solve at t = 0 (valve closed): the
    /// relief valve's steady state at full pump flow on the pressure side,
    /// half of it on the cylinder side, the tank side at zero.
    pub fn initial_guess(&self, p: &Fig17Params) -> Vec<f64> {
        let mut u = vec![0.0; self.model.len()];
        let ps = self.relief.steady_inlet_pressure(p.pump_flow);
        for id in [self.pump, self.ports[0]] {
            u[id.0] = ps;
        }
        for id in [
            self.ports[2],
            self.line_ends[0],
            self.chambers[0],
            self.ports[3],
            self.line_ends[1],
            self.chambers[1],
        ] {
            u[id.0] = 0.5 * ps;
        }
        let x = (ps * self.relief.area_inlet) / self.relief.spring;
        u[self.prv_spool.0] = x;
        // line states: pressure modes at their end pressures are found by Newton
        u
    }
}
