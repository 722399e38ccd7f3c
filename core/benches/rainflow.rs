//! Rainflow throughput on a 10-million-sample random walk, from raw samples
//! (reversal extraction included), against a plain pass that sums the same
//! array, in the same run.
//!
//! Figures (criterion medians, all from one run, one thread; AMD EPYC (Zen 1)
//! 2-core VM shared with other work, load average 1.0 to 1.5):
//!
//! | bench                                      | median   | / sum | M samples/s |
//! |--------------------------------------------|----------|-------|-------------|
//! | sum_baseline                               | 11.27 ms | 1.0   | 887         |
//! | count_transactional (one pass)             | 43.02 ms | 3.82  | 232         |
//! | count_transactional_portable               | 52.79 ms | 4.68  | 189         |
//! | count_from_raw_samples (`feed`, two passes)| 59.74 ms | 5.30  | 167         |
//! | count_with_slice_stack                     | 66.24 ms | 5.88  | 151         |
//! | finite_check_only                          | 7.70 ms  | 0.68  | 1299        |
//! | reversal_extraction_only                   | 11.71 ms | 1.04  | 854         |
//! | reversal_extraction_checked                | 12.03 ms | 1.07  | 831         |
//! | reversal_extraction_only_portable          | 18.68 ms | 1.66  | 535         |
//! | reversal_extraction_checked_portable       | 21.87 ms | 1.94  | 457         |
//! | stack_reduction_only (slice stack)         | 46.19 ms | 4.10  | 5.0 M reversals |
//! | stack_reduction_branch_free_first_closure  | 39.49 ms | 3.50  | 5.0 M reversals |
//!
//! The run before (load 1.3 to 1.4): sum 10.94 ms, count_transactional 43.01
//! ms (3.93x, 233 M samples/s), portable 52.88 ms. Both targets are met: at
//! least 200 M samples/s and at most 4x the sum. The two `feed` benches hand
//! their cycles to a closure over two locals, which costs more per cycle than
//! the `Summary` struct of the others; `feed` also checks the whole chunk for
//! non-finite samples first, a separate memory-bound pass over the 80 MB.
//! `feed_transactional` keeps the same promise (an error leaves the sink as
//! it was) for sinks that can roll back (sums, lists): each 64-sample word is
//! checked as it is read and a late error rolls the sink back.
//!
//! How the count runs (gate 0): the word kernel builds a word's mask of
//! rising steps; the set-bit walk over its turns hands each reversal straight
//! to the stack push (`word_count`), so no reversal is written to a buffer and
//! read back; the push closes its first cycle branch-free (the candidate
//! cycle stored unconditionally, depth, cursor and range Y by mask blends),
//! and the cycles of each run of 8 words go to the sink after the run. Before
//! (extract a block into a buffer, then push the buffer) the same count took
//! 48.94 ms (4.38x the sum of that run, 204 M samples/s); in one probe (best
//! of 11 runs, alternated binaries) the fused walk took 45.0 ms against 49.4
//! ms, and one bounds check for the stack window in place of two took it to
//! 43.2 ms. Counted with valgrind's cachegrind on 2 M samples of the same
//! walk, the count now executes about 39 instructions per sample (47 before),
//! about 78 per reversal, at about 3.5 per clock on this 4-wide core, so it
//! is bound by the number of instructions. Cachegrind's branch simulation
//! counts 0.18 mispredictions per reversal: about half at the second closure
//! (9 % of reversals close two or more ranges, a coin toss each time), one
//! per word at the exit of the bit walk, one per two words at its first bit
//! (the pending extreme confirmed or not), the rest in the closing loop.
//!
//! Measured in this design and not kept (same cycles; probes best of 11 runs,
//! binaries alternated): the first reversal of a word by a select instead of
//! a branch (fewer instructions, no faster); the bit walk unrolled by two
//! (3 instructions fewer per reversal, 2 % slower); the half-cycle positions
//! pushed to a `Vec` (more instructions, no faster); the candidate cycle's
//! first reversal copied from the stack slot (2 % slower); the range as the
//! bits of the difference shifted left by one (the absolute value in one
//! shift, but the compiler then derived the closure mask twice: 5 % slower);
//! runs of 2 or 4 words (about 1 % slower; 16 the same as 8).
//!
//! The stack alone, over reversals extracted beforehand: the slice stack's
//! "does X >= Y close a cycle?" is a coin toss per reversal (60 % none, 31 %
//! one, 7.6 % two, 1 % three), so it pays about one misprediction every two
//! reversals; the branch-free first closure spends about 55 instructions per
//! reversal (loads of the three entries below the top, the pushed top and the
//! candidate cycle stored, depth and cursor by masks). Two independent stacks
//! interleaved in one loop (a probe in a standalone harness, best of 15 runs)
//! ran only 6 % faster than one. The cycles of a run go to the sink after
//! it, the full cycles between two half cycles in one tight loop; delivering
//! one cycle of the previous run per reversal, interleaved with the pushes,
//! which asked per cycle whether it was a half cycle, took 7 % longer in the
//! whole count (61.0 / 63.1 ms against 57.8 / 57.4 ms with the portable
//! extraction, runs alternated). Splitting a block into parts counted on
//! independent stacks and then reducing the residues does give the right
//! cycles in random trials, but not in counting order: with residue (0, 4)
//! before it, the part (1, 6, 2, 7) counted alone closes (6, 2) at 7 and
//! leaves (1, 7), whose merge with the residue closes (4, 1) after it; the
//! whole history closes (4, 1) at 6, before (6, 2).
//!
//! Also measured and not kept, for the stack over a buffer of reversals (same
//! cycles, order and stack, each against the kept step in the same run, some
//! in a standalone harness over the same 5 M reversals, best of 25 runs
//! there): skipping the reversals that cannot close anything. A reversal
//! whose range X_k to the one before is below X_(k-1) closes nothing (if the
//! one before closed nothing, Y = X_(k-1); if it closed cycles, its Y ends on
//! an entry beyond the one it was pushed on, so Y >= X_(k-1)), which leaves
//! half the reversals as plain pushes found from a precomputed bit mask. Both
//! a stack of links through the reversal buffer and an array stack with the
//! pushes between two such events copied in bulk came out slower (54 to 66
//! ms for the stack alone against 41 ms in the harness): the work per event
//! doubled and the mask pass alone cost 0.9x the sum. Also slower: a
//! fixed-size cycle buffer written through a mask (3 instructions fewer per
//! reversal, 2 % more time), stacks of positions into the reversal buffer,
//! fixed power-of-two stack arrays, `[f64; 2]` and `[u64; 2]` stack entries
//! (to move a reversal in one 16-byte store), the slow path out of line (8 %
//! slower), other run (128, 1024) and block (4096, 8192) sizes.
//!
//! The extraction alone costs about the sum, the word check as good as free
//! (earlier runs: 1.01x either way; the portable kernel 1.56x and 1.84x). Where
//! the CPU has AVX2 (detected at run time; `pulp`'s safe intrinsics; the
//! whole word loop compiled with AVX2), each group of four samples is one
//! subtraction of the four predecessors: one `movemask` of the differences
//! gives four bits of the falling mask, and `d == d + d` (unordered counts)
//! flags a repeat, a non-finite sample or an overflowing step, OR-ed into
//! one vector tested once per word, so checking adds no instruction. The
//! cache lines 256 samples ahead are prefetched: without that the same loop
//! took 14.7 ms (one earlier run, load 3.0); 128 and 512 to 1024 samples
//! ahead measured 2 % slower. With the set-bit walk replaced
//! by a popcount it takes 7.4 ms (one run), the memory-bound floor of
//! `finite_check_only`; the rest is the walk that writes the reversals, about
//! 5 M, each two 8-byte stores (value, index) on a core that retires one
//! store per cycle, plus one mispredicted loop exit per word. Run as a
//! closure handed to `pulp`, the word loop was not inlined into the AVX2
//! function and every intrinsic became a call (64.8 ms); it is now a `pulp`
//! operation whose `call` is `#[inline(always)]`.
//!
//! Tried and not kept: the funnel step. Below the top the stack's ranges
//! strictly decrease toward the top, and a closure removes two entries
//! without touching those below, so the j-th closure test of a new reversal
//! reads entries at places fixed before any closure; all three tests can be
//! made from the top and the five entries below it, loaded once, the closure
//! count is the leading run of trues, two candidate cycles are stored
//! unconditionally, and only three closures or fewer than five entries below
//! the top take the exact loop. Exact (same cycles, order and stack as single
//! pushes in proptests over walks with plateaus and 120-entry funnels), but
//! slower, in one run (load average 1.2 to 1.4): sum 11.15 ms; branch-free
//! first closure 43.19 ms (3.87x); funnel 58.63 ms (5.26x); the steps of
//! `feed_transactional` with each: 64.02 ms (156 M samples/s) and 79.05 ms
//! (127 M samples/s). It does not mispredict less: on this signal 7.2 % of
//! the reversals find fewer than five entries below the top and 1.1 % close
//! three or more, at most 8.3 % on the exact loop against 8.7 % or more (two
//! closures or more) in the first-closure step; and it does more per reversal
//! (five entries loaded, six subtractions, 64 bytes of candidate cycles, the
//! first test on the entry stored by the step before, forwarded on the depth
//! chain). Variants, each in its own run: the range compares as integer
//! compares of the bits become SSE2 32-bit-lane emulations (66.3 ms); the
//! five entries below the top carried in registers with masked selects by the
//! closure count spill (92.0 ms); only the entry below the top carried: 65.1
//! ms.
use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use hydrotwin_core::fatigue::buffered_stack::{CycleBuffer, push_reversals_branch_free};
use hydrotwin_core::fatigue::counter::first_non_finite;
use hydrotwin_core::fatigue::rainflow::push_reversals;
use hydrotwin_core::fatigue::{
    Cycle, CycleSink, RainflowCounter, Reversal, ReversalDetector, RollbackSink, WordKernel, extract_reversals,
};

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

