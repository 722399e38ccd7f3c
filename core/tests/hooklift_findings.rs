//! The findings of seed 001 (hooklift) ch. 3.2.1 and 5.2 on the built-in
//! `hooklift`: the cylinders retract under a constant 80 l/min flow, in the
//! normal cycle (both rod ends fed, `v = Q / (2 A_B)`) until the limit
//! switch 10 cm from full extension turns on fast loading: the right
//! cylinder feeds its rod end from its cap end (regenerative), the left one
//! takes the whole flow, so `v = Q / A_B`.

use std::f64::consts::PI;
use std::sync::OnceLock;

use hydrotwin_core::machine::builtin;
use hydrotwin_core::twin::{RunOptions, RunOutput, run};

/// Flow source 80 l/min; cylinders 100 / 70 mm (machine file).
const Q: f64 = 80.0 / 60_000.0;
const AREA_B: f64 = PI / 4.0 * (0.1 * 0.1 - 0.07 * 0.07);

fn hooklift() -> &'static RunOutput {
    static RUN: OnceLock<RunOutput> = OnceLock::new();
    RUN.get_or_init(|| {
        let mut m = builtin::find("hooklift").unwrap().build().unwrap();
        run(&mut m, None, &RunOptions::default(), &mut |_| {}).unwrap()
    })
}

fn series<'a>(name: &str) -> &'a [f64] {
    &hooklift()
        .quantity(name)
        .unwrap_or_else(|| panic!("no series {name}"))
        .values
}

/// Mean of a series over the output rows where the left cylinder's stroke
/// is inside `(lo_mm, hi_mm)`.
fn mean_over_stroke(name: &str, lo_mm: f64, hi_mm: f64) -> f64 {
    let stroke = series("cylinder-l_stroke_mm");
    let v: Vec<f64> = stroke
        .iter()
        .zip(series(name))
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
/// alike (within 10 % of each other: only the longer left hose differs).
#[test]
fn regenerative_cycle_gives_opposite_cylinder_forces() {
    let (l_n, r_n) = (
        mean_over_stroke("cylinder-l_force_n", NORMAL.0, NORMAL.1),
        mean_over_stroke("cylinder-r_force_n", NORMAL.0, NORMAL.1),
    );
    assert!(l_n < 0.0 && r_n < 0.0, "normal cycle: both pull, {l_n} N and {r_n} N");
    assert!((l_n / r_n - 1.0).abs() < 0.1, "normal cycle: {l_n} N vs {r_n} N");
    let (l, r) = (
        mean_over_stroke("cylinder-l_force_n", REGENERATIVE.0, REGENERATIVE.1),
        mean_over_stroke("cylinder-r_force_n", REGENERATIVE.0, REGENERATIVE.1),
    );
    assert!(l < 0.0 && r > 0.0, "regenerative cycle: left {l} N, right {r} N");
    assert!(l.abs() > 2.0 * l_n.abs(), "left pulls much harder: {l} N vs {l_n} N");
}

/// Ch. 5.2.1: "sum of the cylinder forces is still similar as before the
/// regenerative loading and only changes because the external force
/// changes": across the switch the sum changes by less than a quarter of the
/// change of either force (measured 0.1: the frame angle and the seal
/// friction at double speed change the load).
#[test]
fn sum_of_cylinder_forces_is_nearly_unchanged_across_the_switch() {
    let sum = |band: (f64, f64)| {
        mean_over_stroke("cylinder-l_force_n", band.0, band.1) + mean_over_stroke("cylinder-r_force_n", band.0, band.1)
    };
    let after = (440.0, 480.0);
    let change_of_sum = (sum(after) - sum(NORMAL)).abs();
    let change_r = (mean_over_stroke("cylinder-r_force_n", after.0, after.1)
        - mean_over_stroke("cylinder-r_force_n", NORMAL.0, NORMAL.1))
    .abs();
    assert!(
        change_of_sum < 0.25 * change_r,
        "sum changes by {change_of_sum} N, the right force by {change_r} N"
    );
}

/// Ch. 3.2.1: the regenerative cycle doubles the cylinder velocity: the
/// normal-cycle speed is `Q / (2 A_B)` and the regenerative one `Q / A_B`
/// within 3 % (the flow source is ideal; the rest is oil compression and
/// leakage), and both cylinders move together (frame).
#[test]
fn regenerative_cycle_doubles_the_cylinder_velocity() {
    let v_n = -mean_over_stroke("cylinder-l_velocity_mm_s", NORMAL.0, NORMAL.1) * 1e-3;
    let v_f = -mean_over_stroke("cylinder-l_velocity_mm_s", REGENERATIVE.0, REGENERATIVE.1) * 1e-3;
    let v_f_r = -mean_over_stroke("cylinder-r_velocity_mm_s", REGENERATIVE.0, REGENERATIVE.1) * 1e-3;
    assert!((v_n / (Q / (2.0 * AREA_B)) - 1.0).abs() < 0.03, "normal {v_n} m/s");
    assert!((v_f / (Q / AREA_B) - 1.0).abs() < 0.03, "regenerative {v_f} m/s");
    assert!((v_f_r / v_f - 1.0).abs() < 0.01, "right {v_f_r} m/s vs left {v_f} m/s");
    assert!((v_f / v_n - 2.0).abs() < 0.1, "ratio {}", v_f / v_n);
}

/// The outputs the seed reports (ch. 5.2): pressures at the valve ports and
/// the cylinder ends, the joint forces of the middle-frame revolute joints,
/// and (ch. 1.1, 3.2.1) the torsion of the frame by the opposite cylinder
/// forces: the welds of the cross tube between the cylinder lugs see almost
/// no stress while both cylinders pull alike and more than ten times that
/// during the regenerative cycle (measured 0.12 -> 10 MPa).
#[test]
fn joint_forces_and_torsion_hot_spots_are_reported() {
    for name in [
        "p_valve-a_bar",
        "p_valve-b_bar",
        "p_cap-l_bar",
        "p_rod-l_bar",
        "p_cap-r_bar",
        "p_rod-r_bar",
    ] {
        assert!(series(name).iter().all(|p| p.is_finite()), "{name}");
    }
    let joint = mean_over_stroke("joint-l_force_n", REGENERATIVE.0, REGENERATIVE.1);
    assert!(joint > 1e3, "left joint force {joint} N");
    let out = hooklift();
    let stroke = series("cylinder-l_stroke_mm");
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
        assert!(r > 10.0 * n && r > 1e6, "{name}: normal {n} Pa, regenerative {r} Pa");
    }
}
