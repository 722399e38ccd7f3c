//! Hot-spot stresses against beam theory closed forms (Timoshenko & Gere,
//! Mechanics of Materials: `sigma = M c / I`, `tau = T r / J`), through
//! machine files so the description, the builder and the stress recovery
//! are checked together.

use crate::machine::{Format, Machine, MachineError};
use crate::solve::{NewtonOptions, State, StaticOptions, solve_static};
use crate::twin::hot_spot_stresses;

fn statics(m: &Machine) -> State {
    let options = StaticOptions {
        newton: NewtonOptions {
            line_search: false,
            modified: false,
            ..NewtonOptions::default()
        },
        ..StaticOptions::default()
    };
    solve_static(&m.model, &m.initial, &[], &options, |_| {}).unwrap().state
}

const CANTILEVER: &str = include_str!("../../../docs/examples/cantilever.toml");

/// The example cantilever (2 m, 60 x 100 x 5 mm tube, P = 1 kN down at the
/// tip): at the root the bending moment is `P L`, so the outer fibre on the
/// compression side (section axis 3 = -y, point `top-left` at `x3 = +h/2`)
/// carries `sigma = -P L (h/2) / I` = -37.0 MPa; the SCF scales it; at the
/// free end the moment vanishes. Tolerance 0.2%: the tip rotates by 5 mrad,
/// so geometric nonlinearity changes the root moment by far less.
#[test]
fn cantilever_root_stress_is_p_l_c_over_i() {
    let text = format!(
        "{CANTILEVER}\n\
         [[hot_spots]]\nid = \"root-weld\"\nelement = \"beam-1\"\nat_node = \"root\"\npoint = \"top-left\"\nscf = 1.0\ncurve = \"iiw:FAT90\"\n\
         [[hot_spots]]\nid = \"root-weld-scf\"\nelement = \"beam-1\"\nposition = 0.0\nx2_mm = 30.0\nx3_mm = 50.0\nscf = 1.6\ncurve = \"en1993:71\"\n\
         [[hot_spots]]\nid = \"tip\"\nelement = \"beam-8\"\nat_node = \"tip\"\npoint = \"top-left\"\ncurve = \"dnv:D\"\n"
    );
    let m = Machine::from_text(&text, Format::Toml).unwrap();
    let s = statics(&m);
    let stress = hot_spot_stresses(&m, &s);
    let (b, h, t) = (0.06_f64, 0.1_f64, 0.005_f64);
    let i = (b * h.powi(3) - (b - 2.0 * t) * (h - 2.0 * t).powi(3)) / 12.0;
    let expected = -1000.0 * 2.0 * (h / 2.0) / i;
    assert!(
        (stress[0] / expected - 1.0).abs() < 2e-3,
        "{} Pa vs {expected} Pa",
        stress[0]
    );
    assert!((stress[1] / (1.6 * expected) - 1.0).abs() < 2e-3, "{}", stress[1]);
    assert!(stress[2].abs() < 1e-3 * expected.abs(), "tip {} Pa", stress[2]);
    assert_eq!(m.hot_spots[0].position, 0.0);
    assert_eq!(m.hot_spots[2].position, 1.0);
}

