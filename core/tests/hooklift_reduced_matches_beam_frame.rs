//! `hooklift-reduced` (the middle frame as a Craig-Bampton reduced body,
//! seed 001 ch. 2.2, eq. 2.8-2.11, 8 fixed-interface modes on the five
//! interface nodes: both revolute joints, both cylinder pins, the hook arm)
//! against `hooklift` (the same frame as nine Reissner beams) over the
//! default scenario.
//!
//! The frame is loaded at the interface nodes (cylinders, joints, hook arm
//! mass), where the constraint modes are exact, and by its own weight and
//! inertia, which the kept modes carry; the motion is slow (seed ch. 5.2.5:
//! the velocities settle quickly). So the coupled responses agree closely;
//! the stresses differ more because the body is linear in its floating
//! frame with a first-order relative rotation measure while the beams are
//! geometrically exact (the difference is the same with all 24 interior
//! modes kept, so it is not modal truncation).

use std::sync::OnceLock;

use hydrotwin_core::machine::builtin;
use hydrotwin_core::twin::{RunOptions, RunOutput, run};

fn output(machine: &str) -> &'static RunOutput {
    static RUNS: [OnceLock<RunOutput>; 2] = [OnceLock::new(), OnceLock::new()];
    let k = usize::from(machine == "hooklift-reduced");
    RUNS[k].get_or_init(|| {
        let mut m = builtin::find(machine).unwrap().build().unwrap();
        run(&mut m, None, &RunOptions::default(), &mut |_| {}).unwrap()
    })
}

/// Mean of a series (or of a hot spot's stress, `hs:<id>`, in Pa) over the
/// rows where the left stroke is inside `band` (mm).
fn mean(machine: &str, name: &str, band: (f64, f64)) -> f64 {
    let out = output(machine);
    let values: &[f64] = match name.strip_prefix("hs:") {
        Some(id) => &out.hot_spots.iter().find(|h| h.name == id).unwrap().stress_pa,
        None => &out.quantity(name).unwrap().values,
    };
    let v: Vec<f64> = out
        .quantity("cylinder-l_stroke_mm")
        .unwrap()
        .values
        .iter()
        .zip(values)
        .filter(|(x, _)| **x > band.0 && **x < band.1)
        .map(|(_, v)| *v)
        .collect();
    v.iter().sum::<f64>() / v.len() as f64
}

const NORMAL: (f64, f64) = (505.0, 545.0);
const REGENERATIVE: (f64, f64) = (150.0, 450.0);

/// The two files describe the same machine: fluid, inputs, circuit,
/// cylinders, limit switches, sensors, run settings are equal, and the hot
/// spots differ only in naming the body their beams belong to.
#[test]
fn reduced_file_is_the_beam_file_with_a_reduced_frame() {
    let beam = builtin::find("hooklift").unwrap().build().unwrap().description;
    let reduced = builtin::find("hooklift-reduced").unwrap().build().unwrap().description;
    assert_eq!(beam.fluid, reduced.fluid);
    assert_eq!(beam.inputs, reduced.inputs);
    assert_eq!(beam.hydraulics, reduced.hydraulics);
    assert_eq!(beam.cylinders, reduced.cylinders);
    assert_eq!(beam.limit_switches, reduced.limit_switches);
    assert_eq!(beam.sensors, reduced.sensors);
    assert_eq!(beam.simulation, reduced.simulation);
    assert_eq!(reduced.reduced_bodies.len(), 1);
    let body = &reduced.reduced_bodies[0];
    assert_eq!(body.beams.len(), 9);
    for (b, r) in beam.hot_spots.iter().zip(&reduced.hot_spots) {
        assert_eq!(r.body.as_deref(), Some(body.id.as_str()));
        let mut r = r.clone();
        r.body = None;
        assert_eq!(b, &r);
    }
}

/// Cylinder forces (band means of the normal and the regenerative cycle)
/// within 1 % (measured 0.02 %): the hydraulics sees the same frame.
#[test]
fn cylinder_forces_agree_within_one_percent() {
    for band in [NORMAL, REGENERATIVE] {
        for name in [
            "cylinder-l_force_n",
            "cylinder-r_force_n",
            "joint-l_force_n",
            "joint-r_force_n",
        ] {
            let (b, r) = (mean("hooklift", name, band), mean("hooklift-reduced", name, band));
            assert!(
                (r / b - 1.0).abs() < 0.01,
                "{name} {band:?}: beams {b} N, reduced {r} N"
            );
        }
    }
}

/// Frame angle (the revolute joint's rotation) within 0.01 deg over the
/// whole run (measured 1e-4 deg in the band means): the rigid motion of the
/// floating frame is exact.
#[test]
fn frame_angle_agrees_within_a_hundredth_of_a_degree() {
    for name in ["joint-l_angle_deg", "joint-r_angle_deg"] {
        let b = &output("hooklift").quantity(name).unwrap().values;
        let r = &output("hooklift-reduced").quantity(name).unwrap().values;
        assert_eq!(b.len(), r.len());
        let worst = b.iter().zip(r).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
        assert!(worst < 0.01, "{name}: largest difference {worst} deg");
        assert!(b[b.len() - 1] > 15.0, "{name}: the frame turned {} deg", b[b.len() - 1]);
    }
}

/// Hot-spot stress of the torsion at the welds of the cross tube between
/// the lugs in the regenerative cycle (about 10 MPa) within 8 % (measured
/// 2.6 % right, 5.4 % left; see the module docs for why it exceeds the
/// force agreement).
#[test]
fn torsion_hot_spot_stresses_agree_within_eight_percent() {
    for id in ["cross-mid-weld-r", "cross-mid-weld-l"] {
        let name = format!("hs:{id}");
        let (b, r) = (
            mean("hooklift", &name, REGENERATIVE),
            mean("hooklift-reduced", &name, REGENERATIVE),
        );
        assert!(b.abs() > 5e6, "{id}: {b} Pa");
        assert!((r / b - 1.0).abs() < 0.08, "{id}: beams {b} Pa, reduced {r} Pa");
    }
}
