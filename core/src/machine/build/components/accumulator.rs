//! Gas accumulator (seed 002 eq. 6.5-6.6): polytropic gas, the fluid volume
//! its own unknown, starting at the volume the node's initial pressure
//! holds.

use super::super::super::hydraulics::AccumulatorSpec;
use super::super::context::{BuildContext, boxed};
use super::Ports;
use crate::hyd::{Accumulator, Fluid};
use crate::units::Unit;

impl AccumulatorSpec {
    pub(super) fn build(&self, ctx: &mut BuildContext, location: &str, ports: &Ports, _fluid: &Fluid) {
        let volume = Unit::Litre.to_si(self.volume_l);
        let vf = Accumulator::add_fluid_volume_unknown(&mut ctx.model.unknowns, &self.id, volume);
        let acc = Accumulator::new(
            self.id.clone(),
            ports.p(0),
            vf,
            volume,
            Unit::Bar.to_si(self.precharge_bar),
            self.polytropic_exponent,
        );
        if let Ok(a) = &acc {
            let v0 = a.fluid_volume(ctx.initial(ports.p(0))).0;
            ctx.set_initial(vf, v0);
        }
        ctx.add(location, boxed(acc));
    }
}
