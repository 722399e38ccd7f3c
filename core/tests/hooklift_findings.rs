//! The findings of seed 001 (hooklift) ch. 3.2.1 and 5.2 on the built-in
//! `hooklift`: the cylinders retract under a constant 80 l/min flow, in the
//! normal cycle (both rod ends fed, `v = Q / (2 A_B)`) until the limit
//! switch 10 cm from full extension turns on fast loading: the right
//! cylinder feeds its rod end from its cap end (regenerative), the left one
//! takes the whole flow, so `v = Q / A_B`.
//!
//! Every finding is checked on both built-ins: `hooklift` (the middle frame
//! as beams) and `hooklift-reduced` (the same frame as a Craig-Bampton
//! reduced body, seed ch. 2.2), both with the hoses as transmission lines.

use std::f64::consts::PI;
use std::sync::OnceLock;

use hydrotwin_core::machine::builtin;
use hydrotwin_core::twin::{RunOptions, RunOutput, run};

/// Flow source 80 l/min; cylinders 100 / 70 mm (machine file).
const Q: f64 = 80.0 / 60_000.0;
const AREA_B: f64 = PI / 4.0 * (0.1 * 0.1 - 0.07 * 0.07);

/// The two built-in variants of the hooklift.
const MACHINES: [&str; 2] = ["hooklift", "hooklift-reduced"];

/// The default scenario's run of built-in `machine` (one of [`MACHINES`]), computed once.
fn hooklift(machine: &str) -> &'static RunOutput {
    static RUNS: [OnceLock<RunOutput>; 2] = [OnceLock::new(), OnceLock::new()];
    let k = MACHINES.iter().position(|m| *m == machine).expect("a hooklift variant");
    RUNS[k].get_or_init(|| {
        let mut m = builtin::find(machine).unwrap().build().unwrap();
        run(&mut m, None, &RunOptions::default(), &mut |_| {}).unwrap()
    })
}

fn series<'a>(machine: &str, name: &str) -> &'a [f64] {
    &hooklift(machine)
        .quantity(name)
        .unwrap_or_else(|| panic!("{machine}: no series {name}"))
        .values
}

/// Mean of a series over the output rows where the left cylinder's stroke
/// is inside `(lo_mm, hi_mm)`.
fn mean_over_stroke(machine: &str, name: &str, lo_mm: f64, hi_mm: f64) -> f64 {
    let stroke = series(machine, "cylinder-l_stroke_mm");
    let v: Vec<f64> = stroke
        .iter()
        .zip(series(machine, name))
        .filter(|(x, _)| **x > lo_mm && **x < hi_mm)
        .map(|(_, v)| *v)
        .collect();
    assert!(v.len() > 3, "stroke band {lo_mm}..{hi_mm} mm has {} rows", v.len());
    v.iter().sum::<f64>() / v.len() as f64
}

/// Stroke bands: the normal cycle after the start transient (545..505 mm,
/// switch at 500 mm), the regenerative cycle after its switching transient
/// (450..150 mm, switch off at 100 mm).
const NORMAL: (f64, f64) = (505.0, 545.0);
const REGENERATIVE: (f64, f64) = (150.0, 450.0);

/// Ch. 3.2.1 / 5.2.1: during the regenerative cycle the cylinder forces have
/// opposite directions (the regenerative right cylinder pushes against the
/// motion, the left one pulls harder), while in the normal cycle both pull
/// alike (within 10 % of each other: only the longer left hoses differ;
/// measured 5 %).
#[test]
fn regenerative_cycle_gives_opposite_cylinder_forces() {
    for m in MACHINES {
        let (l_n, r_n) = (
            mean_over_stroke(m, "cylinder-l_force_n", NORMAL.0, NORMAL.1),
            mean_over_stroke(m, "cylinder-r_force_n", NORMAL.0, NORMAL.1),
        );
        assert!(
            l_n < 0.0 && r_n < 0.0,
            "{m} normal cycle: both pull, {l_n} N and {r_n} N"
        );
        assert!((l_n / r_n - 1.0).abs() < 0.1, "{m} normal cycle: {l_n} N vs {r_n} N");
        let (l, r) = (
            mean_over_stroke(m, "cylinder-l_force_n", REGENERATIVE.0, REGENERATIVE.1),
            mean_over_stroke(m, "cylinder-r_force_n", REGENERATIVE.0, REGENERATIVE.1),
        );
        assert!(l < 0.0 && r > 0.0, "{m} regenerative cycle: left {l} N, right {r} N");
        assert!(
            l.abs() > 2.0 * l_n.abs(),
            "{m}: left pulls much harder: {l} N vs {l_n} N"
        );
    }
}

