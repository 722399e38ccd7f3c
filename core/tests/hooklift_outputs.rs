//! The outputs seed 001 ch. 5.2 reports, on both hooklift built-ins
//! (`hooklift`, `hooklift-reduced`): cylinder forces and velocities,
//! pressures at the directional valve's ports and the cylinder ends, the
//! forces of the middle-frame revolute joints and the hot-spot stresses of
//! the torsion. Each is read by name (with its unit suffix) and checked
//! against the physics it stands for.

use std::f64::consts::PI;
use std::sync::OnceLock;

use hydrotwin_core::machine::{Machine, builtin};
use hydrotwin_core::twin::{RunOptions, RunOutput, run};
use nalgebra::Vector3;

const MACHINES: [&str; 2] = ["hooklift", "hooklift-reduced"];

/// Cylinders 100 / 70 mm (machine files).
const AREA_A: f64 = PI / 4.0 * 0.1 * 0.1;
const AREA_B: f64 = PI / 4.0 * (0.1 * 0.1 - 0.07 * 0.07);

/// Built machine and its default-scenario run, computed once per variant.
fn hooklift(machine: &str) -> &'static (Machine, RunOutput) {
    static RUNS: [OnceLock<(Machine, RunOutput)>; 2] = [OnceLock::new(), OnceLock::new()];
    let k = MACHINES.iter().position(|m| *m == machine).expect("a hooklift variant");
    RUNS[k].get_or_init(|| {
        let mut m = builtin::find(machine).unwrap().build().unwrap();
        let out = run(&mut m, None, &RunOptions::default(), &mut |_| {}).unwrap();
        (m, out)
    })
}

fn series<'a>(machine: &str, name: &str) -> &'a [f64] {
    &hooklift(machine)
        .1
        .quantity(name)
        .unwrap_or_else(|| panic!("{machine}: no output {name}"))
        .values
}

/// Mean of an output over the rows where the left stroke is inside `band` (mm).
fn mean_over_stroke(machine: &str, name: &str, band: (f64, f64)) -> f64 {
    let v: Vec<f64> = series(machine, "cylinder-l_stroke_mm")
        .iter()
        .zip(series(machine, name))
        .filter(|(x, _)| **x > band.0 && **x < band.1)
        .map(|(_, v)| *v)
        .collect();
    assert!(v.len() > 3, "{machine}: band {band:?} has {} rows", v.len());
    v.iter().sum::<f64>() / v.len() as f64
}

/// Cylinder force (eq. 115-117 of seed 000, seed 001 eq. 2.15):
/// `f = A_A p_A - A_B p_B - F_friction - F_end`. The pressure force output
/// equals `A_A p_cap - A_B p_rod` from the chamber pressure outputs (to
/// 1e-9 relative), and the force differs from it by at most the tanh
/// friction's bound `F_S + F_v |v|` (600 N + 2000 N s/m |v|) at every row,
/// `v` the velocity output; away from the ends there is no end-stop force.
#[test]
fn cylinder_forces_follow_the_chamber_pressures_and_the_friction_bound() {
    for m in MACHINES {
        for side in ["l", "r"] {
            let c = format!("cylinder-{side}");
            let p_a = series(m, &format!("p_cap-{side}_bar"));
            let p_b = series(m, &format!("p_rod-{side}_bar"));
            let pressure_force = series(m, &format!("{c}_pressure_force_n"));
            let force = series(m, &format!("{c}_force_n"));
            let v = series(m, &format!("{c}_velocity_mm_s"));
            let end = series(m, &format!("{c}_end_stop_force_n"));
            for k in 0..force.len() {
                let expected = (AREA_A * p_a[k] - AREA_B * p_b[k]) * 1e5;
                assert!(
                    (pressure_force[k] - expected).abs() <= 1e-9 * expected.abs().max(1.0),
                    "{m} {c} row {k}: {} N vs {expected} N",
                    pressure_force[k]
                );
                let bound = 600.0 + 2000.0 * (v[k] * 1e-3).abs();
                assert!(
                    (force[k] - pressure_force[k]).abs() <= bound + 1e-6,
                    "{m} {c} row {k}: friction {} N over the bound {bound} N",
                    force[k] - pressure_force[k]
                );
                assert_eq!(end[k], 0.0, "{m} {c} row {k}: end-stop force");
            }
        }
    }
}

/// The velocity output is the rate of the stroke output: central
/// differences of the stroke over the 10 ms output interval agree with the
/// mean velocity within 1 % over the steady stroke bands (normal cycle
/// 505-545 mm, regenerative 150-450 mm).
#[test]
fn cylinder_velocities_are_the_stroke_rates() {
    for m in MACHINES {
        let t = &hooklift(m).1.time_s;
        for side in ["l", "r"] {
            let x = series(m, &format!("cylinder-{side}_stroke_mm"));
            let v = series(m, &format!("cylinder-{side}_velocity_mm_s"));
            for band in [(505.0, 545.0), (150.0, 450.0)] {
                let rows: Vec<usize> = (1..x.len() - 1).filter(|&k| x[k] > band.0 && x[k] < band.1).collect();
                let fd: f64 = rows
                    .iter()
                    .map(|&k| (x[k + 1] - x[k - 1]) / (t[k + 1] - t[k - 1]))
                    .sum::<f64>()
                    / rows.len() as f64;
                let out: f64 = rows.iter().map(|&k| v[k]).sum::<f64>() / rows.len() as f64;
                assert!(
                    (fd / out - 1.0).abs() < 0.01,
                    "{m} cylinder-{side} {band:?}: stroke rate {fd} mm/s, velocity {out} mm/s"
                );
            }
        }
    }
}

