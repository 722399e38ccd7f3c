//! Built-in `cmm-lift` (seed 000 ch. 3: beam model, 9000 kg cassette,
//! hydraulic lift cylinder on the Figure 17 circuit): the 2.5 s valve cycle
//! through the run pipeline (initial state, time integration at the
//! machine's default tolerances, 10 ms output rows with hot-spot stresses)
//! and, for comparison in the same run, the same cycle with the lift
//! cylinder as a length-controlled rod (`cmm-lift-rod-linear`) and one
//! residual + iteration-matrix assembly of the hydraulic model (the
//! baseline) and one residual-only assembly. Prints the
//! solver's work counters once; the real-time factor is 2.5 s over the
//! median.

use criterion::{Criterion, criterion_group, criterion_main};
use hydrotwin_core::machine::builtin;
use hydrotwin_core::model::{Assembler, Coefficients};
use hydrotwin_core::twin::{RunOptions, initial_state, run};
use std::hint::black_box;

fn cmm_lift(c: &mut Criterion) {
    for name in ["cmm-lift", "cmm-lift-rod-linear"] {
        let mut m = builtin::find(name).expect("built-in").build().expect("machine");
        let out = run(&mut m, None, &RunOptions::default(), &mut |_| {}).expect("run");
        let r = out.report;
        eprintln!(
            "{name} 2.5 s: {} unknowns, steps {}, rejected {}, Newton iterations {}, factorizations {}, \
             residual evaluations {}, static Newton iterations {}",
            m.model.len(),
            r.steps,
            r.rejected_steps,
            r.newton_iterations,
            r.factorizations,
            r.residual_evaluations,
            out.static_newton_iterations
        );
    }
    let mut g = c.benchmark_group("cmm_lift");
    g.sample_size(10);
    for name in ["cmm-lift", "cmm-lift-rod-linear"] {
        let machine = builtin::find(name).expect("built-in");
        g.bench_function(format!("{name}_valve_cycle_2.5s"), |b| {
            b.iter(|| {
                let mut m = machine.build().expect("machine");
                run(black_box(&mut m), None, &RunOptions::default(), &mut |_| {}).expect("run")
            })
        });
    }
    let m = builtin::find("cmm-lift").expect("built-in").build().expect("machine");
    let s0 = initial_state(&m).expect("initial state").state;
    let mut asm = Assembler::new(&m.model, true);
    let n = m.model.len();
    let coeffs = Coefficients::uniform(n, 1.0, 1e3, 1e5);
    let (u, v, a) = (s0.u.clone(), vec![0.0; n], vec![0.0; n]);
    g.bench_function("baseline_one_assembly", |b| {
        b.iter(|| asm.assemble(black_box(&m.model), 0.1, &u, &v, &a, Some(&coeffs)))
    });
    g.bench_function("one_residual_assembly", |b| {
        b.iter(|| asm.assemble(black_box(&m.model), 0.1, &u, &v, &a, None))
    });
    g.finish();
}

criterion_group!(benches, cmm_lift);
criterion_main!(benches);
