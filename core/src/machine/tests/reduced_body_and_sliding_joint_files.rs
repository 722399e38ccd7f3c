//! Machine files with a reduced flexible body and a sliding joint.
//!
//! ```text
//!   fixed |==========================o-> P (+y)   16 beams: full model, or one
//!          root                      tip          reduced body on root and tip
//!
//!   fixed a o------------> b (slides along x, slide from input "ext", mm)
//! ```
//!
//! The reduced cantilever's static tip deflection equals the same
//! cantilever written as 16 beams (Craig-Bampton constraint modes are exact
//! for interface loads, seed 001 eq. 2.10); its recovered root moment is `P (L - L/32)`
//! at the first beam's midpoint; the slide follows its input.

use crate::machine::{Format, Machine};
use crate::solve::{State, StaticOptions, solve_static};

const P: f64 = 20.0;
const N: usize = 16;

fn header() -> String {
    String::from(
        "name = \"arm\"\n\
         [[structure.materials]]\nid = \"steel\"\nyoungs_modulus_gpa = 210.0\npoisson_ratio = 0.3\ndensity_kg_m3 = 7850.0\n\
         [[structure.sections]]\nid = \"tube\"\nmaterial = \"steel\"\n\
         geometry = { shape = \"rectangular_tube\", width_mm = 60.0, height_mm = 100.0, wall_mm = 5.0 }\n\
         [[structure.supports]]\nnode = \"root\"\n\
         [[structure.nodes]]\nid = \"root\"\nposition_m = [0.0, 0.0, 0.0]\n\
         [[structure.nodes]]\nid = \"tip\"\nposition_m = [2.0, 0.0, 0.0]\n",
    ) + &format!(
        "[[structure.elements]]\ntype = \"load\"\nid = \"tip-load\"\nnode = \"tip\"\nforce_n = [0.0, {P}, 0.0]\n"
    )
}

fn node_name(i: usize) -> String {
    match i {
        0 => "root".into(),
        i if i == N => "tip".into(),
        i => format!("m{i}"),
    }
}

fn full_file() -> String {
    let mut s = header();
    for i in 1..N {
        s += &format!(
            "[[structure.nodes]]\nid = \"m{i}\"\nposition_m = [{}, 0.0, 0.0]\n",
            2.0 * i as f64 / N as f64
        );
    }
    for i in 0..N {
        s += &format!(
            "[[structure.elements]]\ntype = \"beam\"\nid = \"b{i}\"\nnodes = [\"{}\", \"{}\"]\nsection = \"tube\"\naxis2 = [0.0, 0.0, 1.0]\n",
            node_name(i),
            node_name(i + 1)
        );
    }
    s
}

fn reduced_file() -> String {
    let mut s = header();
    s += "[[reduced_bodies]]\nid = \"arm\"\ninterface = [\"root\", \"tip\"]\nmodes = 4\ndamping_ratio = 0.02\n";
    for i in 1..N {
        s += &format!(
            "[[reduced_bodies.nodes]]\nid = \"m{i}\"\nposition_m = [{}, 0.0, 0.0]\n",
            2.0 * i as f64 / N as f64
        );
    }
    for i in 0..N {
        s += &format!(
            "[[reduced_bodies.beams]]\nid = \"b{i}\"\nnodes = [\"{}\", \"{}\"]\nsection = \"tube\"\naxis2 = [0.0, 0.0, 1.0]\n",
            node_name(i),
            node_name(i + 1)
        );
    }
    s
}

fn tip_and_quantities(text: &str) -> (f64, Machine, State) {
    let m = Machine::from_text(text, Format::Toml).unwrap();
    let sol = solve_static(&m.model, &m.initial, &[], &StaticOptions::default(), |_| {}).unwrap();
    let tip = m.structural_nodes.iter().find(|n| n.id == "tip").unwrap();
    (sol.state.u[tip.dofs.translation[1].0], m, sol.state)
}

#[test]
fn reduced_body_machine_file_matches_the_beam_cantilever_file() {
    let (full, _, _) = tip_and_quantities(&full_file());
    let (reduced, m, state) = tip_and_quantities(&reduced_file());
    assert!((reduced / full - 1.0).abs() < 1e-6, "{reduced} vs {full}");
    // stress recovery is reported as quantities of the body
    let values = m.quantity_values(&state);
    let at = m.quantities.iter().position(|q| q.name == "arm_b0_M2_n_m").unwrap();
    let expected = P * (2.0 - 1.0 / N as f64);
    assert!(
        (values[at].abs() / expected - 1.0).abs() < 1e-5,
        "{} vs {expected}",
        values[at]
    );
    assert!(m.quantities.iter().any(|q| q.name == "arm_b15_N_n"));
}

