//! The hydraulics stage: one pressure unknown per hydraulic node (scale
//! 1e6 Pa; first order where the node has a volume, is a cylinder chamber
//! or a tank, algebraic at a zero-volume junction), tanks held at their
//! pressure, pressure-driven nodes following their input, a fixed volume
//! (capacitance `V/B`, seed 000 eq. 91) where one is given; then the
//! components between the nodes.

use super::super::hydraulics::HydraulicNodeSpec;
use super::context::{BuildContext, ResolvedPressure, boxed};
use super::spec::{BuildSpec, build_all};
use crate::hyd::FixedVolume;
use crate::model::{Field, Order, Prescribed};
use crate::units::{Dimension, Unit};

/// Scale of a pressure unknown, Pa.
const PRESSURE_SCALE: f64 = 1e6;

/// Nodes, then components (nothing without either; both need the fluid).
pub(super) fn build_hydraulics(ctx: &mut BuildContext) {
    let h = &ctx.d.hydraulics;
    if h.nodes.is_empty() && h.components.is_empty() {
        return;
    }
    if !ctx.resolve_fluid() {
        return;
    }
    build_all(ctx, &h.nodes);
    build_all(ctx, &h.components);
}

impl BuildSpec for HydraulicNodeSpec {
    const LIST: &'static str = "hydraulics.nodes";

    fn spec_id(&self) -> &str {
        &self.id
    }

    fn build(&self, ctx: &mut BuildContext, location: &str) {
        let n = self;
        ctx.faults.non_negative(location, "volume_l", n.volume_l);
        ctx.faults
            .finite(location, "initial_pressure_bar", n.initial_pressure_bar);
        let is_chamber = ctx
            .d
            .cylinders
            .iter()
            .any(|c| c.chamber_a == n.id || c.chamber_b == n.id);
        let has_volume = n.volume_l > 0.0 || is_chamber;
        let order = if has_volume || n.tank {
            Order::First
        } else {
            Order::Algebraic
        };
        let u = ctx
            .model
            .unknowns
            .add(format!("p_{}", n.id), order, Field::Pressure, PRESSURE_SCALE);
        let p0 = Unit::Bar.to_si(n.initial_pressure_bar);
        ctx.set_initial(u, p0);
        ctx.register_pressure(
            &n.id,
            ResolvedPressure {
                unknown: u,
                has_volume,
                tank: n.tank,
            },
        );
        if let Some(input) = &n.pressure_input {
            follow_pressure_input(ctx, location, n, u, input);
        }
        if n.tank {
            if let Err(e) = ctx.model.prescribe(u, Prescribed::Constant(p0)) {
                ctx.faults.push(location, e.to_string());
            }
        } else if n.volume_l > 0.0
            && let Some(fluid) = ctx.fluid
        {
            let v = FixedVolume::new(format!("{}.volume", n.id), u, Unit::Litre.to_si(n.volume_l), fluid);
            ctx.add(location, boxed(v));
        }
    }
}

/// A pressure-driven node: its pressure follows `input` (in a pressure unit).
fn follow_pressure_input(
    ctx: &mut BuildContext,
    location: &str,
    n: &HydraulicNodeSpec,
    u: crate::model::UnknownId,
    input: &str,
) {
    if n.tank {
        ctx.faults.push(location, "a tank cannot also follow pressure_input");
    }
    let unit_ok = ctx
        .machine_input(input)
        .is_none_or(|i| i.unit.dimension() == Dimension::Pressure);
    if !unit_ok {
        ctx.faults.push(
            location,
            format!("pressure_input \"{input}\" is not in a pressure unit (bar, MPa, ...)"),
        );
    }
    if let Some(signal) = ctx.input(location, "pressure_input", input) {
        let p_start = ctx.model.signals.value(signal, 0.0);
        ctx.set_initial(u, p_start);
        if let Err(e) = ctx.model.prescribe(u, Prescribed::Signal(signal)) {
            ctx.faults.push(location, e.to_string());
        }
    }
}
