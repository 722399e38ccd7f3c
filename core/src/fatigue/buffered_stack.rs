//! The ASTM E1049-85 block stack push with a branch-free first closure, used
//! by the streaming counter. The candidate cycle (the top two reversals) is
//! written to a cycle buffer unconditionally, and the buffer cursor, the
//! stack depth and the range Y advance by mask blends; only a second closure
//! (about 9 % of reversals), and a stack of fewer than three entries below
//! the top, take an ordinary loop. The reversals go in runs of [`RUN`]; the
//! cycles buffered in one run go to the sink, in counting order, after it:
//! the full cycles between two half cycles in one tight loop each, so the
//! delivery does not look up, per cycle, whether it is a half cycle.

use super::cycle::{Cycle, CycleSink, Reversal};
use super::rainflow::push_until_two_deep;

/// Reversals per run.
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

/// The cycles of one run before they go to the sink: the two reversals of
/// each cycle, and the positions of the half cycles among them.
#[derive(Debug, Clone, Default)]
pub struct CycleBuffer {
    pairs: Vec<[Reversal; 2]>,
    halves: Vec<u32>,
}

/// Hands the cycles of one run to the sink in counting order: `halves`
/// holds the buffer positions of its half cycles, in increasing order; every
/// other buffered cycle is a full one.
#[inline(always)]
fn deliver<S: CycleSink + ?Sized>(pairs: &[[Reversal; 2]], halves: &[u32], sink: &mut S) {
    let mut from = 0;
    for &h in halves {
        let h = h as usize;
        for p in &pairs[from..h] {
            sink.cycle(&Cycle::between(p[0], p[1], 1.0));
        }
        let p = &pairs[h];
        sink.cycle(&Cycle::between(p[0], p[1], 0.5));
        from = h + 1;
    }
    for p in &pairs[from..] {
        sink.cycle(&Cycle::between(p[0], p[1], 1.0));
    }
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
fn push_run(stack: &mut [Reversal], run: &[Reversal], at: &mut Top, cycles_out: &mut CycleBuffer) {
    let pairs = &mut cycles_out.pairs[..];
    let halves = &mut cycles_out.halves[..];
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

/// Same contract as [`super::rainflow::push_reversals`]: the cycles, order
/// and stack of pushing the reversals one at a time.
pub fn push_reversals_branch_free<S: CycleSink + ?Sized>(
    stack: &mut Vec<Reversal>,
    reversals: &[Reversal],
    sink: &mut S,
    buffer: &mut CycleBuffer,
) {
    let rest = push_until_two_deep(stack, reversals, sink);
    if rest.is_empty() {
        return;
    }
    let Some(top) = stack.pop() else { return };
    let depth = stack.len();
    stack.resize(depth + rest.len() + 2, Reversal::default());
    let (depth, top) = push_on_slice(stack, depth, top, rest, sink, buffer);
    stack.truncate(depth);
    stack.push(top);
}

/// The stack as the streaming counter holds it while it counts a chunk: the
/// entries `slots[..len]`, in a slice that only grows, so that no block of
/// reversals pays for making room (a `Vec` resized and truncated per block
/// writes every slot it adds).
#[derive(Debug, Clone, Default)]
pub struct WorkStack {
    slots: Vec<Reversal>,
    len: usize,
}

impl WorkStack {
    /// Starts from a saved stack (oldest first).
    pub fn load(&mut self, stack: &[Reversal]) {
        if self.slots.len() < stack.len() {
            self.slots.resize(stack.len(), Reversal::default());
        }
        self.slots[..stack.len()].copy_from_slice(stack);
        self.len = stack.len();
    }

    /// Writes the stack back (oldest first).
    pub fn store(&self, stack: &mut Vec<Reversal>) {
        stack.clear();
        stack.extend_from_slice(&self.slots[..self.len]);
    }

    /// [`push_reversals_branch_free`] on this stack: the same cycles, order
    /// and stack as pushing the reversals one at a time.
    pub fn push<S: CycleSink + ?Sized>(&mut self, reversals: &[Reversal], sink: &mut S, buffer: &mut CycleBuffer) {
        let mut rest = reversals;
        // Below two entries a push closes nothing (ASTM step 2 needs X and Y).
        while self.len < 2 {
            let Some((&r, tail)) = rest.split_first() else {
                return;
            };
            if self.slots.len() <= self.len {
                self.slots.resize(self.len + 1, Reversal::default());
            }
            self.slots[self.len] = r;
            self.len += 1;
            rest = tail;
        }
        let depth = self.len - 1;
        let top = self.slots[depth];
        let room = depth + rest.len() + 2;
        if self.slots.len() < room {
            self.slots.resize(room, Reversal::default());
        }
        let (depth, top) = push_on_slice(&mut self.slots, depth, top, rest, sink, buffer);
        self.slots[depth] = top;
        self.len = depth + 1;
    }
}

/// The runs of [`push_reversals_branch_free`] with `top` on top of
/// `slice[..depth]` (`depth >= 1`, `slice.len() >= depth + rest.len() + 2`);
/// returns the depth and top left.
#[inline(always)]
fn push_on_slice<S: CycleSink + ?Sized>(
    slice: &mut [Reversal],
    depth: usize,
    top: Reversal,
    rest: &[Reversal],
    sink: &mut S,
    buffer: &mut CycleBuffer,
) -> (usize, Reversal) {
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
        push_run(slice, run, &mut at, buffer);
        deliver(&buffer.pairs[..at.cycles], &buffer.halves[..at.halves], sink);
    }
    (at.depth, at.top)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fatigue::rainflow::{alternating_walk, push_reversal, reversals_of};

    /// The ASTM E1049-85 three-point count pushed one reversal at a time
    /// (`push_reversal`, checked against Table 4 in `rainflow`): cycles in
    /// counting order and the stack left.
    fn single_pushes(all: &[Reversal]) -> (Vec<Cycle>, Vec<Reversal>) {
        let mut stack = Vec::new();
        let mut cycles = Vec::new();
        for &r in all {
            push_reversal(&mut stack, r, &mut cycles);
        }
        (cycles, stack)
    }

    fn buffered_pushes(all: &[Reversal], block: usize) -> (Vec<Cycle>, Vec<Reversal>) {
        let mut stack = Vec::new();
        let mut cycles = Vec::new();
        let mut buffer = CycleBuffer::default();
        for run in all.chunks(block) {
            push_reversals_branch_free(&mut stack, run, &mut cycles, &mut buffer);
        }
        (cycles, stack)
    }

    /// Alternating peaks and valleys of pseudo-random height, longer than
    /// several runs: the buffered push gives exactly the cycles, order and
    /// stack of single pushes (ASTM E1049-85 steps 2-5), for blocks that
    /// end anywhere in a run.
    #[test]
    fn buffered_push_equals_single_pushes() {
        let values = alternating_walk(3000);
        let all = reversals_of(&values);
        let expected = single_pushes(&all);
        for block in [1, 2, 3, 7, 255, 256, 257, 1024, 3000] {
            assert_eq!(buffered_pushes(&all, block), expected, "blocks of {block}");
        }
    }

    /// The counter's work stack, loaded from a saved stack part way and fed
    /// in blocks that end anywhere in a run: the cycles, order and stack of
    /// single pushes (ASTM E1049-85 steps 2-5).
    #[test]
    fn work_stack_equals_single_pushes() {
        let all = reversals_of(&alternating_walk(3000));
        let expected = single_pushes(&all);
        for (split, block) in [(0, 1), (1, 7), (2, 256), (500, 257), (1999, 1024)] {
            let (mut cycles, stack) = single_pushes(&all[..split]);
            let mut work = WorkStack::default();
            work.load(&stack);
            let mut buffer = CycleBuffer::default();
            for run in all[split..].chunks(block) {
                work.push(run, &mut cycles, &mut buffer);
            }
            let mut stack = Vec::new();
            work.store(&mut stack);
            assert_eq!((cycles, stack), expected, "split {split}, blocks of {block}");
        }
    }

    /// Growing amplitudes 0, 1, -1, 2, -2, ... make every reversal close the
    /// range holding the starting point (ASTM half cycles, S moving on);
    /// shrinking ones then grow the stack deeper than a run and close it
    /// again in long cascades. Same cycles and stack as single pushes.
    #[test]
    fn half_cycles_and_deep_stacks_equal_single_pushes() {
        let growing = (0..600).map(|k| if k % 2 == 0 { f64::from(k) } else { -f64::from(k) });
        let shrinking = (0..900).rev().map(|k| {
            if k % 2 == 0 {
                0.5 * f64::from(k)
            } else {
                -0.5 * f64::from(k)
            }
        });
        let closing = [5000.0, -5000.0, 6000.0];
        let values: Vec<f64> = growing.chain(shrinking).chain(closing).collect();
        let all = reversals_of(&values);
        let expected = single_pushes(&all);
        assert!(expected.0.iter().filter(|c| c.count == 0.5).count() > 500);
        for block in [1, 5, 256, 700, all.len()] {
            assert_eq!(buffered_pushes(&all, block), expected, "blocks of {block}");
        }
    }
}
