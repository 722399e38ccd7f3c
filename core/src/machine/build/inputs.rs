//! Inputs: each becomes a model signal (its scenario in SI), and a channel
//! drives at most one input.

use std::collections::HashSet;

use super::MachineInput;
use super::context::BuildContext;
use crate::units::Unit;

/// Adds a signal per input, in description order.
pub(super) fn build_inputs(ctx: &mut BuildContext) {
    let d = ctx.d;
    for (i, input) in d.inputs.iter().enumerate() {
        let location = format!("inputs[{i}] ({})", input.id);
        if let Some(signal) = input.to_signal(&location, &mut ctx.faults) {
            let id = ctx.model.signals.add(input.id.clone(), signal);
            ctx.register_input(&input.id, id);
            if let Some(unit) = Unit::parse(&input.unit) {
                ctx.machine_inputs.push(MachineInput {
                    id: input.id.clone(),
                    unit,
                    channel: input.channel.clone(),
                    signal: id,
                });
            }
        }
    }
    let mut channels = HashSet::new();
    for (i, input) in d.inputs.iter().enumerate() {
        if let Some(c) = &input.channel
            && !channels.insert(c.as_str())
        {
            ctx.faults.push(
                format!("inputs[{i}] ({})", input.id),
                format!("channel \"{c}\" already drives another input"),
            );
        }
    }
}
