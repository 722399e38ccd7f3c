//! Payload estimation's cost: a 60 s cmm-lift duty cycle of ten lifts
//! (tests/field/cmm-lift-work-60s.toml: payloads from 0 to 120 % of the
//! rated cassette, 100 Hz, 0.5 bar and 0.05 mm of noise) run by the twin
//! with its lifts estimated from the chamber pressures and strokes, against
//! the plain run of the same telemetry at the file's payload (baseline, same
//! run). Target (issue "The twin follows the real machine"): at most 1.5x.
//! Also times the estimation alone (the force balance and the least squares).
//!
//! One run (test profile, `cargo bench --profile dev`, shared 2-core machine,
//! criterion medians of 10): plain run 1.682 s, run with estimation 2.404 s
//! (1.43x; the run itself takes 16 970 steps against 10 380, the pick-ups
//! and set-downs of the eight lifts and the two empty cycles ringing at the
//! empty arm's higher frequencies), estimation alone 0.260 s (0.15x). With
//! the structure solved at every 20 ms block instead of every 0.1 s the
//! estimation alone took 1.74 s against a 1.96 s plain run.

use criterion::{Criterion, criterion_group, criterion_main};
use hydrotwin_core::machine::builtin;
use hydrotwin_core::twin::payload::estimate_lifts;
use hydrotwin_core::twin::{FieldRecipe, RunOptions, run};
use std::hint::black_box;

fn payload(c: &mut Criterion) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/field/cmm-lift-work-60s.toml");
    let recipe = FieldRecipe::parse(&std::fs::read_to_string(path).expect("recipe")).expect("recipe");
    let nominal = builtin::find("cmm-lift").expect("cmm-lift").build().expect("build");
    let telemetry = recipe.make(&nominal.description).expect("truth").telemetry;
    let twin = |estimate: bool| {
        let mut m = builtin::find("cmm-lift").expect("cmm-lift").build().expect("build");
        m.payloads[0].estimate = estimate;
        m
    };
    let once = run(&mut twin(true), Some(&telemetry), &RunOptions::default(), &mut |_| {}).expect("run");
    eprintln!(
        "cmm-lift 60 s, estimated: {} lifts, {} steps; lifts {:?}",
        once.payloads[0].lifts.len(),
        once.report.steps,
        once.payloads[0]
            .lifts
            .iter()
            .map(|l| l.mass_kg.round())
            .collect::<Vec<_>>()
    );
    let mut g = c.benchmark_group("payload_estimation");
    g.sample_size(10);
    g.bench_function("baseline_plain_run_60s", |b| {
        b.iter(|| {
            run(
                &mut twin(false),
                Some(black_box(&telemetry)),
                &RunOptions::default(),
                &mut |_| {},
            )
            .expect("run")
        })
    });
    g.bench_function("run_with_estimation_60s", |b| {
        b.iter(|| {
            run(
                &mut twin(true),
                Some(black_box(&telemetry)),
                &RunOptions::default(),
                &mut |_| {},
            )
            .expect("run")
        })
    });
    let machine = twin(true);
    g.bench_function("estimation_alone_60s", |b| {
        b.iter(|| estimate_lifts(black_box(&machine), black_box(&telemetry), 0).expect("estimate"))
    });
    g.finish();
}

criterion_group!(benches, payload);
criterion_main!(benches);
