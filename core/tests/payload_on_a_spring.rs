//! A payload hanging on a spring, the closed form of load handling: the
//! static deflection of a spring of stiffness `k` under a carried mass
//! `m(t)` is `m(t) g / k`, and `m(t)` follows its lifts (zero before the
//! pick-up, half the mass at the middle of the smoothstep transfer, the
//! whole mass while carried, zero after the set-down).
//!
//! ```text
//!   ground (fixed)
//!     |  spring k = 1e6 N/m (y)
//!   hook o  payload: 800 kg picked up at 1.0 s, set down at 3.0 s, 0.5 s transfers
//! ```

use hydrotwin_core::machine::{Format, Machine};
use hydrotwin_core::twin::static_equilibrium;

const K: f64 = 1.0e6;
const G: f64 = 9.81;

fn machine() -> Machine {
    let text = r#"
name = "hook-on-a-spring"

[structure]
gravity_m_s2 = [0.0, -9.81, 0.0]

[[structure.nodes]]
id = "ground"
position_m = [0.0, 1.0, 0.0]

[[structure.nodes]]
id = "hook"
position_m = [0.0, 0.0, 0.0]

[[structure.supports]]
node = "ground"

[[structure.supports]]
node = "hook"
fixed = ["ux", "uz", "rx", "ry", "rz"]

[[structure.elements]]
type = "spring"
id = "spring"
nodes = ["ground", "hook"]
stiffness_n_m = [1.0e6, 1.0e6, 1.0e6]
damping_n_s_m = [0.0, 0.0, 0.0]

[[payloads]]
id = "load"
node = "hook"
rated_mass_kg = 1000.0
transfer_s = 0.5
mass = { source = "lifts", lifts = [{ pick_up_s = 1.0, set_down_s = 3.0, mass_kg = 800.0 }] }
"#;
    Machine::from_text(text, Format::Toml).unwrap()
}

/// Static deflection `m(t) g / k` along the lift, to 1e-9 relative.
#[test]
fn static_deflection_follows_the_carried_mass() {
    let m = machine();
    let hook = m
        .structural_nodes
        .iter()
        .find(|n| n.id == "hook")
        .unwrap()
        .dofs
        .translation[1];
    for (t, mass) in [(0.5, 0.0), (1.25, 400.0), (2.0, 800.0), (3.25, 400.0), (4.0, 0.0)] {
        let eq = static_equilibrium(&m, t).unwrap();
        let uy = eq.state.u[hook.0];
        let expected = -mass * G / K;
        assert!(
            (uy - expected).abs() <= 1e-9 * (mass * G / K).max(1e-9),
            "t = {t} s: uy = {uy} m, m g / k gives {expected} m"
        );
    }
}
