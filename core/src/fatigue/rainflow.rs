//! The ASTM E1049-85 rainflow stack (three-point method, section 5.4.4).
//!
//! With X the range of the two most recent reversals and Y the range before
//! it: while X >= Y, Y is counted, as one cycle whose two reversals leave the
//! stack, or, if Y contains the starting point S (the bottom of the stack), as
//! a half cycle whose first reversal leaves and S moves on. At the end of the
//! history every range left (the residue) counts as a half cycle.

use super::cycle::{Cycle, CycleSink, Reversal};

/// Pushes one reversal and counts every cycle it closes (ASTM steps 2-5).
/// The new reversal stays in registers while the stack is reduced and is
/// stored once, at the end. The common case (X < Y: nothing closes) is one
/// comparison and a push.
#[inline(always)]
pub fn push_reversal<S: CycleSink + ?Sized>(stack: &mut Vec<Reversal>, reversal: Reversal, sink: &mut S) {
    // X = |reversal - b| (most recent), Y = |b - a| (the one before).
    while let [.., a, b] = stack[..] {
        if (reversal.value - b.value).abs() < (b.value - a.value).abs() {
            break;
        }
        let n = stack.len();
        if n == 2 {
            // Y contains the starting point: half cycle, S moves to b.
            sink.cycle(&Cycle::between(a, b, 0.5));
            stack[0] = b;
            stack.truncate(1);
        } else {
            sink.cycle(&Cycle::between(a, b, 1.0));
            stack.truncate(n - 2);
        }
    }
    stack.push(reversal);
}

/// Pushes reversals one at a time until the stack holds two (the block
/// loops keep a top and read the entry below it) and returns the rest.
pub(crate) fn push_until_two_deep<'r, S: CycleSink + ?Sized>(
    stack: &mut Vec<Reversal>,
    reversals: &'r [Reversal],
    sink: &mut S,
) -> &'r [Reversal] {
    let mut rest = reversals;
    while stack.len() < 2 {
        let Some((&r, tail)) = rest.split_first() else {
            break;
        };
        push_reversal(stack, r, sink);
        rest = tail;
    }
    rest
}

/// Pushes a run of reversals in order (ASTM steps 2-5 for each), with the
/// same cycles and order as [`push_reversal`] one at a time. The stack is
/// grown once per run to the most it can reach and then used as a slice with
/// its depth `n` in a register; the top `b` and the range `y` below it stay in
/// locals, so the common case (X < Y: nothing closes) is one comparison and
/// one store.
#[inline]
pub fn push_reversals<S: CycleSink + ?Sized>(stack: &mut Vec<Reversal>, reversals: &[Reversal], sink: &mut S) {
    let rest = push_until_two_deep(stack, reversals, sink);
    if rest.is_empty() {
        return;
    }
    // `m[..n]` holds everything below the top `b`; `y` = |b - m[n - 1]|.
    let Some(mut b) = stack.pop() else { return };
    let mut n = stack.len();
    stack.resize(n + rest.len() + 1, Reversal::default());
    let m = &mut stack[..];
    let mut y = (b.value - m[n - 1].value).abs();
    for &r in rest {
        let mut x = (r.value - b.value).abs();
        if x < y {
            m[n] = b;
            n += 1;
            b = r;
            y = x;
            continue;
        }
        loop {
            let a = m[n - 1];
            if n == 1 {
                // Y contains the starting point: half cycle, S moves to b.
                sink.cycle(&Cycle::between(a, b, 0.5));
                m[0] = b;
                b = r;
                y = x;
                break;
            }
            sink.cycle(&Cycle::between(a, b, 1.0));
            let c = m[n - 2];
            n -= 2;
            if n == 0 {
                // `c` is the starting point: it stays, `r` goes on top.
                m[0] = c;
                n = 1;
                b = r;
                y = (r.value - c.value).abs();
                break;
            }
            b = c;
            y = (c.value - m[n - 1].value).abs();
            x = (r.value - c.value).abs();
            if x < y {
                m[n] = b;
                n += 1;
                b = r;
                y = x;
                break;
            }
        }
    }
    stack.truncate(n);
    stack.push(b);
}

/// Counts the residue left on a stack as half cycles, oldest first (ASTM step 6).
pub fn count_residue<S: CycleSink + ?Sized>(stack: &[Reversal], sink: &mut S) {
    for pair in stack.windows(2) {
        sink.cycle(&Cycle::between(pair[0], pair[1], 0.5));
    }
}

/// Rainflow count of a complete sequence of reversals, in ASTM counting order.
pub fn count_reversals(reversals: &[Reversal]) -> Vec<Cycle> {
    let mut cycles = Vec::new();
    let mut stack = Vec::new();
    for &r in reversals {
        push_reversal(&mut stack, r, &mut cycles);
    }
    count_residue(&stack, &mut cycles);
    cycles
}

