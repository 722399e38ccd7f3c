//! Cost of the energy balance on the built-in `cmm-lift` 2.5 s valve cycle:
//! the run pipeline without it (the baseline) and with
//! `RunOptions::energy_balance` (the energy outputs of every element at
//! every accepted step, trapezoidal integration), in the same run. Prints
//! the balance once.

use criterion::{Criterion, criterion_group, criterion_main};
use hydrotwin_core::machine::builtin;
use hydrotwin_core::twin::{RunOptions, run};
use std::hint::black_box;

fn energy_balance(c: &mut Criterion) {
    let machine = builtin::find("cmm-lift").expect("built-in");
    let metered = RunOptions {
        energy_balance: true,
        ..RunOptions::default()
    };
    let mut m = machine.build().expect("machine");
    let out = run(&mut m, None, &metered, &mut |_| {}).expect("run");
    let b = out.energy_balance.expect("balance");
    eprintln!(
        "cmm-lift 2.5 s: {} steps, supplied {:.1} J, losses {:.1} J, fluid {:.2} J, mechanical {:.2} J, \
         closure {:.3e} of supplied",
        b.samples,
        b.supplied_j,
        b.losses_j,
        b.fluid_j,
        b.mechanical_j(),
        b.relative_closure()
    );
    let mut g = c.benchmark_group("energy_balance");
    g.sample_size(10);
    for (label, options) in [
        ("baseline_valve_cycle", RunOptions::default()),
        ("metered_valve_cycle", metered),
    ] {
        g.bench_function(label, |bench| {
            bench.iter(|| {
                let mut m = machine.build().expect("machine");
                run(black_box(&mut m), None, &options, &mut |_| {}).expect("run")
            })
        });
    }
    g.finish();
}

criterion_group!(benches, energy_balance);
criterion_main!(benches);
