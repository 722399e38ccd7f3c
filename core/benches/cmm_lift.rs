//! Built-in `cmm-lift` (seed 000 ch. 3: beam model, 9000 kg cassette,
//! hydraulic lift cylinder on the Figure 17 circuit): the 2.5 s valve cycle
//! through the run pipeline (initial state, time integration at the
//! machine's default tolerances, 10 ms output rows with hot-spot stresses)
//! and, for comparison in the same run, the same cycle with the lift
//! cylinder as a length-controlled rod (`cmm-lift-rod-linear`), a 60 s duty
//! cycle driven by 100 Hz valve-command telemetry (the
//! `tests/data/cmm-lift-duty-1.csv` profile repeated 40 times), one
//! residual + iteration-matrix assembly (the baseline), one residual-only
//! assembly, and one sparse LU factorisation and solve of the iteration
//! matrix. Prints the solver's work counters of each run once and its median
//! CPU time (thread CPU time, so the figure holds on a shared machine); the
//! real-time factor is the simulated time over the median.

use criterion::{Criterion, criterion_group, criterion_main};
use hydrotwin_core::machine::builtin;
use hydrotwin_core::twin::{Channel, DutyCycle, RunOptions, RunOutput, run};
use std::hint::black_box;

#[path = "shared/iteration_matrix.rs"]
mod iteration_matrix;

/// Repetitions of the 1.5 s telemetry profile in the long duty cycle.
const REPEATS: usize = 40;

/// The valve command of `cmm-lift-duty-1.csv` (100 Hz, 1.5 s) repeated
/// [`REPEATS`] times: a 60 s duty cycle.
fn long_duty_cycle() -> DutyCycle {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/data/cmm-lift-duty-1.csv");
    let text = std::fs::read_to_string(path).expect("telemetry file");
    let profile: Vec<f64> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).expect("spool column").parse().expect("number"))
        .collect();
    // the last sample (t = 1.5 s) is the first of the next repetition
    let period = profile.len() - 1;
    let values: Vec<f64> = (0..=REPEATS * period).map(|k| profile[k % period]).collect();
    DutyCycle {
        time_s: (0..values.len()).map(|k| k as f64 * 0.01).collect(),
        channels: vec![Channel {
            name: "spool_lift_pct".into(),
            values,
        }],
    }
}

/// CPU time of the calling thread, s (`/proc/thread-self/schedstat`, ns):
/// on a shared machine it measures the work of one core, where wall time
/// also counts the time other processes hold the core.
fn thread_cpu_s() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = text.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}

/// Median CPU time of `runs` calls of `f`, s.
fn median_cpu_s(runs: usize, mut f: impl FnMut()) -> Option<f64> {
    let mut times = Vec::with_capacity(runs);
    for _ in 0..runs {
        let t0 = thread_cpu_s()?;
        f();
        times.push(thread_cpu_s()? - t0);
    }
    times.sort_by(f64::total_cmp);
    Some(times[runs / 2])
}

/// Prints the counters of one run and the median CPU time of `runs` more
/// with the real-time factor `simulated / cpu`.
fn report_cpu(label: &str, runs: usize, mut one: impl FnMut() -> (usize, RunOutput)) {
    let (unknowns, out) = one();
    report(label, unknowns, &out);
    let simulated = out.time_s.last().copied().unwrap_or(0.0);
    if let Some(cpu) = median_cpu_s(runs, || {
        black_box(one());
    }) {
        eprintln!(
            "{label}: median CPU time {:.1} ms over {runs} runs, {:.1}x real time",
            cpu * 1e3,
            simulated / cpu
        );
    }
}

fn report(label: &str, unknowns: usize, out: &RunOutput) {
    let r = &out.report;
    eprintln!(
        "{label}: {unknowns} unknowns, steps {}, rejected {}, Newton iterations {}, factorizations {}, \
         residual evaluations {}, static Newton iterations {}, wall {:.3} s",
        r.steps,
        r.rejected_steps,
        r.newton_iterations,
        r.factorizations,
        r.residual_evaluations,
        out.static_newton_iterations,
        out.wall_time_s
    );
}

fn cmm_lift(c: &mut Criterion) {
    let mut g = c.benchmark_group("cmm_lift");
    g.sample_size(10);
    for name in ["cmm-lift", "cmm-lift-rod-linear"] {
        let machine = builtin::find(name).expect("built-in");
        let mut reported = false;
        g.bench_function(format!("{name}_valve_cycle_2.5s"), |b| {
            if !std::mem::replace(&mut reported, true) {
                report_cpu(&format!("{name} 2.5 s"), 9, || {
                    let mut m = machine.build().expect("machine");
                    let out = run(&mut m, None, &RunOptions::default(), &mut |_| {}).expect("run");
                    (m.model.len(), out)
                });
            }
            b.iter(|| {
                let mut m = machine.build().expect("machine");
                run(black_box(&mut m), None, &RunOptions::default(), &mut |_| {}).expect("run")
            })
        });
    }
    let m = builtin::find("cmm-lift").expect("built-in").build().expect("machine");
    iteration_matrix::bench_assembly_and_lu(&mut g, &m);
    g.finish();

    let mut g = c.benchmark_group("cmm_lift_long");
    g.sample_size(10);
    g.measurement_time(std::time::Duration::from_secs(1));
    let machine = builtin::find("cmm-lift").expect("built-in");
    let duty = long_duty_cycle();
    let mut reported = false;
    g.bench_function("cmm-lift_duty_cycle_60s", |b| {
        if !std::mem::replace(&mut reported, true) {
            report_cpu("cmm-lift 60 s duty cycle", 3, || {
                let mut m = machine.build().expect("machine");
                let out = run(&mut m, Some(&duty), &RunOptions::default(), &mut |_| {}).expect("run");
                (m.model.len(), out)
            });
        }
        b.iter(|| {
            let mut m = machine.build().expect("machine");
            run(black_box(&mut m), Some(&duty), &RunOptions::default(), &mut |_| {}).expect("run")
        })
    });
    g.finish();
}

criterion_group!(benches, cmm_lift);
criterion_main!(benches);
