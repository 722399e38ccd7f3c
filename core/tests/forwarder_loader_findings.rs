//! The built-in `forwarder-loader` (seed 003) against closed forms: the
//! valve flow paths of the four proportional valves (tabled relative
//! openings, orifice law), the slew by the cylinder pair, the four-bar tilt
//! linkage, the end-stop cushion and the telescope in which extension 2
//! follows extension 1. The scenario of the machine file moves one joystick
//! at a time (slew, lift, tilt, extension out into the end stop and back in),
//! then slew, lift and tilt together.

use std::sync::OnceLock;

use hydrotwin_core::machine::builtin;
use hydrotwin_core::twin::{Channel, DutyCycle, RunOptions, RunOutput, run};

/// Oil density (machine file), kg/m^3, and the orifice discharge coefficient (default).
const RHO: f64 = 870.0;
const CD: f64 = 0.611;
/// Supply pressure (input `supply_pressure`), Pa.
const P_SUPPLY: f64 = 190e5;
/// Relative opening of every path at the spool position 0.7 (machine-file
/// table point `(exp(2.5 * 2/3) - 1) / (exp(2.5) - 1)`).
const OPENING_AT_70: f64 = 0.3841;
/// Valve leakage area (0.05 mm diameter), m^2, added to every path.
const LEAK_AREA: f64 = std::f64::consts::FRAC_PI_4 * 0.05e-3 * 0.05e-3;

fn area(d: f64) -> f64 {
    std::f64::consts::FRAC_PI_4 * d * d
}

fn forwarder() -> &'static RunOutput {
    static RUN: OnceLock<RunOutput> = OnceLock::new();
    RUN.get_or_init(|| {
        let mut m = builtin::find("forwarder-loader").unwrap().build().unwrap();
        run(&mut m, None, &RunOptions::default(), &mut |_| {}).unwrap()
    })
}

fn series(name: &str) -> &'static [f64] {
    &forwarder()
        .quantity(name)
        .unwrap_or_else(|| panic!("no series {name}"))
        .values
}

fn time() -> &'static [f64] {
    &forwarder().time_s
}

/// Output rows with `lo < t < hi`.
fn rows(lo: f64, hi: f64) -> Vec<usize> {
    let r: Vec<usize> = (0..time().len())
        .filter(|&i| time()[i] > lo && time()[i] < hi)
        .collect();
    assert!(r.len() > 5, "window {lo}..{hi} s has {} rows", r.len());
    r
}

fn mean(name: &str, rows: &[usize]) -> f64 {
    let s = series(name);
    rows.iter().map(|&i| s[i]).sum::<f64>() / rows.len() as f64
}

/// Deformed position (m) of a structural node at row `i`, from its reference position.
fn position(node: &str, reference: [f64; 3], i: usize) -> [f64; 3] {
    let d = |axis: &str| series(&format!("{node}_{axis}_mm"))[i] * 1e-3;
    [reference[0] + d("ux"), reference[1] + d("uy"), reference[2] + d("uz")]
}

/// Coordinates `(forward, up)` of a node in the boom plane at row `i`: the
/// plane turns with the slew angle `theta` about y, which maps `(x, 0, 0)` to
/// `(x cos theta, 0, -x sin theta)`.
fn planar(node: (&str, [f64; 3]), i: usize) -> [f64; 2] {
    let p = position(node.0, node.1, i);
    let th = slew_angle(i);
    [p[0] * th.cos() - p[2] * th.sin(), p[1]]
}

/// Angle (rad) in the boom plane of the line from `a` to `b` at row `i`.
fn angle(a: (&str, [f64; 3]), b: (&str, [f64; 3]), i: usize) -> f64 {
    let (pa, pb) = (planar(a, i), planar(b, i));
    (pb[1] - pa[1]).atan2(pb[0] - pa[0])
}

/// Slew angle (rad, about +y) from the crank pin of slew cylinder 1 at (0.2, 0.3, 0).
fn slew_angle(i: usize) -> f64 {
    let p = position("crank-1", [0.2, 0.3, 0.0], i);
    (-p[2]).atan2(p[0])
}

