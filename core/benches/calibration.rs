//! Calibration's cost: the worn cmm-lift's 60 s training duty cycle
//! (tests/field/cmm-lift-worn-train.toml: ten lifts, 100 Hz, 0.5 bar and
//! 0.05 mm of noise) calibrated from the nominal file for seven parameters
//! (bulk modulus, Coulomb friction, valve discharge coefficient, two line
//! loss factors, two pressure offsets), and the aerated one's
//! (tests/field/cmm-lift-air-train.toml, the same lifts) for the four the
//! target names (air fraction, oil modulus, two offsets), each with every
//! lift's mass and times estimated jointly (27 more),
//! against one plain run of the same telemetry with the nominal file
//! (baseline, same process). Target (issue "The twin follows the real
//! machine", 2 of 2): under 20 plain-run equivalents of wall time.
//!
//! Measured (release, the 2 cores otherwise idle): worn case 13.2
//! plain-run equivalents (19.1 s against a plain run of 1.45 s; 5
//! iterations, 6 runs), aerated case 19.8 (23.0 s against 1.16 s; 5
//! iterations, 8 runs). With two other builds on the cores: 13.0 and 27.8
//! (64.7 s against 2.32 s: the plain run and the calibration meet different
//! loads). Before the trust-region damping,
//! the air fraction's start at 0.1 % and the dormant sensitivities, the
//! aerated case took 73.7 (11 iterations, 21 runs, half of them rejected
//! trials, six iterations creeping up from zero air) and the worn case 12.4.
//! Each run with its 27 to 31 sensitivities costs 2.5 to 3 plain runs: the
//! products of the element matrices with every sensitivity, the solves and
//! one factorisation per accepted step. With the four parameters the target
//! names, on the worn truth that differs in seven, an earlier measurement
//! took 10.7 equivalents but ended biased (friction on its bound), which is
//! why the bench fits all seven there.
//!
//! A calibration takes tens of seconds, so this harness times medians of a
//! few repetitions itself instead of criterion's ten samples: baseline 5
//! runs, calibration 3. `cargo bench -p hydrotwin-core --bench calibration`.

use std::time::Instant;

use hydrotwin_core::machine::builtin;
use hydrotwin_core::twin::calibration::{CalibrationOptions, calibrate};
use hydrotwin_core::twin::{FieldRecipe, RunOptions, run};

fn median(mut x: Vec<f64>) -> f64 {
    x.sort_by(f64::total_cmp);
    x[x.len() / 2]
}

/// The worn machine's seven parameters (every one it differs in or could be
/// confused with).
const WORN: &[&str] = &[
    "fluid.bulk_modulus_mpa",
    "cylinders.lift-cylinder.friction.coulomb_n",
    "hydraulics.components.valve.discharge_coefficient",
    "hydraulics.components.line-3.loss_factor",
    "hydraulics.components.line-2.loss_factor",
    "sensors.p-lift-a.offset",
    "sensors.p-lift-b.offset",
];

/// The aerated machine's four: air fraction, oil modulus, both offsets.
const AERATED: &[&str] = &[
    "fluid.air_fraction",
    "fluid.bulk_modulus_mpa",
    "sensors.p-lift-a.offset",
    "sensors.p-lift-b.offset",
];

fn main() {
    for (recipe, parameters) in [("cmm-lift-worn-train", WORN), ("cmm-lift-air-train", AERATED)] {
        measure(recipe, parameters);
    }
}

/// Times plain runs (5) and calibrations (3) of `recipe`'s telemetry.
fn measure(recipe_name: &str, parameters: &[&str]) {
    let path = format!("{}/../tests/field/{recipe_name}.toml", env!("CARGO_MANIFEST_DIR"));
    let recipe = FieldRecipe::parse(&std::fs::read_to_string(path).expect("recipe")).expect("recipe");
    let nominal = builtin::find("cmm-lift").expect("cmm-lift").build().expect("build");
    let telemetry = recipe.make(&nominal.description).expect("truth").telemetry;
    let plain: Vec<f64> = (0..5)
        .map(|_| {
            let mut m = builtin::find("cmm-lift").expect("cmm-lift").build().expect("build");
            let t = Instant::now();
            run(&mut m, Some(&telemetry), &RunOptions::default(), &mut |_| {}).expect("run");
            t.elapsed().as_secs_f64()
        })
        .collect();
    let options = CalibrationOptions {
        parameters: parameters.iter().map(|p| p.to_string()).collect(),
        ..CalibrationOptions::default()
    };
    let duties = [(recipe_name.to_string(), telemetry.clone())];
    let mut report = None;
    let cal: Vec<f64> = (0..3)
        .map(|_| {
            let t = Instant::now();
            let c = calibrate(&nominal.description, &duties, &options).expect("calibration");
            let s = t.elapsed().as_secs_f64();
            report = Some(c);
            s
        })
        .collect();
    let c = report.expect("a calibration");
    let (p, k) = (median(plain), median(cal));
    println!("{recipe_name}: baseline plain run: median {p:.3} s");
    println!(
        "{recipe_name}: calibration ({} parameters, {} lifts jointly): median {k:.3} s, {:.1} plain-run equivalents; {} iterations, {} runs",
        c.parameters.len(),
        c.lifts.len(),
        k / p,
        c.iterations,
        c.runs
    );
    for e in &c.parameters {
        println!("  {}: {:.6} +- {:.2e}", e.path, e.estimate, e.standard_error);
    }
}
