//! Large rigid motion in time: the reduced beam as a compound pendulum,
//! hinged at its root (the frame node, rotation about z free) and released
//! horizontal under gravity -y, swings through +-90 degrees. Its period is
//! that of the rigid compound pendulum (e.g. Thornton & Marion, Classical
//! Dynamics, 4.4): `T = 4 sqrt(J / (m g L/2)) K(sin(theta0 / 2))`,
//! `J = rho A L^3 / 3 + rho I3 L`, with `K` the complete elliptic integral
//! of the first kind, `K(k) = pi / (2 AGM(1, sqrt(1 - k^2)))`.
//!
//! ```text
//!   hinge o=============o   released at rest, theta0 = 90 deg from hanging
//!         |
//!         | g
//! ```

use nalgebra::Vector3;

use super::*;
use crate::model::Prescribed;
use crate::solve::{SecondOrderScheme, State, StepControl, TransientOptions, solve_transient};

fn agm(mut a: f64, mut b: f64) -> f64 {
    while (a - b).abs() > 1e-15 * a {
        (a, b) = (0.5 * (a + b), (a * b).sqrt());
    }
    a
}

/// Periods from the times of successive upward zero crossings of the angle
/// agree with the closed form within 1e-4: the beam stretches and bends
/// under gravity and the swing's centrifugal load by ~1e-5 of its length, the
/// frame's velocity terms left out of the inertia do not act on the swing of
/// a straight beam, and generalized-alpha with 800 steps per period keeps
/// the period error near `(omega h)^2 / 12 ~ 5e-6`; measured 1.1e-5.
#[test]
fn reduced_beam_swings_with_the_rigid_compound_pendulum_period() {
    let n = 8;
    let cb = CraigBampton::new(straight_beam(n, vec![0]), 2).unwrap();
    let mut model = Model::new();
    let root = add_node(&mut model, "root", 1e-3, 1e-3);
    let q = add_modal_unknowns(&mut model, "arm", 2, 1e-3);
    let g = 9.81;
    let body = ReducedBody::new("arm", cb, &[root], &q, Vector3::new(0.0, -g, 0.0), 0.05).unwrap();
    model.add_element(Box::new(body)).unwrap();
    for id in root.translation.iter().chain(&root.rotation[..2]) {
        model.prescribe(*id, Prescribed::Constant(0.0)).unwrap();
    }
    let (m, l) = (RHO * area() * LENGTH, LENGTH);
    let j = RHO * area() * l.powi(3) / 3.0 + RHO * i3() * l;
    let theta0 = std::f64::consts::FRAC_PI_2;
    let k = (theta0 / 2.0).sin();
    let elliptic_k = std::f64::consts::PI / (2.0 * agm(1.0, (1.0 - k * k).sqrt()));
    let period = 4.0 * (j / (m * g * l / 2.0)).sqrt() * elliptic_k;
    // released horizontal: angle from the hanging position is 90 deg, rz = 0
    let options = TransientOptions {
        second_order: SecondOrderScheme::GeneralizedAlpha { rho_inf: 0.8 },
        step: StepControl::Fixed(period / 800.0),
        ..TransientOptions::default()
    };
    let rz = root.rotation[2].0;
    let mut crossings = Vec::new();
    let mut last: Option<(f64, f64)> = None;
    solve_transient(&model, &State::zeros(model.len(), 0.0), 2.3 * period, &options, |s| {
        // angle from hanging: rz + pi/2; count upward crossings of the hanging position
        let a = s.u[rz] + theta0;
        if let Some((t0, a0)) = last
            && a0 < 0.0
            && a >= 0.0
        {
            crossings.push(t0 + (s.t - t0) * (-a0) / (a - a0));
        }
        last = Some((s.t, a));
    })
    .unwrap();
    assert!(crossings.len() >= 2, "{crossings:?}");
    let measured = crossings[1] - crossings[0];
    assert!(
        (measured / period - 1.0).abs() < 1e-4,
        "period {measured} s vs {period} s"
    );
}