/// Seed 003 flow paths (P-A, B-T orifices, Merritt eq. 3-1 turbulent law)
/// for the slew: the cylinder pair has the area `A_A + A_B` on both ports,
/// so in steady slewing the same flow `Q` passes P-A and B-T with equal
/// openings, `p_S - p_a = p_b`, and the pressure difference `dp = p_a - p_b`
/// carries the seal friction of both cylinders, `(A_A + A_B) dp = 2 f(x_dot)`
/// (LuGre model at steady speed, seed 000 eq. 119-120:
/// `F_C + (F_S - F_C) exp(-(x_dot / v_S)^2) + F_v x_dot`). Then
/// `Q = Cd a sqrt((p_S - dp) / rho)`. The crank turns it into the slew rate:
/// with the tangential factors `f_k = n_k . t_k` of the two cylinders (unit
/// axis times the crank pin's direction of motion, 1 at zero slew),
/// `Q = r omega (A_A f_1 + A_B f_2)`. Within 1 % (hose losses ~0.5 %) at
/// slew angles below 20 deg.
#[test]
fn slew_speed_is_the_flow_of_two_symmetric_orifices_over_the_rack_area() {
    let (aa, ab) = (area(0.08), area(0.08) - area(0.04));
    let (r, cap_z) = (0.2, 0.9);
    let a = OPENING_AT_70 * area(3.5e-3) + LEAK_AREA;
    let (fs, fc, fv, vs) = (4800.0, 0.4 * 4800.0, 0.9 * 4800.0, 0.02);
    // fixed point in x_dot (the friction changes little over the iterates)
    let mut x_dot: f64 = 0.0;
    for _ in 0..20 {
        let f = fc + (fs - fc) * (-(x_dot / vs) * (x_dot / vs)).exp() + fv * x_dot;
        let dp = 2.0 * f / (aa + ab);
        x_dot = CD * a * ((P_SUPPLY - dp) / RHO).sqrt() / (aa + ab);
    }
    let q_closed = x_dot * (aa + ab);
    // crank pins at (+-r cos th, -+r sin th) in (x, z), cylinder caps at (+-r, cap_z)
    let factor = |th: f64, side: f64| {
        let pin = [side * r * th.cos(), -side * r * th.sin()];
        let axis = [pin[0] - side * r, pin[1] - cap_z];
        let motion = [-side * th.sin(), -side * th.cos()];
        side * (axis[0] * motion[0] + axis[1] * motion[1]) / axis[0].hypot(axis[1])
    };
    let w: Vec<usize> = rows(1.3, 3.0)
        .into_iter()
        .filter(|&i| slew_angle(i).abs() < 20f64.to_radians())
        .collect();
    assert!(w.len() > 20, "{} rows below 20 deg", w.len());
    let (mut omega, mut omega_closed) = (0.0, 0.0);
    for &i in &w {
        omega += (slew_angle(i + 1) - slew_angle(i - 1)) / (time()[i + 1] - time()[i - 1]);
        let th = slew_angle(i);
        omega_closed += q_closed / (r * (aa * factor(th, 1.0) + ab * factor(th, -1.0)));
    }
    let (omega, omega_closed) = (omega / w.len() as f64, omega_closed / w.len() as f64);
    assert!(
        (omega / omega_closed - 1.0).abs() < 0.01,
        "slew {omega} rad/s, closed form {omega_closed} rad/s"
    );
    // the flow into port A fills cylinder 1's cap end and cylinder 2's rod end
    let q_model = (aa * mean("slew-1_velocity_mm_s", &w) - ab * mean("slew-2_velocity_mm_s", &w)) * 1e-3;
    assert!(
        (q_model / q_closed - 1.0).abs() < 0.01,
        "flow {q_model} vs {q_closed} m^3/s"
    );
}

