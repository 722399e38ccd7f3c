//! Calibration against a machine that differs from its file (tests/field/,
//! docs/calibration.md): a worn `cmm-lift` (a third less bulk modulus, three
//! times the seal's Coulomb friction, a valve that passes 20 % less flow, a
//! chamber-A pressure sensor 3 bar high), recorded with 0.5 bar of noise.
//! The twin is calibrated on one duty cycle (cmm-lift-worn-train, 60 s) from
//! the nominal file and its telemetry alone, then run with the calibrated
//! file on another duty cycle of the same truth (cmm-lift-worn-check, 36 s,
//! other lifts and spool commands) that the calibration never saw.
//!
//! Targets (issue "The twin follows the real machine", 2 of 2, item 5): on
//! the check cycle, hot-spot stress mean within 2 %, range within 10 %,
//! damage within 25 % of the truth's, pressure fit RMS within 2x the noise,
//! and every identifiable parameter within two of its reported standard
//! errors of the truth.

mod common;

use common::field::{figures, recipe};
use hydrotwin_core::machine::calibration::get;
use hydrotwin_core::machine::{Machine, builtin};
use hydrotwin_core::twin::calibration::{CalibrationOptions, calibrate};
use hydrotwin_core::twin::{RunOptions, run};

/// The truth's values of the calibrated paths of the worn machine (the
/// recipe's overrides and logger offsets), and what the file has for the rest.
fn worn_truth(path: &str, nominal: f64) -> f64 {
    match path {
        "fluid.bulk_modulus_mpa" => 733.0,
        "cylinders.lift-cylinder.friction.coulomb_n" => 300.0,
        "hydraulics.components.valve.discharge_coefficient" => 0.489,
        "sensors.p-lift-a.offset" => 3.0,
        "hydraulics.components.line-3.loss_factor" | "hydraulics.components.line-2.loss_factor" => 1.2,
        _ => nominal,
    }
}

/// The same for the aerated machine (cmm-lift-air-*).
fn aerated_truth(path: &str, nominal: f64) -> f64 {
    match path {
        "fluid.air_fraction" => 0.005,
        "sensors.p-lift-b.offset" => -2.0,
        _ => nominal,
    }
}

/// Calibrates the nominal cmm-lift on the `train` recipe's telemetry
/// (`parameters`: the paths, empty for all of the file's), runs the
/// calibrated twin on the `check` recipe's and asserts the targets there.
fn calibrate_on_one_duty_cycle_and_check_on_another(
    train: &str,
    check: &str,
    parameters: &[&str],
    truth_value: fn(&str, f64) -> f64,
) {
    let nominal = builtin::find("cmm-lift").unwrap().build().unwrap().description;
    let train_made = recipe(train).make(&nominal).unwrap();
    let check = recipe(check).make(&nominal).unwrap();

    let started = std::time::Instant::now();
    let options = CalibrationOptions {
        parameters: parameters.iter().map(|p| p.to_string()).collect(),
        ..CalibrationOptions::default()
    };
    let cal = calibrate(&nominal, &[(train.into(), train_made.telemetry.clone())], &options).unwrap();
    // the calibrated file's next fit begins at its estimates, not at a listed
    // start; a listed parameter this fit left alone keeps its start
    for spec in &cal.description.calibration.parameters {
        let fitted = cal.parameters.iter().any(|p| p.path == spec.path);
        let listed = nominal
            .calibration
            .parameters
            .iter()
            .find(|p| p.path == spec.path)
            .unwrap();
        assert_eq!(spec.start, if fitted { None } else { listed.start }, "{}", spec.path);
    }
    println!(
        "calibration: {} iterations, {} runs, {:.1} s, cost {:.4e} -> {:.4e}",
        cal.iterations,
        cal.runs,
        started.elapsed().as_secs_f64(),
        cal.cost_before,
        cal.cost_after
    );
    for p in &cal.parameters {
        println!(
            "{}: {} -> {:.6} +- {:.2e} (truth {})",
            p.path,
            p.initial,
            p.estimate,
            p.standard_error,
            truth_value(&p.path, p.initial)
        );
    }
    for l in &cal.lifts {
        println!(
            "lift at {:.2} s: {:.0} -> {:.0} +- {:.0} kg",
            l.pick_up_s, l.initial_kg, l.mass_kg, l.standard_error_kg
        );
    }
    for c in &cal.channels {
        println!(
            "{}: noise {:.3}, rms {:.3} -> {:.3}",
            c.channel, c.noise_sd, c.rms_before, c.rms_after
        );
    }
    for w in &cal.warnings {
        println!("warning: {w}");
    }

    // the check cycle with the nominal and with the calibrated file
    let mut results = Vec::new();
    for (label, description) in [("nominal", nominal.clone()), ("calibrated", cal.description.clone())] {
        let mut twin = Machine::build(description).unwrap();
        let out = run(&mut twin, Some(&check.telemetry), &RunOptions::default(), &mut |_| {}).unwrap();
        for fit in &out.sensors {
            println!(
                "{label} {}: rms {:.3} (noise {:.3})",
                fit.channel, fit.rms_error, fit.noise_sd
            );
        }
        let f = figures(&check.output, &out);
        for (name, twin_fig, truth_fig) in &f {
            println!(
                "{label} {name}: mean {:+.2} %, range {:+.2} %, damage {:+.1} %",
                100.0 * (twin_fig[0] / truth_fig[0] - 1.0),
                100.0 * (twin_fig[1] / truth_fig[1] - 1.0),
                if truth_fig[2] > 0.0 {
                    100.0 * (twin_fig[2] / truth_fig[2] - 1.0)
                } else {
                    twin_fig[2]
                }
            );
        }
        results.push((out, f));
    }
    let (out, f) = &results[1];
    for (name, twin_fig, truth_fig) in f {
        assert!((twin_fig[0] / truth_fig[0] - 1.0).abs() <= 0.02, "{name}: mean");
        assert!((twin_fig[1] / truth_fig[1] - 1.0).abs() <= 0.10, "{name}: range");
        if truth_fig[2] > 0.0 {
            assert!((twin_fig[2] / truth_fig[2] - 1.0).abs() <= 0.25, "{name}: damage");
        } else {
            // below the curve's cut-off in the truth: the twin must not count damage either
            assert!(
                twin_fig[2] == 0.0,
                "{name}: damage {} where the truth has none",
                twin_fig[2]
            );
        }
    }
    for fit in out.sensors.iter().filter(|s| s.channel.starts_with("p_")) {
        assert!(
            fit.rms_error <= 2.0 * 0.5,
            "{}: rms {} bar against 0.5 bar of noise",
            fit.channel,
            fit.rms_error
        );
    }
    for p in &cal.parameters {
        let truth = truth_value(&p.path, get(&nominal, &p.path).unwrap());
        let separable = !cal.warnings.iter().any(|w| w.contains(&p.path));
        if separable {
            assert!(
                (p.estimate - truth).abs() <= 2.0 * p.standard_error,
                "{}: {} +- {} against the truth's {truth}",
                p.path,
                p.estimate,
                p.standard_error
            );
        }
    }
}

