//! The modes of the built-in machines at their initial equilibrium (valves
//! closed, loads held): a machine at rest on its closed circuit has no
//! growing mode. Before the state matrix was balanced, cmm-lift showed a
//! damping ratio of -0.11 at 7.3 Hz and -1 at 3.6 Hz and 16 Hz, and
//! fig17-circuit -0.24: round-off of an eigenvalue solver on a matrix with
//! entries up to 4.6e14, not motion of the machine.
//!
//! What is left below the frequencies of interest is named for what it is:
//! cmm-lift's eigenvalue 0 (a family of equilibria: boom displacements at
//! unchanged chamber pressures, the oil in the closed chambers conserved)
//! is neutral, and its chamber leak-down (time constant about 4.6 h) decays.

use hydrotwin_core::machine::builtin;
use hydrotwin_core::solve::modes::{ModeKind, Spectrum, linearized_spectrum};
use hydrotwin_core::twin::initial_state;

fn spectrum(name: &str) -> Spectrum {
    let machine = builtin::find(name).unwrap().build().unwrap();
    let s = initial_state(&machine).unwrap().state;
    linearized_spectrum(&machine.model, s.t, &s.u, &s.v, &s.a).unwrap()
}

/// No built-in machine at rest has a growing mode, every damping ratio is
/// in [0, 1], and every neutral mode is an eigenvalue 0 within the bound.
#[test]
fn builtin_machines_at_rest_have_no_growing_mode() {
    for b in builtin::BUILTINS {
        let spectrum = spectrum(b.name);
        assert!(!spectrum.modes.is_empty(), "{}", b.name);
        for m in &spectrum.modes {
            assert_ne!(m.kind, ModeKind::Growing, "{}: {m:?}", b.name);
            assert!(
                (0.0..=1.0 + 1e-12).contains(&m.damping_ratio),
                "{}: damping ratio {} at {} Hz",
                b.name,
                m.damping_ratio,
                m.frequency_hz
            );
            if m.kind == ModeKind::Neutral {
                assert_eq!(m.frequency_hz, 0.0);
                assert!(!m.carried_by.is_empty(), "{}: {m:?}", b.name);
            }
        }
    }
}

/// cmm-lift: one neutral mode, carried by the lift and tilt structure (the
/// boom at rest can stand anywhere in its stick range); then the slow
/// chamber leak-down, a decaying real eigenvalue near -6.1e-5 1/s; the
/// 7.3 Hz mode that showed -0.11 is not there, and the lowest vibration
/// (2.36 Hz) is undamped.
#[test]
fn cmm_lift_modes_are_a_neutral_equilibrium_family_a_leak_down_and_vibrations() {
    let spectrum = spectrum("cmm-lift");
    let modes = &spectrum.modes;
    let neutral: Vec<_> = modes.iter().filter(|m| m.kind == ModeKind::Neutral).collect();
    assert_eq!(neutral.len(), 1, "{modes:#?}");
    assert!(
        neutral[0]
            .carried_by
            .iter()
            .all(|u| u.starts_with("tilt") || u.starts_with("lift") || u.starts_with("cassette")),
        "{:?}",
        neutral[0].carried_by
    );
    let leak = modes.iter().find(|m| m.kind == ModeKind::Decaying).unwrap();
    assert!((leak.eigenvalue_re / -6.07e-5 - 1.0).abs() < 0.05, "{leak:?}");
    assert!(
        !modes.iter().any(|m| (m.frequency_hz - 7.29).abs() < 0.05),
        "{modes:#?}"
    );
    let first = modes.iter().find(|m| m.kind == ModeKind::Oscillatory).unwrap();
    assert!((first.frequency_hz - 2.36).abs() < 0.01, "{first:?}");
    assert!(
        first.damping_ratio == 0.0 && first.damping_ratio.is_sign_positive(),
        "{first:?}"
    );
}