/// The slew joystick of the recorded duty cycle (`tests/data/forwarder-loader-duty-1.csv`):
/// linear ramps sampled every 10 ms, 0 until 0.5 s, 70 % from 1.0 s to 3.0 s.
fn slew_joystick_ramps(t_end: f64) -> DutyCycle {
    let time_s: Vec<f64> = (0..=(t_end * 100.0).round() as usize)
        .map(|k| k as f64 * 0.01)
        .collect();
    let pct = |t: f64| 70.0 * ((t - 0.5) / 0.5).clamp(0.0, 1.0);
    let values = time_s.iter().map(|&t| pct(t)).collect();
    let zeros = vec![0.0; time_s.len()];
    let mut channels = vec![Channel {
        name: "joy_slew_pct".into(),
        values,
    }];
    for name in ["joy_lift_pct", "joy_tilt_pct", "joy_ext_pct"] {
        channels.push(Channel {
            name: name.into(),
            values: zeros.clone(),
        });
    }
    DutyCycle { time_s, channels }
}

/// Steady slewing on the falling branch of the Stribeck curve (seed 003
/// friction levels at 37 mm/s, below the 70 mm/s where the tanh law's slope
/// turns positive) slides smoothly: with the LuGre bristles (seed 000
/// eq. 118-124, the friction lags the velocity) the slew cylinder's speed
/// under the linear joystick ramps of the recorded duty cycle stays within
/// 5 % of its mean over 2-3 s (the crane's 2.4 Hz swing after the ramp
/// decays to about 3 %; a memoryless Stribeck law chattered there between
/// 0 and 140 mm/s), and that mean is the smoothstep scenario's speed at the
/// same opening within 1 % (the steady flow of the closed form above does
/// not depend on how the joystick got to 70 %).
#[test]
fn slew_under_linear_joystick_ramps_slides_without_stick_slip() {
    let mut m = builtin::find("forwarder-loader").unwrap().build().unwrap();
    let out = run(
        &mut m,
        Some(&slew_joystick_ramps(3.0)),
        &RunOptions::default(),
        &mut |_| {},
    )
    .unwrap();
    let v = &out.quantity("slew-1_velocity_mm_s").unwrap().values;
    let w: Vec<usize> = (0..out.time_s.len())
        .filter(|&i| out.time_s[i] > 2.0 && out.time_s[i] < 3.0)
        .collect();
    assert!(w.len() > 90, "{} rows in 2-3 s", w.len());
    let mean_ramps = w.iter().map(|&i| v[i]).sum::<f64>() / w.len() as f64;
    let worst = w.iter().map(|&i| (v[i] / mean_ramps - 1.0).abs()).fold(0.0, f64::max);
    assert!(
        worst < 0.05,
        "slew-1 speed {mean_ramps} mm/s varies by {:.1} %",
        worst * 100.0
    );
    let mean_scenario = mean("slew-1_velocity_mm_s", &rows(2.0, 3.0));
    assert!(
        (mean_ramps / mean_scenario - 1.0).abs() < 0.01,
        "ramps {mean_ramps} mm/s, scenario {mean_scenario} mm/s"
    );
}

/// Seed 003 relative opening and flow path: in the steady extension stroke
/// (joystick 100 %, spool at 1, opening 1 from the table) the cap-side flow
/// `A_A x_dot` is the P-A orifice flow `Cd A sqrt(2 (p_S - p_A,valve) / rho)`
/// at the valve port pressure, and the rod-side flow `A_B x_dot` the B-T flow
/// `Cd A sqrt(2 p_B,valve / rho)`, within 1 % (oil compression while the
/// chamber pressures settle, leakage and the laminar-turbulent blend of the
/// orifice law: below 0.5 % at these pressure drops).
#[test]
fn extension_speed_is_the_tabled_valve_flow_over_the_piston_areas() {
    let (aa, ab) = (area(0.09), area(0.09) - area(0.05));
    let a = area(3.5e-3) + LEAK_AREA;
    let w = rows(10.0, 11.5);
    assert!((mean("ext-valve_spool_frac", &w) - 1.0).abs() < 1e-3);
    let v = mean("extension_velocity_mm_s", &w) * 1e-3;
    assert!(v > 0.05, "extending at {v} m/s");
    let p_va = mean("p_ext-va_bar", &w) * 1e5;
    let p_vb = mean("p_ext-vb_bar", &w) * 1e5;
    let q_pa = CD * a * (2.0 * (P_SUPPLY - p_va) / RHO).sqrt();
    let q_bt = CD * a * (2.0 * p_vb / RHO).sqrt();
    assert!((aa * v / q_pa - 1.0).abs() < 0.01, "cap flow {} vs P-A {q_pa}", aa * v);
    assert!((ab * v / q_bt - 1.0).abs() < 0.01, "rod flow {} vs B-T {q_bt}", ab * v);
}