/// The sink of every count below: total count and largest range. As a sum
/// it rolls back by a copy, so [`RainflowCounter::feed_transactional`] takes it.
#[derive(Default)]
struct Summary {
    count: f64,
    largest: f64,
}

impl CycleSink for Summary {
    #[inline(always)]
    fn cycle(&mut self, c: &Cycle) {
        self.count += c.count;
        self.largest = self.largest.max(c.range);
    }
}

impl RollbackSink for Summary {
    type Checkpoint = (f64, f64);

    fn checkpoint(&self) -> (f64, f64) {
        (self.count, self.largest)
    }

    fn roll_back(&mut self, (count, largest): (f64, f64)) {
        (self.count, self.largest) = (count, largest);
    }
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
    // One pass: each block checked for non-finite samples while in cache,
    // then counted; a rollback sink makes a late error undoable.
    // With the detected word kernel (AVX2 here) and with the portable one.
    for (name, kernel) in [
        ("count_transactional", WordKernel::detect()),
        ("count_transactional_portable", WordKernel::Portable),
    ] {
        group.bench_function(name, |b| {
            b.iter(|| {
                let mut counter = RainflowCounter::new(0.0).expect("valid gate").with_word_kernel(kernel);
                let mut sink = Summary::default();
                counter
                    .feed_transactional(black_box(&signal), &mut sink)
                    .expect("finite signal");
                counter.residue_cycles(&mut sink);
                black_box((sink.count, sink.largest))
            })
        });
    }
    // The counter's own steps with the slice stack in place of the buffered
    // branch-free one, to compare the two in the whole count.
    group.bench_function("count_with_slice_stack", |b| {
        let mut buf = vec![Reversal::default(); 2049];
        b.iter(|| {
            let mut count = 0.0;
            let mut largest = 0.0f64;
            let mut sink = |c: &Cycle| {
                count += c.count;
                largest = largest.max(c.range);
            };
            let signal = black_box(&signal);
            assert!(first_non_finite(signal).is_none());
            let mut d = ReversalDetector::new(0.0);
            let mut stack = Vec::with_capacity(64);
            for block in signal.chunks(2048) {
                let n = d.extract(block, &mut buf);
                push_reversals(&mut stack, &buf[..n], &mut sink);
            }
            black_box((count, largest, stack.len()))
        })
    });
    // The parts alone, to see where the time goes: the finiteness check that
    // `feed` runs over the whole chunk before counting any of it, ...
    group.bench_function("finite_check_only", |b| {
        b.iter(|| black_box(first_non_finite(black_box(&signal))))
    });
    // ... the reversal extraction, alone and checking each word as it reads
    // it (what `feed_transactional` runs), with the detected (AVX2) word
    // kernel and with the portable one, to compare the kernels in the same run.
    for (name, kernel, checked) in [
        ("reversal_extraction_only", WordKernel::detect(), false),
        ("reversal_extraction_checked", WordKernel::detect(), true),
        ("reversal_extraction_only_portable", WordKernel::Portable, false),
        ("reversal_extraction_checked_portable", WordKernel::Portable, true),
    ] {
        group.bench_function(name, |b| {
            let mut buf = vec![Reversal::default(); 4097];
            b.iter(|| {
                let mut d = ReversalDetector::new(0.0);
                let mut n = 0;
                for block in black_box(&signal).chunks(4096) {
                    n += if checked {
                        d.extract_checked_with(kernel, block, &mut buf).expect("finite signal")
                    } else {
                        d.extract_with(kernel, block, &mut buf)
                    };
                }
                black_box(n)
            })
        });
    }
    // The stack reduction part alone, over the reversals extracted beforehand
    // and pushed in blocks as the counter does.
    group.bench_function("stack_reduction_only", |b| {
        let reversals = extract_reversals(&signal, 0.0);
        b.iter(|| {
            let mut stack = Vec::new();
            let mut sink = Summary::default();
            for block in black_box(&reversals).chunks(1024) {
                push_reversals(&mut stack, block, &mut sink);
            }
            black_box((sink.count, sink.largest, stack.len()))
        })
    });
    // The measured alternative: branch-free first closure, cycles buffered
    // per run of reversals. Checked exact against the slice stack first.
    group.bench_function("stack_reduction_branch_free_first_closure", |b| {
        let reversals = extract_reversals(&signal, 0.0);
        let (mut stack, mut expected) = (Vec::new(), Vec::new());
        let (mut alternative_stack, mut got, mut buffer) = (Vec::new(), Vec::new(), CycleBuffer::default());
        for block in reversals[..200_000].chunks(1024) {
            push_reversals(&mut stack, block, &mut expected);
            push_reversals_branch_free(&mut alternative_stack, block, &mut got, &mut buffer);
        }
        assert!(
            got == expected && alternative_stack == stack,
            "branch-free stack differs"
        );
        b.iter(|| {
            let mut stack = Vec::new();
            let mut sink = Summary::default();
            for block in black_box(&reversals).chunks(1024) {
                push_reversals_branch_free(&mut stack, block, &mut sink, &mut buffer);
            }
            black_box((sink.count, sink.largest, stack.len()))
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
