//! Built-in `forwarder-loader` (seed 003: slew, lift, four-bar tilt,
//! telescopic extensions, four proportional valves with spool dynamics and
//! Padé delays, hoses as lines): its 20 s smoothstep joystick scenario and
//! the 20 s recorded joystick duty cycle `tests/data/forwarder-loader-duty-1.csv`
//! (the same moves with linear ramps sampled every 10 ms) through the run
//! pipeline (initial state, time integration at the machine's default
//! tolerances, 10 ms output rows with hot-spot stresses). The seed ran this
//! machine at a fixed 1 ms step to keep up with real time; the real-time
//! factor is 20 s over the median. Baseline in the same run: one residual +
//! iteration-matrix assembly. Prints the solver's work counters of both
//! runs once. With LuGre friction on the slew pair (docs/forwarder-loader.md,
//! "Slew friction") the scenario takes 2928 steps (60 rejected); with the
//! memoryless tanh law on the slew the duty cycle took 110316 steps (21771
//! rejected, 335264 Newton iterations): a stick-slip chatter of the crank
//! pins.
//!
//! Sparse LU refactorised along kept pivots (`solve/linear.rs`; before:
//! a fresh partial-pivoting LU for every factorisation). Medians of one run
//! (bench profile, 2 shared cores, `uptime` load 1.5-2.6, the old and the
//! new binary alternated, second of two rounds; the first gave the same
//! ratios within 0.02):
//!
//! | | before | after | after / before |
//! |---|---|---|---|
//! | 20 s smoothstep scenario | 1.326 s (15.1x real time) | 1.107 s (18.1x) | 0.835 |
//! | 20 s recorded duty cycle | 2.063 s (9.7x real time) | 1.722 s (11.6x) | 0.835 |
//! | baseline: one assembly with matrix | 137.3 us | 138.1 us | 1.01 |
//! | residual-only assembly | 43.3 us | 44.5 us | 1.03 |
//! | sparse LU factorise (initial state) | 294.5 us | 84.5 us | 0.29 |
//! | sparse LU solve | 8.3 us | 8.1-14.0 us (two runs) | |
//!
//! Recorded duty cycle / baseline assembly: 15000 before, 12500 after.
//! Counters of the recorded duty cycle: before 4433 steps, 268 rejected,
//! 13013 Newton iterations, 2134 factorisations, 18306 residual
//! evaluations; after 4514 steps, 303 rejected, 13441 Newton iterations,
//! 2166 factorisations (about one in ten fresh, the others along kept
//! pivots, as estimated from a profile), 18853 residual evaluations (the kept pivots change the round-off,
//! and with it the step sequence). The scenario's counters are unchanged.
//! 1570 of the 4514 steps and 240 of the 303 rejections fall in 19-20 s
//! (slew, lift and tilt stopping together; the worst unknowns are at the
//! crank pins and the tilt and lift cylinder caps).

use criterion::{Criterion, criterion_group, criterion_main};
use hydrotwin_core::machine::builtin;
use hydrotwin_core::twin::{Channel, DutyCycle, RunOptions, RunOutput, run};
use std::hint::black_box;

#[path = "shared/iteration_matrix.rs"]
mod iteration_matrix;

/// The joystick channels of `forwarder-loader-duty-1.csv` (epoch times,
/// 100 Hz) as a duty cycle from t = 0; the sensor columns are left out.
fn recorded_duty_cycle() -> DutyCycle {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/data/forwarder-loader-duty-1.csv");
    let text = std::fs::read_to_string(path).expect("telemetry file");
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let mut duty = DutyCycle {
        time_s: Vec::new(),
        channels: header[1..5]
            .iter()
            .map(|name| Channel {
                name: (*name).into(),
                values: Vec::new(),
            })
            .collect(),
    };
    let mut t0 = None;
    for line in lines {
        let fields: Vec<&str> = line.split(',').collect();
        let t: f64 = fields[0].parse().expect("epoch time");
        let start = *t0.get_or_insert(t);
        // the service's rounding of epoch offsets to the microsecond
        duty.time_s.push(((t - start) * 1e6).round() / 1e6);
        for (channel, value) in duty.channels.iter_mut().zip(&fields[1..5]) {
            channel.values.push(value.parse().expect("joystick value"));
        }
    }
    duty
}

fn print_counters(what: &str, unknowns: usize, out: &RunOutput) {
    let r = &out.report;
    eprintln!(
        "forwarder-loader {what}: {unknowns} unknowns, steps {}, rejected {}, Newton iterations {}, \
         factorizations {}, residual evaluations {}, static Newton iterations {}",
        r.steps,
        r.rejected_steps,
        r.newton_iterations,
        r.factorizations,
        r.residual_evaluations,
        out.static_newton_iterations
    );
}

fn forwarder_loader(c: &mut Criterion) {
    let machine = builtin::find("forwarder-loader").expect("built-in");
    let duty = recorded_duty_cycle();
    let mut m = machine.build().expect("machine");
    let out = run(&mut m, None, &RunOptions::default(), &mut |_| {}).expect("run");
    print_counters("20 s scenario", m.model.len(), &out);
    let mut m = machine.build().expect("machine");
    let out = run(&mut m, Some(&duty), &RunOptions::default(), &mut |_| {}).expect("run");
    print_counters("20 s recorded duty cycle", m.model.len(), &out);

    let mut g = c.benchmark_group("forwarder_loader");
    g.sample_size(10);
    g.bench_function("joystick_duty_cycle_20s", |b| {
        b.iter(|| {
            let mut m = machine.build().expect("machine");
            run(black_box(&mut m), None, &RunOptions::default(), &mut |_| {}).expect("run")
        })
    });
    g.bench_function("recorded_duty_cycle_20s", |b| {
        b.iter(|| {
            let mut m = machine.build().expect("machine");
            run(black_box(&mut m), Some(&duty), &RunOptions::default(), &mut |_| {}).expect("run")
        })
    });
    let m = machine.build().expect("machine");
    iteration_matrix::bench_assembly_and_lu(&mut g, &m);
    g.finish();
}

criterion_group!(benches, forwarder_loader);
criterion_main!(benches);