/// A 1 m steel circular tube (100 x 5 mm) fixed at one end with a torque
/// `T` = 2 kN m at the other: with shear asked for and no normal stress,
/// the hot-spot stress is the principal stress `tau = T r / J`
/// (`J = pi (D^4 - d^4) / 32`) = 2.68 MPa, within 1e-4; without shear it is
/// the (vanishing) normal stress.
#[test]
fn tube_torsion_shear_is_t_r_over_j() {
    let mut text = String::from(
        "name = \"tube\"\n\
         [[structure.materials]]\nid = \"steel\"\nyoungs_modulus_gpa = 210.0\npoisson_ratio = 0.3\ndensity_kg_m3 = 7850.0\n\
         [[structure.sections]]\nid = \"tube\"\nmaterial = \"steel\"\n\
         geometry = { shape = \"circular_tube\", outer_diameter_mm = 100.0, wall_mm = 5.0 }\n\
         [[structure.supports]]\nnode = \"n0\"\n",
    );
    for i in 0..=4 {
        text += &format!(
            "[[structure.nodes]]\nid = \"n{i}\"\nposition_m = [{}, 0.0, 0.0]\n",
            0.25 * i as f64
        );
    }
    for i in 0..4 {
        text += &format!(
            "[[structure.elements]]\ntype = \"beam\"\nid = \"b{i}\"\nnodes = [\"n{i}\", \"n{}\"]\nsection = \"tube\"\n",
            i + 1
        );
    }
    text += "[[structure.elements]]\ntype = \"load\"\nid = \"torque\"\nnode = \"n4\"\nforce_n = [0.0, 0.0, 0.0]\nmoment_n_m = [2000.0, 0.0, 0.0]\n\
             [[hot_spots]]\nid = \"weld\"\nelement = \"b0\"\nposition = 0.0\npoint = \"p90\"\ncurve = \"iiw:FAT80\"\nshear = true\n\
             [[hot_spots]]\nid = \"weld-normal\"\nelement = \"b0\"\nposition = 0.0\npoint = \"p90\"\ncurve = \"iiw:FAT80\"\n";
    let m = Machine::from_text(&text, Format::Toml).unwrap();
    let s = statics(&m);
    let stress = hot_spot_stresses(&m, &s);
    let (d_o, d_i) = (0.1_f64, 0.09_f64);
    let j = std::f64::consts::PI * (d_o.powi(4) - d_i.powi(4)) / 32.0;
    let tau = 2000.0 * (d_o / 2.0) / j;
    assert!((stress[0] / tau - 1.0).abs() < 1e-4, "{} Pa vs {tau} Pa", stress[0]);
    assert!(stress[1].abs() < 1e-3 * tau, "normal {} Pa", stress[1]);
}

/// Every fault of the hot spots and sensors is named.
#[test]
fn hot_spot_and_sensor_faults_are_named() {
    let text = format!(
        "{CANTILEVER}\n\
         [[hot_spots]]\nid = \"a\"\nelement = \"tip-load\"\ncurve = \"iiw:FAT90\"\npoint = \"top-left\"\n\
         [[hot_spots]]\nid = \"b\"\nelement = \"beam-1\"\nposition = 1.5\npoint = \"middle\"\ncurve = \"iiw:FAT7\"\nscf = -1.0\n\
         [[hot_spots]]\nid = \"c\"\nelement = \"beam-1\"\nat_node = \"n5\"\nx2_mm = 1.0\ncurve = \"dnv:D\"\n\
         [[sensors]]\nid = \"s1\"\nquantity = \"tip_uy_mm\"\nchannel = \"tip_bar\"\n\
         [[sensors]]\nid = \"s2\"\nquantity = \"nowhere_mm\"\nchannel = \"tip_y\"\n"
    );
    let Err(MachineError::Invalid(faults)) = Machine::from_text(&text, Format::Toml) else {
        panic!("faults expected");
    };
    let all: Vec<String> = faults.iter().map(ToString::to_string).collect();
    let has = |s: &str| all.iter().any(|f| f.contains(s));
    assert!(
        has("hot_spots[0] (a): element \"tip-load\" is not a beam or offset beam"),
        "{all:#?}"
    );
    assert!(
        has("hot_spots[1] (b): position must lie in [0, 1], got 1.5"),
        "{all:#?}"
    );
    assert!(
        has("hot_spots[1] (b): section \"tube\" has no point \"middle\""),
        "{all:#?}"
    );
    assert!(
        has("hot_spots[1] (b): curve \"iiw:FAT7\" is not a known S-N curve"),
        "{all:#?}"
    );
    assert!(has("hot_spots[1] (b): scf must be a positive number"), "{all:#?}");
    assert!(
        has("hot_spots[2] (c): at_node \"n5\" is not a node of element \"beam-1\""),
        "{all:#?}"
    );
    assert!(has("hot_spots[2] (c): give the section point"), "{all:#?}");
    assert!(
        has("sensors[0] (s1): channel \"tip_bar\" is in bar, quantity \"tip_uy_mm\" in mm"),
        "{all:#?}"
    );
    assert!(
        has("sensors[1] (s2): quantity \"nowhere_mm\" is not an output"),
        "{all:#?}"
    );
    assert!(
        has("sensors[1] (s2): channel \"tip_y\" does not end in a unit suffix"),
        "{all:#?}"
    );
}
