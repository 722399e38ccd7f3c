//! Built-in `forwarder-loader` (seed 003: slew, lift, four-bar tilt,
//! telescopic extensions, four proportional valves with spool dynamics and
//! Padé delays, hoses as lines): its 20 s joystick duty cycle through the
//! run pipeline (initial state, time integration at the machine's default
//! tolerances, 10 ms output rows with hot-spot stresses). The seed ran this
//! machine at a fixed 1 ms step to keep up with real time; the real-time
//! factor is 20 s over the median. Baseline in the same run: one residual +
//! iteration-matrix assembly. Prints the solver's work counters once.

use criterion::{Criterion, criterion_group, criterion_main};
use hydrotwin_core::machine::builtin;
use hydrotwin_core::model::{Assembler, Coefficients};
use hydrotwin_core::twin::{RunOptions, initial_state, run};
use std::hint::black_box;

fn forwarder_loader(c: &mut Criterion) {
    let machine = builtin::find("forwarder-loader").expect("built-in");
    let mut m = machine.build().expect("machine");
    let out = run(&mut m, None, &RunOptions::default(), &mut |_| {}).expect("run");
    let r = out.report;
    eprintln!(
        "forwarder-loader 20 s: {} unknowns, steps {}, rejected {}, Newton iterations {}, factorizations {}, \
         residual evaluations {}, static Newton iterations {}",
        m.model.len(),
        r.steps,
        r.rejected_steps,
        r.newton_iterations,
        r.factorizations,
        r.residual_evaluations,
        out.static_newton_iterations
    );
    let mut g = c.benchmark_group("forwarder_loader");
    g.sample_size(10);
    g.bench_function("joystick_duty_cycle_20s", |b| {
        b.iter(|| {
            let mut m = machine.build().expect("machine");
            run(black_box(&mut m), None, &RunOptions::default(), &mut |_| {}).expect("run")
        })
    });
    let m = machine.build().expect("machine");
    let s0 = initial_state(&m).expect("initial state").state;
    let mut asm = Assembler::new(&m.model, true);
    let n = m.model.len();
    let coeffs = Coefficients::uniform(n, 1.0, 1e3, 1e5);
    let (u, v, a) = (s0.u.clone(), vec![0.0; n], vec![0.0; n]);
    g.bench_function("baseline_one_assembly", |b| {
        b.iter(|| asm.assemble(black_box(&m.model), 0.1, &u, &v, &a, Some(&coeffs)))
    });
    g.finish();
}

criterion_group!(benches, forwarder_loader);
criterion_main!(benches);
