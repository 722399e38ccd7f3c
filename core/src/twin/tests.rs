//! Tests of the run pipeline on the built-in Figure 17 circuit (seed 000,
//! Table 1) and the cantilever example (Euler-Bernoulli).

use std::time::{Duration, Instant};

use super::*;
use crate::machine::{Format, Machine, builtin};
use crate::solve::{SolveError, TransientOptions, solve_transient};

fn fig17() -> Machine {
    builtin::find("fig17-circuit").unwrap().build().unwrap()
}

fn series<'a>(out: &'a RunOutput, name: &str) -> &'a [f64] {
    &out.quantity(name).unwrap_or_else(|| panic!("no series {name}")).values
}

/// Seed 000 Figure 17 / Table 1 over the scenario: with the 4/3 valve
/// closed the pump flow goes over the relief valve, so the system pressure
/// is its 150 bar setting (within 0.3 bar, the override over the rated
/// flow); after the valve opens at 0.05 s chamber A fills (above 100 bar)
/// and B drains to the tank (below 5 bar) by 1 s. Progress arrives once per
/// 10 ms row with rising times; the opening shows as an event at 0.05 s.
#[test]
fn fig17_scenario_holds_the_relief_setting_then_fills_chamber_a() {
    let mut m = fig17();
    let options = RunOptions {
        t_end_s: Some(1.0),
        ..RunOptions::default()
    };
    let mut seen: Vec<RunProgress> = Vec::new();
    let out = run(&mut m, None, &options, &mut |p| seen.push(*p)).unwrap();
    assert_eq!(out.time_s.len(), 101, "10 ms rows over 1 s");
    assert_eq!(out.time_s[0], 0.0);
    assert_eq!(*out.time_s.last().unwrap(), 1.0);
    let v1 = series(&out, "p_V1_bar");
    assert!((v1[0] - 150.0).abs() < 0.3, "system pressure at start {}", v1[0]);
    assert!((v1[4] - 150.0).abs() < 0.3, "system pressure at 40 ms {}", v1[4]);
    let (a, b) = (series(&out, "p_chamber-a_bar"), series(&out, "p_chamber-b_bar"));
    assert!(a[100] > 100.0 && b[100] < 5.0, "A {} bar, B {} bar", a[100], b[100]);
    assert_eq!(seen.len(), 100);
    assert!(seen.windows(2).all(|w| w[1].t_s > w[0].t_s && w[1].steps >= w[0].steps));
    assert_eq!(seen.last().unwrap().fraction(), 1.0);
    assert_eq!(out.events.len(), 1, "{:?}", out.events);
    assert_eq!(out.events[0].0, 0.05);
    assert!(
        out.events[0].1.contains("valve valve_command starts opening"),
        "{:?}",
        out.events
    );
    assert_eq!(
        out.drive_modes,
        vec![("valve_command".to_string(), DriveMode::Scenario)]
    );
    assert!(out.initial_residual_norm < 1e-6, "{}", out.initial_residual_norm);
    assert!(out.report.steps > 0 && out.report.factorizations > 0);
    assert!(out.sensors.is_empty() && out.hot_spots.is_empty());
}

/// A duty cycle drives the input its channel names (`spool_main_pct`,
/// percent to fraction): with the valve held shut both chambers stay at
/// their leakage balance (within 1 bar of each other), and the run ends at
/// the last sample. The scenario's opening event is gone.
#[test]
fn duty_cycle_drives_the_named_input() {
    let mut m = fig17();
    let duty = DutyCycle {
        time_s: vec![0.0, 0.3],
        channels: vec![Channel {
            name: "spool_main_pct".into(),
            values: vec![0.0, 0.0],
        }],
    };
    let out = run(&mut m, Some(&duty), &RunOptions::default(), &mut |_| {}).unwrap();
    assert_eq!(*out.time_s.last().unwrap(), 0.3);
    let (a, b) = (series(&out, "p_chamber-a_bar"), series(&out, "p_chamber-b_bar"));
    let last = a.len() - 1;
    assert!((a[last] - b[last]).abs() < 1.0, "A {} bar, B {} bar", a[last], b[last]);
    assert_eq!(out.drive_modes, vec![("valve_command".to_string(), DriveMode::Valve)]);
    assert!(out.events.is_empty(), "{:?}", out.events);
}

/// Duty-cycle faults name the channel and the sample.
#[test]
fn duty_cycle_faults_name_channel_and_sample() {
    let cycle = |time_s: Vec<f64>, name: &str, values: Vec<f64>| DutyCycle {
        time_s,
        channels: vec![Channel {
            name: name.into(),
            values,
        }],
    };
    let err = |d: DutyCycle| run(&mut fig17(), Some(&d), &RunOptions::default(), &mut |_| {}).unwrap_err();

    let e = err(cycle(vec![0.0, 1.0], "p_boom_bar", vec![1.0, 2.0]));
    assert!(matches!(&e, RunError::Input { channel, sample: None, .. } if channel == "p_boom_bar"));
    assert!(e.to_string().contains("has no input driven by this channel"), "{e}");

    let e = err(cycle(vec![0.0, 0.2, 0.1], "spool_main_pct", vec![0.0, 1.0, 1.0]));
    assert_eq!(
        e.to_string(),
        "duty cycle channel \"time_s\", sample 2: time does not increase"
    );

    let e = err(cycle(vec![0.0, 0.2], "spool_main_pct", vec![0.0]));
    assert!(e.to_string().contains("1 values for 2 times"), "{e}");

    let e = err(cycle(vec![0.0, 0.2], "spool_main_pct", vec![0.0, f64::INFINITY]));
    assert!(matches!(e, RunError::Input { sample: Some(1), .. }), "{e}");
}

