//! Hot-spot stresses of a machine at a state.

use crate::machine::Machine;
use crate::solve::State;

/// The stress (Pa) of every hot spot of the machine at `state`, in machine order.
pub fn hot_spot_stresses(machine: &Machine, state: &State) -> Vec<f64> {
    machine
        .hot_spots
        .iter()
        .map(|h| {
            let out = machine
                .model
                .element_outputs(h.element_index, state.t, &state.u, &state.v, &state.a);
            let mut r = [0.0; 6];
            for (k, x) in r.iter_mut().enumerate() {
                *x = out.get(h.output_offset + k).copied().unwrap_or(0.0);
            }
            h.stress(&r)
        })
        .collect()
}