/// Seed 003 "Extrusion 1 and 2": extension 2 moves with the velocity of
/// extension 1, so both slides agree (to the follower's penalty compliance,
/// tension / 1e8 N/m: below 0.1 mm) and the tip moves out twice the stroke
/// of extension 1 along the outer boom's axis (within 1 mm of 2 s_1, the
/// rest being the bending of the outer boom under the moving load).
#[test]
fn extension_2_follows_extension_1() {
    let s1 = series("extension-1_slide_mm");
    let s2 = series("extension-2_slide_mm");
    let travel = s1.iter().cloned().fold(f64::MIN, f64::max) - s1[0];
    assert!(travel > 400.0, "extension 1 travels {travel} mm");
    for i in 0..s1.len() {
        assert!(
            (s2[i] - s1[i]).abs() < 0.1,
            "t = {}: {} vs {} mm",
            time()[i],
            s2[i],
            s1[i]
        );
    }
    let w = rows(10.0, 11.5);
    let dt = time()[w[w.len() - 1]] - time()[w[0]];
    let v1 = (s1[w[w.len() - 1]] - s1[w[0]]) / dt;
    let v2 = (s2[w[w.len() - 1]] - s2[w[0]]) / dt;
    assert!((v2 / v1 - 1.0).abs() < 1e-3, "velocities {v1} and {v2} mm/s");
    let v_cylinder = mean("extension_velocity_mm_s", &w);
    assert!(
        (v1 / v_cylinder - 1.0).abs() < 0.01,
        "slide rate {v1} mm/s, cylinder {v_cylinder} mm/s"
    );
    // tip out along the outer boom: ext2-tip relative to jib-tip
    let jib_0 = ("jib-0", [3.1514, 2.7557, 0.0]);
    let jib_tip = ("jib-tip", [5.5946, 1.8664, 0.0]);
    let tip = ("ext2-tip", [6.1584, 1.6612, 0.0]);
    let reach = |i: usize| {
        let (a, b, c) = (planar(jib_0, i), planar(jib_tip, i), planar(tip, i));
        let axis = [b[0] - a[0], b[1] - a[1]];
        let n = axis[0].hypot(axis[1]);
        ((c[0] - b[0]) * axis[0] + (c[1] - b[1]) * axis[1]) / n
    };
    let i_out = (0..s1.len()).max_by(|&a, &b| s1[a].total_cmp(&s1[b])).unwrap();
    let out = (reach(i_out) - reach(0)) * 1e3;
    let expected = 2.0 * (s1[i_out] - s1[0]);
    assert!((out - expected).abs() < 1.0, "tip out {out} mm, 2 s_1 = {expected} mm");
}