/// The reversals of the ASTM E1049-85 example (section 5.4.4, Fig. 6),
/// shared by the tests of everything that consumes cycles.
#[cfg(test)]
pub(crate) const ASTM_EXAMPLE: [f64; 9] = [-2.0, 1.0, -3.0, 5.0, -1.0, 3.0, -4.0, 4.0, -2.0];

/// Reversals at 0-based indices from a list of values (test input).
#[cfg(test)]
pub(crate) fn reversals_of(values: &[f64]) -> Vec<Reversal> {
    values
        .iter()
        .enumerate()
        .map(|(i, &value)| Reversal { value, index: i as u64 })
        .collect()
}

/// `n` values alternating up and down by pseudo-random steps of 1 to 9
/// (xorshift), so every value is a reversal (test input).
#[cfg(test)]
pub(crate) fn alternating_walk(n: usize) -> Vec<f64> {
    let mut bits: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut value = 0.0;
    (0..n)
        .map(|i| {
            bits ^= bits << 13;
            bits ^= bits >> 7;
            bits ^= bits << 17;
            let step = f64::from((bits % 9) as u32 + 1);
            value += if i % 2 == 0 { step } else { -step };
            value
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ASTM E1049-85 (reapproved 2017) section 5.4.4, Fig. 6 and Table 4: the
    /// reversals -2, 1, -3, 5, -1, 3, -4, 4, -2 give range 3: 0.5, range 4:
    /// 1.5, range 6: 0.5, range 8: 1.0, range 9: 0.5 cycles. Exact.
    #[test]
    fn astm_e1049_three_point_example_table_4() {
        let cycles = count_reversals(&reversals_of(&ASTM_EXAMPLE));
        let mut table = [(3.0, 0.0), (4.0, 0.0), (6.0, 0.0), (8.0, 0.0), (9.0, 0.0)];
        for c in &cycles {
            let row = table
                .iter_mut()
                .find(|(r, _)| *r == c.range)
                .expect("range not in Table 4");
            row.1 += c.count;
        }
        assert_eq!(table, [(3.0, 0.5), (4.0, 1.5), (6.0, 0.5), (8.0, 1.0), (9.0, 0.5)]);
    }

    /// The counting order of ASTM E1049-85 Fig. 6 (a)-(f): half cycles -2..1 and
    /// 1..-3 from the starting point, the full cycle -1..3, the half cycle
    /// -3..5, then the residue 5, -4, 4, -2 as half cycles; with the 0-based
    /// indices of the reversals.
    #[test]
    fn astm_e1049_counting_order_and_indices() {
        let cycles = count_reversals(&reversals_of(&ASTM_EXAMPLE));
        let got: Vec<(f64, f64, f64, u64, u64)> = cycles
            .iter()
            .map(|c| (c.range, c.mean, c.count, c.start, c.end))
            .collect();
        let expected = vec![
            (3.0, -0.5, 0.5, 0, 1),
            (4.0, -1.0, 0.5, 1, 2),
            (4.0, 1.0, 1.0, 4, 5),
            (8.0, 1.0, 0.5, 2, 3),
            (9.0, 0.5, 0.5, 3, 6),
            (8.0, 0.0, 0.5, 6, 7),
            (6.0, 1.0, 0.5, 7, 8),
        ];
        assert_eq!(got, expected);
    }

    /// The block push gives exactly the cycles, order and stack of pushing
    /// one reversal at a time (ASTM E1049-85 steps 2-5), for every split of
    /// a pseudo-random reversal sequence into a prefix pushed singly and a block.
    #[test]
    fn block_push_equals_single_pushes() {
        let values = alternating_walk(200);
        let all = reversals_of(&values);
        let mut single_stack = Vec::new();
        let mut single = Vec::new();
        for &r in &all {
            push_reversal(&mut single_stack, r, &mut single);
        }
        for split in 0..all.len() {
            let mut stack = Vec::new();
            let mut cycles = Vec::new();
            for &r in &all[..split] {
                push_reversal(&mut stack, r, &mut cycles);
            }
            push_reversals(&mut stack, &all[split..], &mut cycles);
            assert_eq!((&cycles, &stack), (&single, &single_stack), "split at {split}");
        }
    }

    /// A constant-amplitude history 0, S, 0, ..., 0 of n cycles counts n
    /// cycles of range S (ASTM E1049-85: total count = (reversals - 1) / 2).
    #[test]
    fn constant_amplitude_counts_n_cycles() {
        let values: Vec<f64> = (0..=20).map(|i| if i % 2 == 0 { 0.0 } else { 7.0 }).collect();
        let cycles = count_reversals(&reversals_of(&values));
        assert!(cycles.iter().all(|c| c.range == 7.0));
        assert_eq!(cycles.iter().map(|c| c.count).sum::<f64>(), 10.0);
    }
}
