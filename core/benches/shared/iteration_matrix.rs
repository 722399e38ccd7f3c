//! Micro-benches shared by the machine benches: one assembly with the
//! iteration matrix (the baseline of their runs), one residual-only
//! assembly, one sparse LU factorisation and one solve, all at the machine's
//! initial state.

use std::hint::black_box;

use criterion::BenchmarkGroup;
use criterion::measurement::WallTime;
use hydrotwin_core::machine::Machine;
use hydrotwin_core::model::{Assembler, Coefficients};
use hydrotwin_core::solve::SparseLu;
use hydrotwin_core::twin::initial_state;

/// Adds `baseline_one_assembly`, `one_residual_assembly`,
/// `lu_factorize_sparse` and `lu_solve_sparse` for `m` to the group.
pub fn bench_assembly_and_lu(g: &mut BenchmarkGroup<'_, WallTime>, m: &Machine) {
    let s0 = initial_state(m).expect("initial state").state;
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
    asm.assemble(&m.model, 0.1, &u, &v, &a, Some(&coeffs));
    let mut sparse = SparseLu::new(asm.pattern().symbolic()).expect("analysis");
    g.bench_function("lu_factorize_sparse", |b| {
        b.iter(|| sparse.factorize(black_box(asm.matrix())).expect("factorisation"))
    });
    let rhs: Vec<f64> = asm.residual().to_vec();
    let mut x = rhs.clone();
    g.bench_function("lu_solve_sparse", |b| {
        b.iter(|| {
            x.copy_from_slice(&rhs);
            sparse.solve_in_place(black_box(&mut x))
        })
    });
}