/// Seed 003 end collision model `F = K_end d + b_end d_dot`: held against
/// the rod end by the supply pressure (joystick 100 % for a second after the
/// end), the piston rests in the cushion where the contact force carries the
/// pressure force and the load along the axis: with the smoothed spring
/// `K_end (d - delta / 2)` (end_stop.rs), `d = delta / 2 + F / K_end`
/// within 5 % (the gravity of the sliding mass, ~3 % of F, is left out), and
/// the stroke never passes the end by more than that (no overshoot through
/// the cushion: the damper takes the impact). At rest means the stroke
/// stays within 0.1 mm over the window: the boom still swings on the lift
/// and tilt oil columns after the impact (their LuGre seals damp it over
/// about a second) and shakes the piston in the cushion by some 0.05 mm.
#[test]
fn end_stop_stops_the_extension_within_the_cushion() {
    let (aa, ab) = (area(0.09), area(0.09) - area(0.05));
    let (k_end, delta, stroke) = (5e7, 5e-3, 0.6);
    let w = rows(12.9, 13.4);
    let x = series("extension_stroke_mm");
    let (lo, hi) = w
        .iter()
        .fold((f64::MAX, f64::MIN), |(lo, hi), &i| (lo.min(x[i]), hi.max(x[i])));
    assert!(hi - lo < 0.1, "stroke moves over {} mm at the end stop", hi - lo);
    let d = mean("extension_stroke_mm", &w) * 1e-3 - stroke;
    let f = aa * mean("p_ext-a_bar", &w) * 1e5 - ab * mean("p_ext-b_bar", &w) * 1e5;
    let d_closed = delta / 2.0 + f / k_end;
    assert!(f > 0.8 * aa * P_SUPPLY, "pressure force {f} N");
    assert!(
        (d / d_closed - 1.0).abs() < 0.05,
        "penetration {d} m, closed form {d_closed} m"
    );
    let d_max = x.iter().cloned().fold(f64::MIN, f64::max) * 1e-3 - stroke;
    assert!(d_max < 1.05 * d_closed, "largest penetration {d_max} m");
    // the cushion force the cylinder reports is that contact force
    let f_end = mean("extension_end_stop_force_n", &w);
    assert!(
        (f_end / f - 1.0).abs() < 0.05,
        "cushion {f_end} N, pressure force {f} N"
    );
}

/// Intersection of the circles about `c0` (radius `r0`) and `c1` (radius
/// `r1`) nearest to `near`.
fn circles(c0: [f64; 2], r0: f64, c1: [f64; 2], r1: f64, near: [f64; 2]) -> [f64; 2] {
    let (dx, dy) = (c1[0] - c0[0], c1[1] - c0[1]);
    let d = dx.hypot(dy);
    let a = (r0 * r0 - r1 * r1 + d * d) / (2.0 * d);
    let h = (r0 * r0 - a * a).max(0.0).sqrt();
    let (ex, ey) = (dx / d, dy / d);
    let m = [c0[0] + a * ex, c0[1] + a * ey];
    let p = [[m[0] - h * ey, m[1] + h * ex], [m[0] + h * ey, m[1] - h * ex]];
    let dist = |q: [f64; 2]| (q[0] - near[0]).hypot(q[1] - near[1]);
    if dist(p[0]) < dist(p[1]) { p[0] } else { p[1] }
}

