//! Energy balance of the built-in `cmm-lift` over the valve cycle of seed 000
//! ch. 3.3 (valve opens at 0.05 s over 0.1 s, closes from 2 s over 0.1 s,
//! 2.5 s; pump 14.1 l/min, relief valve 150 bar, Figure 17 circuit, 9000 kg
//! cassette on the lift and tilt arm beams):
//!
//! ```text
//! E_pump - (orifices + valves + relief valve + lines + seal friction) - dE_fluid
//!     = dE_kinetic + dE_potential + dE_strain   (+ closure)
//! ```
//!
//! with `dE_fluid` the compression energy `integral p (V/B) dp` of the pump
//! volume V1 and both chambers plus the modal fluid energy of the four lines
//! and the plug energy of orifices 6 and 7. Normalised by the pump energy.

use std::sync::OnceLock;

use hydrotwin_core::machine::builtin;
use hydrotwin_core::model::EnergyTerm;
use hydrotwin_core::twin::{EnergyBalance, RunOptions, RunOutput, run};

fn cycle() -> &'static RunOutput {
    static RUN: OnceLock<RunOutput> = OnceLock::new();
    RUN.get_or_init(|| {
        let mut m = builtin::find("cmm-lift").unwrap().build().unwrap();
        let options = RunOptions {
            energy_balance: true,
            ..RunOptions::default()
        };
        run(&mut m, None, &options, &mut |_| {}).unwrap()
    })
}

fn balance() -> &'static EnergyBalance {
    cycle().energy_balance.as_ref().expect("energy balance asked for")
}

fn table(b: &EnergyBalance) -> String {
    let mut s = String::new();
    for e in &b.entries {
        s += &format!(
            "{:>20} {:>24} {:>16?} {:>12.3} J\n",
            e.element, e.output, e.term, e.joules
        );
    }
    s += &format!(
        "supplied {:.3} J, losses {:.3} J, fluid {:.3} J, kinetic {:.4} J, potential {:.3} J, strain {:.4} J, \
         transfer {:.3} J, closure {:.4} J ({:+.3e} of supplied, {:+.3e} of the lift work)",
        b.supplied_j,
        b.losses_j,
        b.fluid_j,
        b.kinetic_j,
        b.potential_j,
        b.strain_j,
        b.transfer_j,
        b.closure_j,
        b.relative_closure(),
        b.closure_j / b.potential_j
    );
    s
}

/// The balance closes within 1% of the pump energy and of the lift work
/// (issue 5); found: -1.9e-6 of the pump energy, -2.6e-5 of the lift work,
/// so the test also holds it within 1e-3 of the lift work, far above the
/// integrator's energy error but below any missing term worth naming (the
/// smallest loss, seal friction, is 2.3e-3 of the lift work). The pump
/// delivers `p Q` near the 150 bar relief setting: within 10% of
/// 14.1 l/min x 150 bar x 2.5 s = 8.81 kJ. No loss is negative.
#[test]
fn cmm_lift_valve_cycle_energy_balance_closes_within_one_percent() {
    let b = balance();
    let report = table(b);
    eprintln!("{report}");
    assert!((b.t_end_s - 2.5).abs() < 1e-12 && b.t_start_s == 0.0, "{report}");
    let nominal = 14.1e-3 / 60.0 * 150e5 * 2.5;
    assert!((b.supplied_j / nominal - 1.0).abs() < 0.1, "{report}");
    assert!(b.potential_j > 0.0, "{report}");
    for e in b.entries.iter().filter(|e| e.term == EnergyTerm::PowerLoss) {
        assert!(e.joules > -1e-3 * b.supplied_j, "negative loss {e:?}\n{report}");
    }
    assert!(b.relative_closure().abs() < 0.01, "{report}");
    assert!((b.closure_j / b.potential_j).abs() < 0.01, "{report}");
    assert!((b.closure_j / b.potential_j).abs() < 1e-3, "{report}");
}

/// The structure's side of the balance: the cylinder's transfer work
/// `integral (p_A A_A - p_B A_B) dx` less its seal friction equals the change
/// of mechanical energy within 1e-3 of the lift work; the cassette's
/// potential energy is `m g dy` of its node (the 9000 kg cassette plus half
/// of the 200 x 300 x 10 mm steel hanger beam, 0.316 m long; the rise from
/// the `cassette_uy_mm` series) to rounding; and the compression energy of the two chambers is
/// 3-5.5% of the lift work (found 4.2%: the oil column stiffens as chamber A
/// goes from the holding pressure to the lifting pressure and back).
#[test]
fn cmm_lift_transfer_work_lifts_the_cassette() {
    let b = balance();
    let report = table(b);
    let friction = b.of_element("lift-cylinder", EnergyTerm::PowerLoss);
    let structure = b.transfer_j - friction - b.mechanical_j();
    assert!((structure / b.potential_j).abs() < 1e-3, "{structure} J\n{report}");
    let uy = &cycle().quantity("cassette_uy_mm").unwrap().values;
    let rise = (uy[uy.len() - 1] - uy[0]) * 1e-3;
    let hanger = 7850.0 * (0.2 * 0.3 - 0.18 * 0.28) * 0.3f64.hypot(0.1);
    let lift = (9000.0 + 0.5 * hanger) * 9.81 * rise;
    // the cassette node's weight: the payload element (the cassette) and
    // the gravity element of the node (half of the hanger beam)
    let cassette = b.of_element("cassette", EnergyTerm::PotentialEnergy)
        + b.of_element("gravity.cassette", EnergyTerm::PotentialEnergy);
    assert!((cassette / lift - 1.0).abs() < 1e-9, "{cassette} J vs {lift} J");
    let chambers = b.of_element("lift-cylinder", EnergyTerm::CompressionPower);
    let share = chambers / b.potential_j;
    assert!(
        (0.03..0.055).contains(&share),
        "chamber compression {share:.4} of the lift work\n{report}"
    );
}

/// Metering the energy (observer at every accepted step) takes the same
/// steps and gives the same series, bit for bit, as a run without it.
#[test]
fn energy_metering_leaves_the_run_unchanged() {
    let mut m = builtin::find("cmm-lift").unwrap().build().unwrap();
    let plain = run(&mut m, None, &RunOptions::default(), &mut |_| {}).unwrap();
    let metered = cycle();
    assert!(plain.energy_balance.is_none());
    assert_eq!(plain.report, metered.report);
    assert_eq!(plain.quantities, metered.quantities);
}
