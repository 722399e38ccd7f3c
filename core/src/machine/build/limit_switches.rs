//! Limit switches (seed 001 ch. 4): a smooth on/off state of a cylinder's
//! stroke window, optionally enabled by an input, that orifices can be
//! switched by. Resolved against the cylinder spec before the circuit is
//! built (the orifices that follow a switch need its state).

use super::super::components::LimitSwitchSpec;
use super::context::{BuildContext, boxed};
use super::cylinder::length_at_zero_stroke;
use super::spec::BuildSpec;
use crate::coupled::{LimitSwitch, SwitchWindow};

impl BuildSpec for LimitSwitchSpec {
    const LIST: &'static str = "limit_switches";

    fn spec_id(&self) -> &str {
        &self.id
    }

    fn build(&self, ctx: &mut BuildContext, location: &str) {
        let l = self;
        let Some(c) = ctx.d.cylinders.iter().find(|c| c.id == l.cylinder) else {
            ctx.faults.push(
                location,
                format!("cylinder refers to cylinder \"{}\", which does not exist", l.cylinder),
            );
            return;
        };
        let Ok(enable) = ctx.optional_input(location, "enable", l.enable.as_deref()) else {
            return;
        };
        let cap = ctx.node(location, "cylinder cap_node", &c.cap_node);
        let rod = ctx.node(location, "cylinder rod_node", &c.rod_node);
        let (Some(cap), Some(rod)) = (cap, rod) else { return };
        let window = SwitchWindow {
            on_above: l.on_above_mm.map(|x| x * 1e-3),
            on_below: l.on_below_mm.map(|x| x * 1e-3),
            width: l.width_mm * 1e-3,
        };
        let length0 = length_at_zero_stroke(c, &cap, &rod);
        let state = LimitSwitch::add_state_unknown(&mut ctx.model.unknowns, &l.id);
        let e0 = enable.map_or(1.0, |s| ctx.model.signals.value(s, 0.0).clamp(0.0, 1.0));
        let s0 = e0 * window.value((rod.position - cap.position).norm() - length0).0;
        let switch = LimitSwitch::new(
            l.id.clone(),
            cap.dofs.translation,
            rod.dofs.translation,
            cap.position.into(),
            rod.position.into(),
            length0,
            state,
            window,
            enable,
        );
        if ctx.add(location, boxed(switch)).is_some() {
            ctx.set_initial(state, s0);
            ctx.register_switch(&l.id, state);
        }
    }
}
