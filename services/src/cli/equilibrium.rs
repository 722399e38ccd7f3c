//! The equilibrium `statics` and `modes` work at: the machine's consistent
//! initial state at t = 0 (cylinders as rods, chamber pressures from their
//! forces, hydraulic steady state), the static equilibrium stepped through
//! the inputs' breakpoints at a later time.

use anyhow::{Context, anyhow};
use hydrotwin_core::machine::Machine;
use hydrotwin_core::solve::State;
use hydrotwin_core::twin::{initial_state, static_equilibrium};

/// The state and the Newton iterations it took.
pub fn equilibrium(machine: &Machine, time: f64) -> anyhow::Result<(State, usize)> {
    let name = &machine.description.name;
    if time == 0.0 {
        let s = initial_state(machine).map_err(|e| anyhow!("initial state of machine {name}: {e}"))?;
        return Ok((s.state, s.newton_iterations));
    }
    let eq = static_equilibrium(machine, time).with_context(|| format!("static equilibrium of machine {name}"))?;
    Ok((eq.state, eq.report.newton_iterations))
}