#[test]
fn sliding_joint_follows_its_slide_input() {
    let text = "name = \"telescope\"\n\
        [[inputs]]\nid = \"ext\"\nunit = \"mm\"\nscenario = { kind = \"constant\", value = 250.0 }\n\
        [[structure.nodes]]\nid = \"a\"\nposition_m = [0.0, 0.0, 0.0]\n\
        [[structure.nodes]]\nid = \"b\"\nposition_m = [1.0, 0.0, 0.0]\n\
        [[structure.supports]]\nnode = \"a\"\n\
        [[sliding_joints]]\nid = \"ext1\"\nnodes = [\"a\", \"b\"]\naxis = [1.0, 0.0, 0.0]\n\
        translation_stiffness_n_m = 1e9\nrotation_stiffness_n_m_rad = 1e8\nslide = \"ext\"\n";
    let m = Machine::from_text(text, Format::Toml).unwrap();
    let sol = solve_static(&m.model, &m.initial, &[], &StaticOptions::default(), |_| {}).unwrap();
    let b = m.structural_nodes.iter().find(|n| n.id == "b").unwrap();
    assert!((sol.state.u[b.dofs.translation[0].0] - 0.25).abs() < 1e-12);
    let values = m.quantity_values(&sol.state);
    let at = m.quantities.iter().position(|q| q.name == "ext1_slide_mm").unwrap();
    assert!((values[at] - 250.0).abs() < 1e-9, "{}", values[at]);
}

#[test]
fn reduced_body_faults_name_the_body_and_the_node() {
    let text = reduced_file().replace("nodes = [\"m3\", \"m4\"]", "nodes = [\"m3\", \"m40\"]");
    let err = Machine::from_text(&text, Format::Toml).unwrap_err().to_string();
    assert!(err.contains("reduced_bodies[0] (arm)") && err.contains("m40"), "{err}");
}

/// A hot spot at the root weld of beam `b0`: without `body` on the beam
/// file, with `body = "arm"` on the reduced file. Both give the bending
/// stress of the cantilever root, `sigma = P L x3 / I2` (x3 = 50 mm,
/// `I2 = (60 x 100^3 - 50 x 90^3) / 12 mm^4`), within 1e-5, and agree with
/// each other within 1e-5 (measured 4e-6: the reduced body's interface-load
/// statics are exact, seed 001 eq. 2.10, but linear, while the beams are
/// geometrically exact; docs/reduced-body.md reports resultants to 1e-5).
#[test]
fn hot_spot_on_a_reduced_body_beam_gives_the_root_bending_stress() {
    let hot_spot = |body: &str| {
        format!(
            "[[hot_spots]]\nid = \"root-weld\"\n{body}element = \"b0\"\nat_node = \"root\"\npoint = \"top-left\"\ncurve = \"en1993:71\"\n"
        )
    };
    let i2 = (0.06 * 0.1f64.powi(3) - 0.05 * 0.09f64.powi(3)) / 12.0;
    let expected = P * 2.0 * 0.05 / i2;
    let mut stresses = Vec::new();
    for text in [
        full_file() + &hot_spot(""),
        reduced_file() + &hot_spot("body = \"arm\"\n"),
    ] {
        let (_, m, state) = tip_and_quantities(&text);
        let s = crate::twin::hot_spot_stresses(&m, &state)[0];
        assert!((s.abs() / expected - 1.0).abs() < 1e-5, "{s} Pa vs {expected} Pa");
        stresses.push(s);
    }
    assert!((stresses[1] / stresses[0] - 1.0).abs() < 1e-5, "{stresses:?}");
}

/// A hot spot naming a body that is not a reduced body, or a beam the body
/// does not have, is a fault naming the hot spot and what it refers to.
#[test]
fn hot_spot_faults_name_the_body_and_the_beam() {
    let text = reduced_file()
        + "[[hot_spots]]\nid = \"a\"\nbody = \"nope\"\nelement = \"b0\"\ncurve = \"en1993:71\"\npoint = \"top-left\"\n\
           [[hot_spots]]\nid = \"b\"\nbody = \"arm\"\nelement = \"b99\"\ncurve = \"en1993:71\"\npoint = \"top-left\"\n";
    let err = Machine::from_text(&text, Format::Toml).unwrap_err().to_string();
    assert!(
        err.contains("hot_spots[0] (a)") && err.contains("\"nope\", which is not a reduced body"),
        "{err}"
    );
    assert!(
        err.contains("hot_spots[1] (b)") && err.contains("\"b99\" is not a beam of reduced body \"arm\""),
        "{err}"
    );
}
