//! The ASTM E1049-85 stack push with a branch-free first closure, used by
//! the streaming counter. The candidate cycle (the top two reversals) is
//! written to a cycle buffer unconditionally, and the buffer cursor, the
//! stack depth and the range Y advance by mask blends; only a second closure
//! (about 9 % of reversals), and a stack of fewer than three entries below
//! the top, take an ordinary loop. Reversals go in runs ([`OpenRun`]); the
//! cycles buffered in one run go to the sink, in counting order, after it:
//! the full cycles between two half cycles in one tight loop each, so the
//! delivery does not look up, per cycle, whether it is a half cycle. The
//! ungated count pushes each reversal as the extraction's bit walk finds it
//! ([`super::word_count`]); [`push_reversals_branch_free`] pushes a buffer
//! of reversals extracted beforehand (the gated count, the first block).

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
        let below = &stack[..n];
        let (p, q) = (below[n - 2], below[n - 1]);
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

/// A run of reversals being pushed: the stack slice, the run's cycle
/// buffers, and the depth, top, range Y and buffer cursors in locals.
pub(crate) struct OpenRun<'a> {
    stack: &'a mut [Reversal],
    pairs: &'a mut [[Reversal; 2]],
    halves: &'a mut [u32],
    at: Top,
    /// The entry count to write back to, for a run opened on a [`WorkStack`].
    len: Option<&'a mut usize>,
}

impl OpenRun<'_> {
    /// Pushes one reversal (ASTM steps 2-5): the first closure check is
    /// branch-free; a second closure, and a stack of fewer than three entries
    /// below the top, take [`close_all`]. The caller keeps room for one more
    /// entry and one more cycle per push.
    #[inline(always)]
    pub(crate) fn push(&mut self, r: Reversal) {
        let Top {
            depth, top, y, cycles, ..
        } = self.at;
        if depth < 3 {
            self.stack[depth] = top;
            self.at.depth = depth + 1;
            self.at.top = r;
            close_all(self.stack, &mut self.at, self.pairs, self.halves);
            return;
        }
        let x = range_bits(r.value, top.value);
        // All ones when X < Y (nothing closes), zero when X >= Y.
        let keep = (x.wrapping_sub(y) as i64 >> 63) as u64;
        // One bounds check: the slice up to the top's slot, then its last four.
        let below = &mut self.stack[..=depth];
        let window = &mut below[depth - 3..];
        let (d, c, a) = (window[0], window[1], window[2]);
        window[3] = top;
        self.pairs[cycles] = [a, top];
        let rc = range_bits(r.value, c.value);
        let dc = range_bits(c.value, d.value);
        let y = (x & keep) | (rc & !keep);
        self.at.cycles = cycles + (!keep & 1) as usize;
        self.at.y = y;
        self.at.depth = depth.wrapping_sub(1).wrapping_add((keep & 2) as usize);
        self.at.top = r;
        // After a closure, does r close the range c-d below it too?
        if y >= dc | keep {
            close_all(self.stack, &mut self.at, self.pairs, self.halves);
        }
    }

    /// Ends a run opened by [`WorkStack::open_run`]: the top goes back on the
    /// stack and the run's cycles to the sink, in counting order.
    #[inline(always)]
    pub(crate) fn finish<S: CycleSink + ?Sized>(self, sink: &mut S) {
        let Top {
            depth,
            top,
            cycles,
            halves,
            ..
        } = self.at;
        self.stack[depth] = top;
        if let Some(len) = self.len {
            *len = depth + 1;
        }
        deliver(&self.pairs[..cycles], &self.halves[..halves], sink);
    }
}

/// One run of reversals, each pushed by [`OpenRun::push`].
#[inline(always)]
fn push_run(stack: &mut [Reversal], run: &[Reversal], at: &mut Top, cycles_out: &mut CycleBuffer) {
    let mut open = OpenRun {
        stack,
        pairs: &mut cycles_out.pairs[..],
        halves: &mut cycles_out.halves[..],
        at: *at,
        len: None,
    };
    for &r in run {
        open.push(r);
    }
    *at = open.at;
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

    /// Entries on the stack.
    pub(crate) fn len(&self) -> usize {
        self.len
    }

    /// Opens a run of at most `most` pushes onto this stack (at least two
    /// entries deep): room is made for them and for the cycles they can
    /// close, and the top and range Y go into locals. [`OpenRun::finish`]
    /// writes the stack back and hands the run's cycles to the sink.
    #[inline(always)]
    pub(crate) fn open_run<'a>(&'a mut self, most: usize, buffer: &'a mut CycleBuffer) -> OpenRun<'a> {
        debug_assert!(self.len >= 2, "a run opens on two entries or more");
        let depth = self.len - 1;
        let room = depth + most + 2;
        if self.slots.len() < room {
            self.slots.resize(room, Reversal::default());
        }
        // A run closes at most one range per entry it can reach.
        if buffer.pairs.len() < room {
            buffer.pairs.resize(room, [Reversal::default(); 2]);
            buffer.halves.resize(room, 0);
        }
        let top = self.slots[depth];
        let y = range_bits(top.value, self.slots[depth - 1].value);
        OpenRun {
            stack: &mut self.slots[..],
            pairs: &mut buffer.pairs[..],
            halves: &mut buffer.halves[..],
            at: Top {
                depth,
                top,
                y,
                cycles: 0,
                halves: 0,
            },
            len: Some(&mut self.len),
        }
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