fn distance(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// Seed 003 tilt through a four-bar linkage (the lecture's closed-loop
/// kinematics): from the tilt cylinder's pin-to-pin length `L = L_0 + x`
/// and the three pins fixed in the main boom (cylinder cap `C`, rocker pin
/// `R`, outer-boom pin `T1`, where the model has them at each instant), the
/// rocker end `Q` is where the circle of radius `L` about `C` meets the
/// rocker's circle about `R`, and the outer-boom lever end `J` where the
/// coupler's circle about `Q` meets the lever's circle about `T1` (link
/// lengths from the machine file). The outer boom turns with its lever:
/// `angle(T1 J) - angle(T1 J)_ref` matches the turn of its root segment
/// within 0.1 deg over the whole run (measured 0.05 deg, in the combined
/// move: the links, lugs and pins are elastic, ~0.1 mm under the ~60 kN
/// coupler force, and the boom plane is taken at the slew crank, below the
/// pillar's torsion), while the tilt joystick turns it by more than 10 deg.
#[test]
fn four_bar_tilt_follows_the_closed_form_linkage() {
    // reference geometry (machine file), boom plane
    let t1_ref = [3.1514, 2.7557];
    let r_ref = [2.7516, 2.4313];
    let q_ref = [2.9766, 2.1632];
    let j_ref = [3.3478, 2.4181];
    let cap_ref = [1.2339, 2.1129];
    let (l_rq, l_qj, l_tj) = (distance(r_ref, q_ref), distance(q_ref, j_ref), distance(t1_ref, j_ref));
    let l_zero = distance(cap_ref, q_ref) - 0.15; // reference stroke 150 mm
    let lever_ref = (j_ref[1] - t1_ref[1]).atan2(j_ref[0] - t1_ref[0]);
    let root = (("jib-0", [3.1514, 2.7557, 0.0]), ("jib-03", [3.4333, 2.6531, 0.0]));
    let root_ref = (2.6531f64 - 2.7557).atan2(3.4333 - 3.1514);
    let x = series("tilt_stroke_mm");
    let (mut range, mut worst) = ((f64::MAX, f64::MIN), (0.0f64, 0.0));
    for i in 0..time().len() {
        let cap = planar(("tilt-cap", [cap_ref[0], cap_ref[1], 0.0]), i);
        let r = planar(("rocker-0", [r_ref[0], r_ref[1], 0.0]), i);
        let t1 = planar(root.0, i);
        let q = circles(r, l_rq, cap, l_zero + x[i] * 1e-3, q_ref);
        let j = circles(t1, l_tj, q, l_qj, j_ref);
        let closed = (j[1] - t1[1]).atan2(j[0] - t1[0]) - lever_ref;
        let model = angle(root.0, root.1, i) - root_ref;
        if (model - closed).abs() > worst.0 {
            worst = ((model - closed).abs(), time()[i]);
        }
        range = (range.0.min(model), range.1.max(model));
    }
    assert!(
        worst.0 < 0.1f64.to_radians(),
        "outer boom off the linkage by {} deg at t = {} s",
        worst.0.to_degrees(),
        worst.1
    );
    assert!(range.1 - range.0 > 10f64.to_radians(), "tilt range {range:?} rad");
}

/// Every hot spot (EN 1993-1-9 details at the boom roots, the pillar base
/// and the cylinder lugs) reports a finite stress history that the duty
/// cycle cycles by more than 1 MPa (the crane's own weight and the moves).
#[test]
fn hot_spots_report_cycled_weld_stresses() {
    let out = forwarder();
    assert_eq!(out.hot_spots.len(), 7);
    for h in &out.hot_spots {
        assert!(h.curve.starts_with("en1993:"), "{}: {}", h.name, h.curve);
        assert!(h.stress_pa.iter().all(|s| s.is_finite()), "{}", h.name);
        let (lo, hi) = h
            .stress_pa
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), &s| (a.min(s), b.max(s)));
        assert!(hi - lo > 1e6, "{}: range {} Pa", h.name, hi - lo);
    }
}

/// Bad input names the element and the field: a follower of an unknown
/// joint, a joint following itself or both following and slide-driven, and
/// a non-positive end-stop stiffness.
#[test]
fn machine_file_faults_name_the_joint_and_the_cylinder() {
    let text = builtin::find("forwarder-loader").unwrap().text;
    let fault = |t: &str, case: &str| match hydrotwin_core::machine::Machine::from_text(
        t,
        hydrotwin_core::machine::Format::Toml,
    ) {
        Ok(_) => panic!("{case}: the machine was accepted"),
        Err(e) => e.to_string(),
    };
    let unknown = text.replace("follows = \"extension-1\"", "follows = \"extension-9\"");
    let e = fault(&unknown, "unknown leader");
    assert!(e.contains("extension-2") && e.contains("extension-9"), "{e}");
    let itself = text.replace("follows = \"extension-1\"", "follows = \"extension-2\"");
    let e = fault(&itself, "self follower");
    assert!(e.contains("cannot follow itself"), "{e}");
    let both = text.replace(
        "follows = \"extension-1\"",
        "follows = \"extension-1\"\nslide = \"joy_ext\"",
    );
    let e = fault(&both, "follower and slide");
    assert!(e.contains("extension-2") && e.contains("slide"), "{e}");
    let stiff = text.replacen("stiffness_n_m = 5.0e7", "stiffness_n_m = -1.0", 1);
    let e = fault(&stiff, "negative end stop");
    assert!(e.contains("slew-1") && e.contains("end_stop"), "{e}");
}
