//! Pump (seed 000 ch. 2.5.5): constant or input-driven flow, leakage per
//! bar of pressure rise, optional pressure compensation.

use super::super::super::hydraulics::PumpSpec;
use super::super::context::{BuildContext, boxed};
use super::Ports;
use crate::hyd::{Fluid, PressureLimit, Pump, PumpFlow};
use crate::units::Unit;

/// Pressure band of the compensation when the spec gives none, bar.
const DEFAULT_LIMIT_BAND_BAR: f64 = 5.0;

impl PumpSpec {
    pub(super) fn build(&self, ctx: &mut BuildContext, location: &str, ports: &Ports, _fluid: &Fluid) {
        let flow = match ports.input() {
            Some(s) => PumpFlow::Signal(s),
            None => PumpFlow::Constant(Unit::LitrePerMinute.to_si(self.flow_lpm)),
        };
        let limit = self.limit_bar.map(|l| PressureLimit {
            pressure: Unit::Bar.to_si(l),
            band: Unit::Bar.to_si(self.limit_band_bar.unwrap_or(DEFAULT_LIMIT_BAND_BAR)),
        });
        let leakage = Unit::LitrePerMinute.to_si(self.leakage_lpm_per_bar) / 1e5;
        let pump = Pump::new(self.id.clone(), ports.p(0), ports.p(1), flow, leakage, limit);
        ctx.add(location, boxed(pump));
    }
}