/// The file's parameters but the air fraction, which the aerated machine's
/// test below covers. The p_A offset lands 0.027 bar low, 2.6 of its
/// noise-only standard errors (0.010 bar) and 0.5 of the reported one,
/// which includes the solver's resolution of a level (0.059 bar;
/// docs/calibration.md).
#[test]
fn calibrated_twin_follows_a_worn_machine_on_a_duty_cycle_it_never_saw() {
    calibrate_on_one_duty_cycle_and_check_on_another(
        "cmm-lift-worn-train",
        "cmm-lift-worn-check",
        &[
            "fluid.bulk_modulus_mpa",
            "cylinders.lift-cylinder.friction.coulomb_n",
            "hydraulics.components.valve.discharge_coefficient",
            "hydraulics.components.line-3.loss_factor",
            "hydraulics.components.line-2.loss_factor",
            "sensors.p-lift-a.offset",
            "sensors.p-lift-b.offset",
        ],
        worn_truth,
    );
}

/// Air in the oil makes the bulk modulus fall with pressure (0.5 % free
/// air: 1092 MPa at 150 bar, 666 at 10 bar); the file has none. The twin
/// calibrates the file's air fraction (from zero) with the oil's modulus
/// and both sensor offsets.
#[test]
fn calibrated_twin_follows_a_machine_with_air_in_its_oil() {
    calibrate_on_one_duty_cycle_and_check_on_another(
        "cmm-lift-air-train",
        "cmm-lift-air-check",
        &[
            "fluid.air_fraction",
            "fluid.bulk_modulus_mpa",
            "sensors.p-lift-a.offset",
            "sensors.p-lift-b.offset",
        ],
        aerated_truth,
    );
}

/// A sensor's `noise_sd` from the file weighs its channel (and is reported
/// as its weight) instead of the noise estimated from the data; a
/// non-positive one is a fault naming the sensor.
#[test]
fn a_sensors_noise_from_the_file_weighs_its_channel() {
    let mut nominal = builtin::find("cmm-lift").unwrap().build().unwrap().description;
    let mut check = recipe("cmm-lift-worn-check");
    check.truth.t_end_s = 8.0;
    check.truth.lifts.truncate(1);
    let telemetry = check.make(&nominal).unwrap().telemetry;
    nominal.sensors[0].noise_sd = Some(0.8);
    let options = CalibrationOptions {
        parameters: vec!["sensors.p-lift-a.offset".into()],
        ..CalibrationOptions::default()
    };
    let cal = calibrate(&nominal, &[("short".into(), telemetry)], &options).unwrap();
    let fit = |c: &str| cal.channels.iter().find(|f| f.channel == c).unwrap().noise_sd;
    assert_eq!(fit("p_lift_a_bar"), 0.8);
    // the other channels keep the estimate from the data (0.5 bar of noise)
    assert!((fit("p_lift_b_bar") - 0.5).abs() < 0.05, "{}", fit("p_lift_b_bar"));
    nominal.sensors[0].noise_sd = Some(-1.0);
    let err = Machine::build(nominal).unwrap_err().to_string();
    assert!(err.contains("p-lift-a") && err.contains("noise_sd"), "{err}");
}
