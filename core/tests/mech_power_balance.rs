//! Energy outputs of every structural element against its own residual
//! (model::energy_check): the port power `R . v` equals the rate of the
//! reported kinetic, strain and potential energies (plus reported losses) at
//! random states with large rotations. For a Lagrangian element the residual
//! is `d/dt(dT/dv) - dT/du + dV/du` (seed 000 eq. 28-37), so
//! `R . v = d/dt(T + V)` holds exactly; the rates are central differences
//! along the motion with a 1 us step, so the tolerance 1e-6 is set by
//! their truncation error.

use hydrotwin_core::mech::{
    BeamOrientation, Gravity, GravityPoint, Hinge, LengthControlledRod, MomentKind, NodalLoad, NodeDofs, OffsetBeam,
    PointMass, ReissnerBeam, SectionProperties, TranslationalSpring, add_node,
};
use hydrotwin_core::model::energy_check::{PortRow, check_power_balance};
use hydrotwin_core::model::jacobian_check::StateBox;
use hydrotwin_core::model::{Element, Model, Signals};
use nalgebra::{Matrix3, Vector3};

const TOL: f64 = 1e-6;

fn section() -> SectionProperties {
    SectionProperties {
        ea: 50.0,
        ga2: 30.0,
        ga3: 20.0,
        gj: 4.0,
        ei2: 5.0,
        ei3: 7.0,
        rho_a: 2.0,
        rho_j2: 0.3,
        rho_j3: 0.5,
    }
}

fn two_nodes() -> [NodeDofs; 2] {
    let mut model = Model::new();
    [
        add_node(&mut model, "node-1", 1e-3, 1e-3),
        add_node(&mut model, "node-2", 1e-3, 1e-3),
    ]
}

/// Node states: displacements, rotation vectors up to |Psi| ~ 2.6, rates and accelerations.
fn node_box(nodes: usize) -> StateBox {
    let mut b = StateBox::default();
    for _ in 0..nodes {
        for _ in 0..3 {
            b.u.push((-0.3, 0.3));
            b.v.push((-2.0, 2.0));
            b.a.push((-3.0, 3.0));
        }
        for _ in 0..3 {
            b.u.push((-1.5, 1.5));
            b.v.push((-2.0, 2.0));
            b.a.push((-3.0, 3.0));
        }
    }
    b
}

fn check(element: &dyn Element, ranges: &StateBox) {
    let rows = vec![PortRow::Mechanical; element.unknowns().len()];
    let worst = check_power_balance(element, &Signals::new(), &rows, ranges, 12, 0x5eed, TOL, |_, _, _| {})
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(worst < TOL);
}

/// Reissner beam: strain energy `L (G.D G + K.D K) / 2` and kinetic energy
/// with the residual's mass (consistent translation, lumped rotary inertia).
#[test]
fn reissner_beam_power_is_the_rate_of_strain_and_kinetic_energy() {
    let beam = ReissnerBeam::new(
        "beam-1",
        two_nodes(),
        [Vector3::new(0.1, -0.2, 0.3), Vector3::new(1.2, 0.4, -0.1)],
        BeamOrientation::Auxiliary(Vector3::new(0.0, 0.0, 1.0)),
        section(),
    )
    .unwrap();
    check(&beam, &node_box(2));
}

/// Offset beam (seed eq. 38-46): the same energies of the beam between the
/// slave points moving with the rigid offsets.
#[test]
fn offset_beam_power_is_the_rate_of_strain_and_kinetic_energy() {
    let beam = OffsetBeam::new(
        "offset-1",
        two_nodes(),
        [Vector3::new(0.0, 0.0, 0.0), Vector3::new(1.0, 0.1, 0.0)],
        [Vector3::new(0.1, 0.2, -0.15), Vector3::new(0.9, 0.35, 0.1)],
        BeamOrientation::Auxiliary(Vector3::new(0.0, 1.0, 0.3)),
        section(),
    )
    .unwrap();
    check(&beam, &node_box(2));
}

/// Hinge springs (translation, tilt, sprung axial rotation).
#[test]
fn hinge_power_is_the_rate_of_its_spring_energy() {
    let hinge = Hinge::new(
        "hinge-1",
        two_nodes(),
        [Vector3::zeros(), Vector3::new(0.1, -0.05, 0.2)],
        Vector3::new(0.2, 1.0, 0.3),
        100.0,
        40.0,
        Some(3.0),
    )
    .unwrap();
    check(&hinge, &node_box(2));
}

/// Rod of fixed unstressed length: Green-strain energy `EA L e^2 / 2`
/// (eq. 47-54) and the kinetic energy of its consistent mass.
#[test]
fn rod_power_is_the_rate_of_its_strain_and_kinetic_energy() {
    let n = two_nodes();
    let rod = LengthControlledRod::new(
        "rod-1",
        [n[0].translation, n[1].translation],
        [Vector3::zeros(), Vector3::new(1.0, 0.5, 0.2)],
        1e3,
        3.0,
        None,
    )
    .unwrap();
    check(&rod, &StateBox::uniform(6, (-0.3, 0.3), (-1.0, 1.0), (-2.0, 2.0)));
}

/// Spring-damper: spring energy plus damper dissipation `c (d')^2`.
#[test]
fn spring_damper_power_is_spring_energy_rate_plus_damper_loss() {
    let n = two_nodes();
    let spring = TranslationalSpring::new(
        "spring-1",
        [n[0].translation, n[1].translation],
        Vector3::new(10.0, 20.0, 30.0),
        Vector3::new(1.0, 0.0, 2.0),
    )
    .unwrap();
    check(&spring, &StateBox::uniform(6, (-1.0, 1.0), (-1.0, 1.0), (-1.0, 1.0)));
}

/// Point mass with a full inertia tensor: `m v.v / 2 + W.J W / 2`; the
/// gyroscopic moment does no work.
#[test]
fn point_mass_power_is_the_rate_of_its_kinetic_energy() {
    let j = Matrix3::new(3.0, 0.2, -0.1, 0.2, 2.0, 0.3, -0.1, 0.3, 1.5);
    let mass = PointMass::new("mass-1", two_nodes()[0], 5.0, j).unwrap();
    check(&mass, &node_box(1));
}

/// Gravity on a node point and an offset point (lever `R z`): potential energy.
#[test]
fn gravity_power_is_the_rate_of_its_potential_energy() {
    let n = two_nodes();
    let points = [
        GravityPoint::at_node(n[0].translation, 2.0),
        GravityPoint {
            translation: n[1].translation,
            rotation: Some(n[1].rotation),
            offset: Vector3::new(0.3, -0.2, 0.5),
            mass: 4.0,
        },
    ];
    let g = Gravity::new("gravity", Vector3::new(0.0, 0.0, -9.81), None, &points).unwrap();
    check(&g, &StateBox::uniform(9, (-1.5, 1.5), (-1.0, 1.0), (-1.0, 1.0)));
}

/// Nodal loads (spatial and follower moments) supply `-R . v`.
#[test]
fn nodal_load_supplies_its_force_and_moment_power() {
    for kind in [MomentKind::Spatial, MomentKind::Follower] {
        let load = NodalLoad::new(
            "load-1",
            two_nodes()[1],
            Vector3::new(1.0, -2.0, 3.0),
            Vector3::new(0.5, 2.0, -1.0),
            kind,
            None,
        )
        .unwrap();
        check(&load, &node_box(1));
    }
}
