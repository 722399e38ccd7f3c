//! Rainflow throughput on a 10-million-sample random walk, from raw samples
//! (reversal extraction included), against a plain pass that sums the same
//! array, in the same run.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use hydrotwin_core::fatigue::counter::first_non_finite;
use hydrotwin_core::fatigue::rainflow::push_reversals;
use hydrotwin_core::fatigue::{Cycle, RainflowCounter, Reversal, ReversalDetector, extract_reversals};

const SAMPLES: usize = 10_000_000;

/// Random walk with uniform steps in [-1, 1) from a xorshift generator: fast
/// to generate, reproducible, and a reversal at about every second sample.
fn random_walk(n: usize) -> Vec<f64> {
    let mut state: u64 = 0x2545_f491_4f6c_dd1d;
    let mut x = 0.0;
    (0..n)
        .map(|_| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            x += (state >> 11) as f64 * (2.0 / (1u64 << 53) as f64) - 1.0;
            x
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let signal = random_walk(SAMPLES);
    let mut group = c.benchmark_group("rainflow_10M_random_walk");
    group.throughput(Throughput::Elements(SAMPLES as u64));
    group.sample_size(20);
    group.bench_function("sum_baseline", |b| b.iter(|| black_box(&signal).iter().sum::<f64>()));
    group.bench_function("count_from_raw_samples", |b| {
        b.iter(|| {
            let mut counter = RainflowCounter::new(0.0).expect("valid gate");
            let mut count = 0.0;
            let mut largest = 0.0f64;
            let mut sink = |c: &Cycle| {
                count += c.count;
                largest = largest.max(c.range);
            };
            counter.feed(black_box(&signal), &mut sink).expect("finite signal");
            counter.residue_cycles(&mut sink);
            black_box((count, largest))
        })
    });
    // The parts alone, to see where the time goes: the finiteness check that
    // `feed` runs over the whole chunk before counting any of it, ...
    group.bench_function("finite_check_only", |b| {
        b.iter(|| black_box(first_non_finite(black_box(&signal))))
    });
    // ... the reversal extraction, ...
    group.bench_function("reversal_extraction_only", |b| {
        let mut buf = vec![Reversal::default(); 4097];
        b.iter(|| {
            let mut d = ReversalDetector::new(0.0);
            let mut n = 0;
            for block in black_box(&signal).chunks(4096) {
                n += d.extract(block, &mut buf);
            }
            black_box(n)
        })
    });
    // The stack reduction part alone, over the reversals extracted beforehand
    // and pushed in blocks as the counter does.
    group.bench_function("stack_reduction_only", |b| {
        let reversals = extract_reversals(&signal, 0.0);
        b.iter(|| {
            let mut stack = Vec::new();
            let mut count = 0.0;
            let mut largest = 0.0f64;
            let mut sink = |c: &Cycle| {
                count += c.count;
                largest = largest.max(c.range);
            };
            for block in black_box(&reversals).chunks(1024) {
                push_reversals(&mut stack, block, &mut sink);
            }
            black_box((count, largest, stack.len()))
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
