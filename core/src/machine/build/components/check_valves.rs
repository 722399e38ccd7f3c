//! Check valve, and the load holding (counterbalance) valve of seed 001
//! ch. 4.3.1 (eq. 4.1): a check valve for the free flow towards the load
//! beside a pilot-assisted relief for the flow back.

use super::super::super::hydraulics::{CheckValveSpec, LoadHoldingValveSpec};
use super::super::context::{BuildContext, boxed};
use super::relief_valve::CLOSED_LEAKAGE_AREA;
use super::{Ports, area_mm, law};
use crate::hyd::orifice::CD_SHARP;
use crate::hyd::{CheckValve, CheckValveParams, Fluid, LoadHoldingValve, PilotReliefParams};
use crate::units::Unit;

/// Pressure rise to full opening of the load holding valve's check, bar.
const LHV_CHECK_OPEN_BAND_BAR: f64 = 1.0;

impl CheckValveSpec {
    pub(super) fn build(&self, ctx: &mut BuildContext, location: &str, ports: &Ports, fluid: &Fluid) {
        let valve = law(&self.id, fluid, CD_SHARP, self.diameter_mm).and_then(|law| {
            let params = CheckValveParams {
                crack_pressure: Unit::Bar.to_si(self.crack_bar),
                open_band: Unit::Bar.to_si(self.open_band_bar),
                max_area: area_mm(self.diameter_mm),
                leakage: CLOSED_LEAKAGE_AREA,
                law,
            };
            CheckValve::new(self.id.clone(), ports.p(0), ports.p(1), params)
        });
        ctx.add(location, boxed(valve));
    }
}

impl LoadHoldingValveSpec {
    pub(super) fn build(&self, ctx: &mut BuildContext, location: &str, ports: &Ports, fluid: &Fluid) {
        let valve = law(&self.id, fluid, CD_SHARP, self.diameter_mm).and_then(|law| {
            let check = CheckValveParams {
                crack_pressure: Unit::Bar.to_si(self.check_crack_bar),
                open_band: Unit::Bar.to_si(LHV_CHECK_OPEN_BAND_BAR),
                max_area: area_mm(self.diameter_mm),
                leakage: CLOSED_LEAKAGE_AREA,
                law,
            };
            let relief = PilotReliefParams {
                setting: Unit::Bar.to_si(self.setting_bar),
                pilot_ratio: self.pilot_ratio,
                open_band: Unit::Bar.to_si(self.open_band_bar),
                max_area: area_mm(self.diameter_mm),
                leakage: CLOSED_LEAKAGE_AREA,
                law,
            };
            LoadHoldingValve::new(self.id.clone(), ports.p(0), ports.p(1), ports.p(2), check, relief)
        });
        ctx.add(location, boxed(valve));
    }
}
