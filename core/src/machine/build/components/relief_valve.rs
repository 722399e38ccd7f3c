//! Pressure relief valve (seed 000 eq. 104-113): spool mass-spring-damper
//! with the flow force; the opening pressure is set so that the inlet
//! pressure at the rated flow is the setting.

use super::super::super::hydraulics::ReliefValveSpec;
use super::super::context::{BuildContext, boxed};
use super::{Ports, area_mm, law};
use crate::hyd::orifice::CD_SHARP;
use crate::hyd::{Fluid, ReliefValve, ReliefValveParams};
use crate::units::Unit;

/// Leakage area of a closed valve, m^2.
pub(super) const CLOSED_LEAKAGE_AREA: f64 = 1e-12;

impl ReliefValveSpec {
    pub(super) fn build(&self, ctx: &mut BuildContext, location: &str, ports: &Ports, fluid: &Fluid) {
        let [x, v] = ReliefValve::add_spool_unknowns(&mut ctx.model.unknowns, &self.id);
        let valve = law(&self.id, fluid, CD_SHARP, self.port_diameter_mm).and_then(|law| {
            let mut params = ReliefValveParams {
                mass: self.spool_mass_kg,
                damping: self.damping_n_s_m,
                spring: self.spring_n_mm * 1e3,
                area_inlet: area_mm(self.spool_diameter_mm),
                area_outlet: area_mm(self.spool_diameter_mm),
                opening_pressure: 0.0,
                full_stroke: self.port_diameter_mm * 1e-3,
                max_area: area_mm(self.port_diameter_mm),
                leakage: CLOSED_LEAKAGE_AREA,
                law,
            };
            params.opening_pressure = params.opening_pressure_for(
                Unit::Bar.to_si(self.setting_bar),
                Unit::LitrePerMinute.to_si(self.rated_flow_lpm),
            );
            // start the spool where the initial inlet pressure balances its spring
            let p_in = ctx.initial(ports.p(0));
            ctx.set_initial(x, (p_in * params.area_inlet / params.spring).max(0.0));
            ReliefValve::new(self.id.clone(), ports.p(0), ports.p(1), x, v, params)
        });
        ctx.add(location, boxed(valve));
    }
}
