//! The ASTM E1049-85 block stack push with a branch-free first closure, kept
//! as the measured alternative to `fatigue::rainflow::push_reversals`: the
//! candidate cycle (the top two reversals) is written to a cycle buffer
//! unconditionally and the buffer cursor, the stack depth and the range Y
//! advance by mask blends; only a second closure (about 9 % of reversals),
//! and a stack of fewer than three entries below the top, take an ordinary
//! loop. The buffered cycles go to the sink after every run of [`RUN`]
//! reversals, in counting order.

use hydrotwin_core::fatigue::{Cycle, CycleSink, Reversal, push_reversal};

/// Reversals per run between two deliveries of the buffered cycles.
const RUN: usize = 256;

/// Bits of a range |a - b|: for non-negative floats the integer order is
/// the float order, so the closure test is an integer compare.
#[inline(always)]
fn range_bits(a: f64, b: f64) -> u64 {
    (a - b).abs().to_bits()
}

/// Stack state carried from one run to the next.
#[derive(Clone, Copy)]
struct Top {
    /// Entries below the top in the stack slice.
    depth: usize,
    /// The top reversal (not stored in the slice).
    top: Reversal,
    /// |top - slice[depth - 1]| as bits.
    y: u64,
    /// Cycles buffered so far in this run.
    cycles: usize,
    /// Half cycles buffered so far in this run (their buffer positions).
    halves: usize,
}

/// Buffers for the cycles of one run: the two reversals of each cycle, and
/// the positions of the half cycles among them.
#[derive(Default)]
pub struct CycleBuffer {
    pairs: Vec<[Reversal; 2]>,
    halves: Vec<u32>,
}

/// ASTM steps 4-5 with `at.top` on top of `stack[..at.depth]`: closes every
/// range it can, into the buffers (room is ensured by the caller).
#[inline(always)]
fn close_all(stack: &mut [Reversal], at: &mut Top, pairs: &mut [[Reversal; 2]], halves: &mut [u32]) {
    let top = at.top;
    let mut n = at.depth;
    while n >= 2 {
        let (p, q) = (stack[n - 2], stack[n - 1]);
        if range_bits(top.value, q.value) < range_bits(q.value, p.value) {
            break;
        }
        pairs[at.cycles] = [p, q];
        if n == 2 {
            // Y contains the starting point: half cycle, S moves to q.
            halves[at.halves] = at.cycles as u32;
            at.halves += 1;
            stack[0] = q;
            n = 1;
        } else {
            n -= 2;
        }
        at.cycles += 1;
    }
    at.depth = n;
    at.y = range_bits(top.value, stack[n - 1].value);
}

/// One run of reversals: the first closure check of each is branch-free.
#[inline(always)]
fn push_run(stack: &mut [Reversal], run: &[Reversal], at: &mut Top, pairs: &mut [[Reversal; 2]], halves: &mut [u32]) {
    let Top {
        mut depth,
        mut top,
        mut y,
        mut cycles,
        ..
    } = *at;
    let mut i = 0;
    while i < run.len() {
        let mut slow = false;
        while let Some(&r) = run.get(i) {
            i += 1;
            if depth < 3 {
                stack[depth] = top;
                depth += 1;
                top = r;
                slow = true;
                break;
            }
            let x = range_bits(r.value, top.value);
            // All ones when X < Y (nothing closes), zero when X >= Y.
            let keep = (x.wrapping_sub(y) as i64 >> 63) as u64;
            let window = &mut stack[depth - 3..][..4];
            let (d, c, a) = (window[0], window[1], window[2]);
            window[3] = top;
            pairs[cycles] = [a, top];
            cycles += (!keep & 1) as usize;
            let rc = range_bits(r.value, c.value);
            let dc = range_bits(c.value, d.value);
            y = (x & keep) | (rc & !keep);
            depth = depth.wrapping_sub(1).wrapping_add((keep & 2) as usize);
            top = r;
            // After a closure, does r close the range c-d below it too?
            if y >= dc | keep {
                slow = true;
                break;
            }
        }
        if slow {
            at.depth = depth;
            at.top = top;
            at.cycles = cycles;
            close_all(stack, at, pairs, halves);
            depth = at.depth;
            y = at.y;
            cycles = at.cycles;
        }
    }
    *at = Top {
        depth,
        top,
        y,
        cycles,
        halves: at.halves,
    };
}

/// Sends the buffered cycles to the sink in counting order.
#[inline(always)]
fn deliver<S: CycleSink + ?Sized>(pairs: &[[Reversal; 2]], halves: &[u32], sink: &mut S) {
    let mut from = 0;
    for &h in halves {
        let h = h as usize;
        for p in &pairs[from..h] {
            sink.cycle(&Cycle::between(p[0], p[1], 1.0));
        }
        sink.cycle(&Cycle::between(pairs[h][0], pairs[h][1], 0.5));
        from = h + 1;
    }
    for p in &pairs[from..] {
        sink.cycle(&Cycle::between(p[0], p[1], 1.0));
    }
}

/// Same contract as `push_reversals`: the cycles, order and stack of pushing
/// the reversals one at a time.
pub fn push_reversals_branch_free<S: CycleSink + ?Sized>(
    stack: &mut Vec<Reversal>,
    reversals: &[Reversal],
    sink: &mut S,
    buffer: &mut CycleBuffer,
) {
    let mut rest = reversals;
    while stack.len() < 2 {
        let Some((&r, tail)) = rest.split_first() else {
            return;
        };
        push_reversal(stack, r, sink);
        rest = tail;
    }
    let Some(top) = stack.pop() else { return };
    let depth = stack.len();
    stack.resize(depth + rest.len() + 2, Reversal::default());
    let slice = &mut stack[..];
    let mut at = Top {
        depth,
        top,
        y: range_bits(top.value, slice[depth - 1].value),
        cycles: 0,
        halves: 0,
    };
    for run in rest.chunks(RUN) {
        // A run closes at most one range per entry it can reach.
        let room = at.depth + run.len() + 1;
        if buffer.pairs.len() < room {
            buffer.pairs.resize(room, [Reversal::default(); 2]);
            buffer.halves.resize(room, 0);
        }
        at.cycles = 0;
        at.halves = 0;
        push_run(slice, run, &mut at, &mut buffer.pairs, &mut buffer.halves);
        deliver(&buffer.pairs[..at.cycles], &buffer.halves[..at.halves], sink);
    }
    stack.truncate(at.depth);
    stack.push(at.top);
}
