//! Orifices: the zeroth-order orifice (seed 000 eq. 88-89), fixed, opened
//! by an input, or switched by a limit switch; and the first-order orifice
//! with fluid inertia (eq. 90), whose flow is its own unknown.

use super::super::super::hydraulics::{InertialOrificeSpec, OrificeSpec};
use super::super::context::{BuildContext, boxed};
use super::{Ports, area_mm, law};
use crate::hyd::smooth::OpeningTable;
use crate::hyd::{Fluid, InertialOrifice, Opening, OpeningCurve, Orifice};

/// Area of a switched-off path relative to its full opening (keeps the
/// closed path's pressure-flow relation regular).
const SWITCHED_LEAKAGE: f64 = 1e-6;

impl OrificeSpec {
    pub(super) fn build(&self, ctx: &mut BuildContext, location: &str, ports: &Ports, fluid: &Fluid) {
        let switch = match &self.switch {
            Some(sw) => {
                if self.opening.is_some() {
                    ctx.faults.push(location, "give either opening or switch, not both");
                    return;
                }
                let Some(state) = ctx.switch(location, sw) else { return };
                Some(state)
            }
            None => None,
        };
        let name = self.id.clone();
        let area = area_mm(self.diameter_mm);
        let opening = match (ports.input(), switch) {
            (Some(s), _) => Ok(Opening::Signal {
                signal: s,
                max_area: area,
            }),
            (None, Some(state)) => {
                let y = if self.closed_when_on {
                    vec![1.0, 0.0]
                } else {
                    vec![0.0, 1.0]
                };
                OpeningTable::new(&name, vec![0.0, 1.0], y).map(|t| Opening::Spool {
                    spool: state,
                    curve: OpeningCurve::Table(t),
                    max_area: area,
                    leakage: SWITCHED_LEAKAGE * area,
                })
            }
            (None, None) => Ok(Opening::Fixed(area)),
        };
        let orifice = law(&self.id, fluid, self.discharge_coefficient, self.diameter_mm)
            .and_then(|l| Orifice::new(name, ports.p(0), ports.p(1), l, opening?));
        ctx.add(location, boxed(orifice));
    }
}

impl InertialOrificeSpec {
    pub(super) fn build(&self, ctx: &mut BuildContext, location: &str, ports: &Ports, fluid: &Fluid) {
        let q = InertialOrifice::add_flow_unknown(&mut ctx.model.unknowns, &self.id);
        let length = self.length_mm.unwrap_or(self.diameter_mm) * 1e-3;
        let orifice = InertialOrifice::new(
            self.id.clone(),
            ports.p(0),
            ports.p(1),
            q,
            area_mm(self.diameter_mm),
            length,
            self.discharge_coefficient,
            fluid,
        );
        ctx.add(location, boxed(orifice));
    }
}
