//! Mass content and input faults of the reduction.

use nalgebra::{DVector, Vector3};

use super::*;

/// Constraint modes reproduce a rigid translation exactly, so the reduced
/// mass carries the whole mass: `r^T M^ r = rho A L` for a unit rigid
/// translation `r` of the interface nodes (modal part zero), and
/// `K^ r = 0`.
#[test]
fn reduced_mass_carries_the_total_mass_and_rigid_translation_is_stress_free() {
    let cb = CraigBampton::new(straight_beam(10, vec![0, 5, 10]), 4).unwrap();
    for d in 0..3 {
        let mut r = DVector::zeros(cb.len());
        for k in 0..3 {
            r[6 * k + d] = 1.0;
        }
        let m = r.dot(&(cb.mass() * &r));
        let total = RHO * area() * LENGTH;
        assert!((m / total - 1.0).abs() < 1e-12, "{m} vs {total}");
        let f = cb.stiffness() * &r;
        assert!(f.amax() < 1e-6 * E * area(), "{f}");
    }
}

#[test]
fn too_many_modes_names_the_body_and_counts() {
    let err = CraigBampton::new(straight_beam(2, vec![0, 2]), 7).unwrap_err();
    assert_eq!(
        err,
        ReducedError::TooManyModes {
            body: "arm".into(),
            requested: 7,
            available: 6
        }
    );
    assert!(err.to_string().contains("arm"));
}

#[test]
fn bad_substructures_are_rejected_with_the_fault_named() {
    let missing = CraigBampton::new(straight_beam(4, vec![0, 9]), 1).unwrap_err();
    assert!(
        missing.to_string().contains("interface node 9 does not exist"),
        "{missing}"
    );
    let twice = CraigBampton::new(straight_beam(4, vec![0, 0]), 1).unwrap_err();
    assert!(twice.to_string().contains("listed twice"), "{twice}");
    let mut loose = straight_beam(4, vec![0]);
    loose.positions.push(Vector3::new(5.0, 0.0, 0.0));
    loose.positions.push(Vector3::new(6.0, 0.0, 0.0));
    loose.beams.push(SubstructureBeam {
        name: "island".into(),
        nodes: [5, 6],
        orientation: crate::mech::BeamOrientation::Auxiliary(Vector3::y()),
        section: section(),
    });
    let err = CraigBampton::new(loose, 1).unwrap_err();
    assert!(matches!(err, ReducedError::NotHeldByInterface { .. }), "{err}");
    let cb = CraigBampton::new(straight_beam(4, vec![0, 4]), 2).unwrap();
    let nodes = [crate::mech::reduced::substructure::local_node(0)];
    let err = ReducedBody::new("arm", cb, &nodes, &[], Vector3::zeros(), 0.0).unwrap_err();
    assert!(
        err.to_string()
            .contains("interface node list has 1 entries, 2 expected"),
        "{err}"
    );
}
