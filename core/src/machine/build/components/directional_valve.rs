//! 4/3 directional valve (seed 000 ch. 2.5.4, seed 003): port openings from
//! the spool edges (overlap, fillet) or from tables, closed or open centre,
//! second-order spool response to the command; with a Padé delay order the
//! proportional valve of seed 003, whose delay states are unknowns too.

use super::super::super::hydraulics::{DirectionalValveSpec, OpeningTablesSpec};
use super::super::context::{BuildContext, boxed};
use super::{Ports, area_mm, law};
use crate::hyd::smooth::OpeningTable;
use crate::hyd::{
    Centre, CommandDelay, DirectionalValve, DirectionalValveParams, Fluid, HydError, PortOpenings, ProportionalValve,
    SpoolResponse,
};

/// Relative spool travel over which an open centre closes.
const OPEN_CENTRE_TRAVEL: f64 = 0.2;

impl DirectionalValveSpec {
    pub(super) fn build(&self, ctx: &mut BuildContext, location: &str, ports: &Ports, fluid: &Fluid) {
        let name = self.id.clone();
        let spool = DirectionalValve::add_spool_unknowns(&mut ctx.model.unknowns, &name);
        let delay_states =
            ProportionalValve::add_delay_unknowns(&mut ctx.model.unknowns, &name, self.spool.pade_order.unwrap_or(0));
        let openings = match &self.opening_tables {
            None => Ok(PortOpenings::Geometry {
                overlap: self.overlap,
                fillet: self.fillet,
            }),
            Some(t) => opening_tables(&name, t),
        };
        let centre = match self.open_centre_diameter_mm {
            Some(d) => Centre::Open {
                area: area_mm(d),
                travel: OPEN_CENTRE_TRAVEL,
            },
            None => Centre::Closed,
        };
        let s = &self.spool;
        let response = SpoolResponse {
            omega: 2.0 * std::f64::consts::PI * s.natural_frequency_hz,
            zeta: s.damping_ratio,
            delay: s.delay_ms * 1e-3,
            min: s.min,
            max: s.max,
        };
        let d_law = self.path_diameters_mm.iter().copied().fold(0.0, f64::max);
        let command = ports.input().expect("a directional valve has a command input");
        let valve = openings.and_then(|openings| {
            let params = DirectionalValveParams {
                law: law(&self.id, fluid, self.discharge_coefficient, d_law)?,
                areas: self.path_diameters_mm.map(area_mm),
                leakage: area_mm(self.leakage_diameter_mm),
                openings,
                centre,
                spool: response,
            };
            let p = [ports.p(0), ports.p(1), ports.p(2), ports.p(3)];
            match s.pade_order {
                None => boxed(DirectionalValve::new(name, p, spool, command, params)),
                Some(order) => boxed(ProportionalValve::new(
                    name.clone(),
                    p,
                    spool,
                    &delay_states,
                    command,
                    params,
                    CommandDelay::Pade(order),
                )),
            }
        });
        ctx.add(location, valve);
    }
}

/// The four opening tables of a valve, each named by its path.
fn opening_tables(name: &str, t: &OpeningTablesSpec) -> Result<PortOpenings, HydError> {
    let table = |pts: &Vec<[f64; 2]>, path: &str| {
        OpeningTable::new(
            &format!("{name} opening_tables.{path}"),
            pts.iter().map(|q| q[0]).collect(),
            pts.iter().map(|q| q[1]).collect(),
        )
        .map(Box::new)
    };
    Ok(PortOpenings::Tables {
        pa: table(&t.pa, "pa")?,
        bt: table(&t.bt, "bt")?,
        pb: table(&t.pb, "pb")?,
        at: table(&t.at, "at")?,
    })
}
