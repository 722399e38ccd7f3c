//! Transmission line (seed 000 ch. 2.4): the modal model follows from how
//! its ends see their nodes; the line adds its own modal unknowns.

use super::super::super::hydraulics::LineSpec;
use super::super::context::{BuildContext, boxed};
use super::Ports;
use crate::hyd::{Fluid, LineEnd, LineParams, TransmissionLine};

impl LineSpec {
    pub(super) fn build(&self, ctx: &mut BuildContext, location: &str, ports: &Ports, fluid: &Fluid) {
        let params = LineParams {
            length: self.length_m,
            radius: 0.5e-3 * self.inner_diameter_mm,
            modes: self.modes,
            window: self.window,
            reference_pressure: self.reference_pressure_bar * 1e5,
        };
        let end = |k: usize| {
            let (node, kind) = ports.node(k);
            LineEnd { node, kind }
        };
        let line = TransmissionLine::new(self.id.clone(), &mut ctx.model.unknowns, params, fluid, end(0), end(1))
            .and_then(|line| {
                if self.loss_factor == 1.0 {
                    Ok(line)
                } else {
                    line.with_loss_factor(self.loss_factor)
                }
            });
        ctx.add(location, boxed(line));
    }
}