/// A deadline that has passed stops the solver before its first step, with
/// the simulation time reached; the run pipeline reports it as the
/// wall-time limit.
#[test]
fn deadline_stops_the_solver_and_the_run() {
    let m = fig17();
    let start = static_equilibrium(&m, 0.0).unwrap().state;
    let options = TransientOptions {
        deadline: Some(Instant::now()),
        ..transient_options(&m, Vec::new())
    };
    let e = solve_transient(&m.model, &start, 1.0, &options, |_| {}).unwrap_err();
    assert_eq!(e, SolveError::Deadline { time: 0.0 });
    assert_eq!(RunError::from(e), RunError::WallTimeExceeded { t_s: 0.0 });

    let options = RunOptions {
        t_end_s: Some(1.0),
        wall_time_limit: Some(Duration::ZERO),
        ..RunOptions::default()
    };
    let e = run(&mut fig17(), None, &options, &mut |_| {}).unwrap_err();
    assert_eq!(e, RunError::WallTimeExceeded { t_s: 0.0 });
}

/// A cancel flag raised from the progress callback after the third 10 ms
/// row stops the run before the fourth: it ends with `Cancelled` at the
/// time reached (30 ms), and a flag raised before the start stops it at 0.
#[test]
fn cancel_flag_stops_the_run_before_the_next_row() {
    let flag = CancelFlag::new();
    let options = RunOptions {
        t_end_s: Some(1.0),
        cancel: Some(flag.clone()),
        ..RunOptions::default()
    };
    let mut rows = 0;
    let e = run(&mut fig17(), None, &options, &mut |_| {
        rows += 1;
        if rows == 3 {
            flag.cancel();
        }
    })
    .unwrap_err();
    assert_eq!(rows, 3);
    match e {
        RunError::Cancelled { t_s } => assert!((t_s - 0.03).abs() < 1e-12, "stopped at {t_s} s"),
        other => panic!("expected a cancelled run, got {other}"),
    }
    assert!(flag.is_cancelled() && flag.clone() == flag && flag != CancelFlag::new());

    let e = run(&mut fig17(), None, &options, &mut |_| {}).unwrap_err();
    assert_eq!(e, RunError::Cancelled { t_s: 0.0 });
}

/// Without an end time anywhere the run says where to give one.
#[test]
fn run_without_end_time_is_an_error() {
    let text = include_str!("../../../docs/examples/cantilever.toml");
    let mut m = Machine::from_text(text, Format::Toml).unwrap();
    let e = run(&mut m, None, &RunOptions::default(), &mut |_| {}).unwrap_err();
    assert!(e.to_string().starts_with("machine cantilever: no end time"), "{e}");
}

/// The cantilever example (2 m, 60 x 100 x 5 mm tube, 1 kN tip load) starts
/// from its static equilibrium and stays there: every frame of the
/// structure shows the tip at `-P L^3 / (3 E I)` = -6.47 mm (Euler-Bernoulli;
/// 1% for the Reissner beams' shear flexibility), and the 8 beams are the
/// segments.
#[test]
fn cantilever_frames_hold_the_static_tip_deflection() {
    let text = include_str!("../../../docs/examples/cantilever.toml");
    let mut m = Machine::from_text(text, Format::Toml).unwrap();
    let options = RunOptions {
        t_end_s: Some(0.05),
        output_interval_s: Some(0.01),
        ..RunOptions::default()
    };
    let out = run(&mut m, None, &options, &mut |_| {}).unwrap();
    let s = &out.structure;
    assert_eq!(s.segments.len(), 8);
    assert!(s.segments.iter().all(|g| g.kind == SegmentKind::Beam));
    assert_eq!(s.segments[7].nodes, [7, 8]);
    assert_eq!(s.node_names[8], "tip");
    assert_eq!(s.positions_m.len(), out.time_s.len());
    let (b, h, t) = (0.06_f64, 0.1_f64, 0.005_f64);
    let i = (b * h.powi(3) - (b - 2.0 * t) * (h - 2.0 * t).powi(3)) / 12.0;
    let expected = -1000.0 * 8.0 / (3.0 * 210e9 * i);
    for frame in &s.positions_m {
        let tip = frame[8];
        assert!(
            (tip[1] / expected - 1.0).abs() < 0.01,
            "tip {} m, expected {expected} m",
            tip[1]
        );
        assert!((tip[0] - 2.0).abs() < 1e-4);
    }
    let tip_uy = series(&out, "tip_uy_mm");
    assert!((tip_uy[0] - tip_uy[5]).abs() < 1e-3 * tip_uy[0].abs(), "{tip_uy:?}");
}