/// Seed ch. 5.2.2: "pressure is generated by the pump where it has the
/// highest value; as the fluid flows, the pressure gets smaller for each
/// component it passes". In the normal cycle (pump -> P -> A -> load
/// holding valve -> hoses -> rod ends; cap ends -> hoses -> B -> T) the
/// band means fall along the flow: pump > port A > rod ends, and cap ends >
/// port B > 0 (tank).
#[test]
fn pressures_fall_along_the_flow_from_pump_to_tank() {
    let normal = (505.0, 545.0);
    for m in MACHINES {
        let p = |n: &str| mean_over_stroke(m, &format!("p_{n}_bar"), normal);
        let (pump, a, b) = (p("pump"), p("valve-a"), p("valve-b"));
        for side in ["l", "r"] {
            let (cap, rod) = (p(&format!("cap-{side}")), p(&format!("rod-{side}")));
            assert!(pump > a && a > rod, "{m} {side}: pump {pump}, A {a}, rod {rod} bar");
            assert!(cap > b && b > 0.0, "{m} {side}: cap {cap}, B {b} bar");
        }
    }
}

/// Mass of the middle frame and its load (machine files): side beams box
/// 160 x 220 x 8 mm, 2 x 2.4 m (5824 mm^2); cross tubes box 150 x 150 x 8 mm,
/// 0.9 + 0.9 m (4544 mm^2); lug plates 40 x 200 mm, 2 x 0.2 m; steel
/// 7850 kg/m^3; the hook arm 600 kg.
const FRAME_MASS_KG: f64 = 7850.0 * (5824e-6 * 4.8 + 4544e-6 * 1.8 + 8000e-6 * 0.4) + 600.0;

/// Seed ch. 5.2.4: the forces of the revolute joints between the rear and
/// the middle frame. At rest before the valve opens (rows before 0.05 s)
/// the frame is in static equilibrium: the joint forces balance the two
/// cylinder forces (along the lines cap pin -> lug, from the deformed node
/// positions) and the frame's weight. The two sides being alike, each joint
/// carries half of `|F_l + F_r + m g|` (within 0.5 %, the difference of
/// the hoses leaving the sides alike at rest).
#[test]
fn joint_forces_balance_the_cylinders_and_the_weight_at_rest() {
    for m in MACHINES {
        let (machine, out) = hooklift(m);
        let position = |node: &str, k: usize| {
            let n = machine.structural_nodes.iter().find(|n| n.id == node).unwrap();
            let u = |c: &str| series(m, &format!("{node}_u{c}_mm"))[k] * 1e-3;
            n.position + Vector3::new(u("x"), u("y"), u("z"))
        };
        let rows: Vec<usize> = (0..out.time_s.len()).filter(|&k| out.time_s[k] < 0.045).collect();
        assert!(rows.len() > 3);
        for k in rows {
            let mut load = Vector3::new(0.0, -9.81 * FRAME_MASS_KG, 0.0);
            for side in ["l", "r"] {
                let axis = position(&format!("lug-{side}"), k) - position(&format!("cap-pin-{side}"), k);
                load += series(m, &format!("cylinder-{side}_force_n"))[k] * axis.normalize();
            }
            let (jl, jr) = (series(m, "joint-l_force_n")[k], series(m, "joint-r_force_n")[k]);
            let half = 0.5 * load.norm();
            assert!(
                (jl / half - 1.0).abs() < 5e-3 && (jr / half - 1.0).abs() < 5e-3,
                "{m} row {k}: joints {jl} N, {jr} N, half the load {half} N"
            );
        }
    }
}

/// Hot-spot stresses (seed ch. 1.1, 5.3: the torsion of the frame from the
/// opposite cylinder forces): every hot spot's series is the stress of its
/// section point computed from its beam's resultant outputs
/// `<beam>_{N,Q2,Q3,T,M2,M3}` (`<body>_<beam>_...` on the reduced body's
/// substructure) to 1e-9 relative, and on the welds of the cross tube
/// between the lugs the torsion moment output grows more than tenfold from
/// the normal to the regenerative cycle (it is what twists the frame).
#[test]
fn hot_spot_stresses_come_from_the_named_beam_resultants() {
    for m in MACHINES {
        let (machine, out) = hooklift(m);
        for (spec, h) in machine.description.hot_spots.iter().zip(&out.hot_spots) {
            assert_eq!(spec.id, h.name);
            let hot = machine.hot_spots.iter().find(|x| x.id == h.name).unwrap();
            let prefix = match &spec.body {
                Some(body) => format!("{body}_{}", spec.element),
                None => spec.element.clone(),
            };
            let names = ["N_n", "Q2_n", "Q3_n", "T_n_m", "M2_n_m", "M3_n_m"].map(|r| format!("{prefix}_{r}"));
            for k in 0..out.time_s.len() {
                let r: [f64; 6] = std::array::from_fn(|i| series(m, &names[i])[k]);
                let s = hot.stress(&r);
                assert!(
                    (h.stress_pa[k] - s).abs() <= 1e-9 * s.abs().max(1.0),
                    "{m} {} row {k}: {} Pa vs {s} Pa",
                    h.name,
                    h.stress_pa[k]
                );
            }
        }
        let torsion = match m {
            "hooklift" => "cross-mid_T_n_m".to_string(),
            _ => "middle-frame_cross-mid_T_n_m".to_string(),
        };
        let t_normal = mean_over_stroke(m, &torsion, (505.0, 545.0)).abs();
        let t_regenerative = mean_over_stroke(m, &torsion, (150.0, 450.0)).abs();
        assert!(
            t_regenerative > 10.0 * t_normal,
            "{m}: torsion {t_normal} N m normal, {t_regenerative} N m regenerative"
        );
    }
}
