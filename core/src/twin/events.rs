//! Events of a run seen from its input signals: where a signal starts to
//! change after holding (valve opening or closing starts, a stroke or
//! pressure ramp starts), read from the breakpoints of the signal tables.

use crate::machine::Machine;
use crate::model::Signal;
use crate::units::Dimension;

/// Direction of a table segment.
fn direction(y0: f64, y1: f64) -> i8 {
    if y1 > y0 {
        1
    } else if y1 < y0 {
        -1
    } else {
        0
    }
}

/// Events `(time, text)` within `[0, t_end]` in time order: one where each
/// input starts to change (after holding or after changing the other way).
/// For valve inputs (ratio units) the text says opening or closing (the
/// magnitude of the command grows or shrinks).
pub fn input_events(machine: &Machine, t_end: f64) -> Vec<(f64, String)> {
    let mut events = Vec::new();
    for input in &machine.inputs {
        let Signal::Table { times, values, .. } = machine.model.signals.get(input.signal) else {
            continue;
        };
        let valve = input.unit.dimension() == Dimension::Ratio;
        let mut previous = 0;
        let mut k = 0;
        while k + 1 < times.len() {
            let dir = direction(values[k], values[k + 1]);
            if dir != 0 && dir != previous {
                // the ramp runs on while the direction holds
                let mut end = k + 1;
                while end + 1 < times.len() && direction(values[end], values[end + 1]) == dir {
                    end += 1;
                }
                let (t0, t1) = (times[k], times[end]);
                if t0 >= 0.0 && t0 <= t_end {
                    let (y0, y1) = (input.unit.from_si(values[k]), input.unit.from_si(values[end]));
                    let unit = input.unit.suffix();
                    let text = if valve {
                        let what = if y1.abs() > y0.abs() { "opening" } else { "closing" };
                        format!("valve {} starts {what}: {y0} -> {y1} {unit} by t = {t1} s", input.id)
                    } else {
                        let what = if dir > 0 { "rising" } else { "falling" };
                        format!("{} starts {what}: {y0} -> {y1} {unit} by t = {t1} s", input.id)
                    };
                    events.push((t0, text));
                }
            }
            previous = dir;
            k += 1;
        }
    }
    events.sort_by(|a, b| a.0.total_cmp(&b.0));
    events
}