/// Ch. 5.2.1: "sum of the cylinder forces is still similar as before the
/// regenerative loading and only changes because the external force
/// changes": across the switch the sum changes by less than a quarter of the
/// change of either force (the frame angle and the seal friction at double
/// speed change the load).
#[test]
fn sum_of_cylinder_forces_is_nearly_unchanged_across_the_switch() {
    for m in MACHINES {
        let sum = |band: (f64, f64)| {
            mean_over_stroke(m, "cylinder-l_force_n", band.0, band.1)
                + mean_over_stroke(m, "cylinder-r_force_n", band.0, band.1)
        };
        let after = (440.0, 480.0);
        let change_of_sum = (sum(after) - sum(NORMAL)).abs();
        let change_r = (mean_over_stroke(m, "cylinder-r_force_n", after.0, after.1)
            - mean_over_stroke(m, "cylinder-r_force_n", NORMAL.0, NORMAL.1))
        .abs();
        assert!(
            change_of_sum < 0.25 * change_r,
            "{m}: sum changes by {change_of_sum} N, the right force by {change_r} N"
        );
    }
}

/// Ch. 3.2.1: the regenerative cycle doubles the cylinder velocity: the
/// normal-cycle speed is `Q / (2 A_B)` and the regenerative one `Q / A_B`
/// within 3 % (the flow source is ideal; the rest is oil compression and
/// leakage), and both cylinders move together (frame).
#[test]
fn regenerative_cycle_doubles_the_cylinder_velocity() {
    for m in MACHINES {
        let v_n = -mean_over_stroke(m, "cylinder-l_velocity_mm_s", NORMAL.0, NORMAL.1) * 1e-3;
        let v_f = -mean_over_stroke(m, "cylinder-l_velocity_mm_s", REGENERATIVE.0, REGENERATIVE.1) * 1e-3;
        let v_f_r = -mean_over_stroke(m, "cylinder-r_velocity_mm_s", REGENERATIVE.0, REGENERATIVE.1) * 1e-3;
        assert!((v_n / (Q / (2.0 * AREA_B)) - 1.0).abs() < 0.03, "{m}: normal {v_n} m/s");
        assert!((v_f / (Q / AREA_B) - 1.0).abs() < 0.03, "{m}: regenerative {v_f} m/s");
        assert!(
            (v_f_r / v_f - 1.0).abs() < 0.01,
            "{m}: right {v_f_r} m/s vs left {v_f} m/s"
        );
        assert!((v_f / v_n - 2.0).abs() < 0.1, "{m}: ratio {}", v_f / v_n);
    }
}

/// Ch. 1.1, 3.2.1: the torsion of the frame by the opposite cylinder forces:
/// the welds of the cross tube between the cylinder lugs see little stress
/// while both cylinders pull nearly alike and more than ten times that
/// during the regenerative cycle (measured 0.5-0.6 -> 10 MPa); the joint
/// forces of the middle-frame revolute joints carry the difference.
#[test]
fn regenerative_cycle_twists_the_frame() {
    for m in MACHINES {
        let joint = mean_over_stroke(m, "joint-l_force_n", REGENERATIVE.0, REGENERATIVE.1);
        assert!(joint > 1e3, "{m}: left joint force {joint} N");
        let out = hooklift(m);
        let stroke = series(m, "cylinder-l_stroke_mm");
        for name in ["cross-mid-weld-r", "cross-mid-weld-l"] {
            let hot = out.hot_spots.iter().find(|h| h.name == name).expect("hot spot");
            let band = |b: (f64, f64)| {
                let v: Vec<f64> = stroke
                    .iter()
                    .zip(&hot.stress_pa)
                    .filter(|(x, _)| **x > b.0 && **x < b.1)
                    .map(|(_, s)| s.abs())
                    .collect();
                v.iter().sum::<f64>() / v.len() as f64
            };
            let (n, r) = (band(NORMAL), band(REGENERATIVE));
            assert!(
                r > 10.0 * n && r > 1e6,
                "{m} {name}: normal {n} Pa, regenerative {r} Pa"
            );
        }
    }
}
