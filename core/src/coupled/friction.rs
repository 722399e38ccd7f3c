//! Seal friction of a cylinder, chosen per cylinder: Olsson/LuGre with a
//! bristle state ([`LuGreFriction`]), static tanh/Stribeck
//! ([`TanhFriction`]), or none. Either is scaled by the pressure factor
//! `f_pr = 1 + k_pr (p_A + p_B)` (seed 000 eq. 116-117):
//! `F_friction = f_pr(p_A, p_B) f_m(v, z)`.

use serde::{Deserialize, Serialize};

use crate::model::ParameterSpec;

use super::error::ParameterFault;
use super::lugre::LuGreFriction;
use super::tanh_friction::TanhFriction;

/// Pressure-independent friction `f_m` (N) and its partials by the piston
/// velocity (N s/m) and by the bristle deflection (N/m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SealFriction {
    /// `f_m`, N.
    pub force: f64,
    /// `d f_m / dv`, N s/m.
    pub d_velocity: f64,
    /// `d f_m / dz`, N/m.
    pub d_bristle: f64,
}

/// The bristle state equation `dz/dt = phi(v, z)` and its partials.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BristleRate {
    /// `phi`, m/s.
    pub rate: f64,
    /// `d phi / dv`, dimensionless.
    pub d_velocity: f64,
    /// `d phi / dz`, 1/s.
    pub d_bristle: f64,
}

/// The friction model of one cylinder.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "snake_case")]
pub enum Friction {
    /// No seal friction (ideal cylinder).
    None,
    /// Olsson/LuGre dynamic friction with a bristle unknown (seed 000 eq. 116-120).
    #[serde(rename = "lugre")]
    LuGre(LuGreFriction),
    /// Static tanh/Stribeck friction (seed 001 eq. 2.15, seed 003).
    Tanh(TanhFriction),
}

impl Friction {
    /// Name for messages.
    pub fn name(&self) -> &'static str {
        match self {
            Friction::None => "none",
            Friction::LuGre(_) => "LuGre",
            Friction::Tanh(_) => "tanh",
        }
    }

    /// True when the model needs a bristle deflection unknown.
    pub fn has_bristle(&self) -> bool {
        matches!(self, Friction::LuGre(_))
    }

    /// `k_pr`, 1/Pa.
    pub fn pressure_coefficient(&self) -> f64 {
        match self {
            Friction::None => 0.0,
            Friction::LuGre(f) => f.pressure_coefficient,
            Friction::Tanh(f) => f.pressure_coefficient,
        }
    }

    pub(crate) fn validate(&self) -> Result<(), ParameterFault> {
        match self {
            Friction::None => Ok(()),
            Friction::LuGre(f) => f.validate(),
            Friction::Tanh(f) => f.validate(),
        }
    }

    /// `f_m` in steady sliding at velocity `v` (LuGre: the bristles at
    /// their steady deflection), N.
    pub fn steady_force(&self, v: f64) -> f64 {
        match self {
            Friction::None => 0.0,
            Friction::LuGre(f) => f.steady_force(v),
            Friction::Tanh(f) => f.force(v).force,
        }
    }

    /// `f_m(v, z)` and, for LuGre, the bristle rate. `z` is ignored by the
    /// models without a bristle.
    pub fn evaluate(&self, v: f64, z: f64) -> (SealFriction, Option<BristleRate>) {
        match self {
            Friction::None => (
                SealFriction {
                    force: 0.0,
                    d_velocity: 0.0,
                    d_bristle: 0.0,
                },
                None,
            ),
            Friction::LuGre(f) => {
                let (m, b) = f.force(v, z);
                (m, Some(b))
            }
            Friction::Tanh(f) => (f.force(v), None),
        }
    }
}

/// The friction levels calibration may move, in [`Friction::parameter_specs`] order.
const LEVELS: [ParameterSpec; 3] = [
    ParameterSpec::new("friction.static_force", "N"),
    ParameterSpec::new("friction.coulomb_force", "N"),
    ParameterSpec::new("friction.viscous_coefficient", "N s/m"),
];

impl Friction {
    /// The parameters calibration may move: static and Coulomb levels and the
    /// viscous coefficient (none without friction).
    pub fn parameter_specs(&self) -> Vec<ParameterSpec> {
        match self {
            Friction::None => Vec::new(),
            _ => LEVELS.to_vec(),
        }
    }

    /// Value of parameter `k` of [`Friction::parameter_specs`].
    pub fn parameter_value(&self, k: usize) -> f64 {
        let (s, c, v) = match self {
            Friction::None => return f64::NAN,
            Friction::LuGre(f) => (f.static_force, f.coulomb_force, f.viscous_coefficient),
            Friction::Tanh(f) => (f.static_force, f.coulomb_force, f.viscous_coefficient),
        };
        [s, c, v].get(k).copied().unwrap_or(f64::NAN)
    }

    /// The model with parameter `k` set to `value`; `None` when that is not
    /// a valid model (e.g. a static level below the Coulomb level).
    pub fn with_parameter(&self, k: usize, value: f64) -> Option<Friction> {
        let mut out = *self;
        let levels = match &mut out {
            Friction::None => return None,
            Friction::LuGre(f) => [&mut f.static_force, &mut f.coulomb_force, &mut f.viscous_coefficient],
            Friction::Tanh(f) => [&mut f.static_force, &mut f.coulomb_force, &mut f.viscous_coefficient],
        };
        *levels.into_iter().nth(k)? = value;
        out.validate().ok().map(|_| out)
    }

    /// `(d f_m / d theta_k, d phi / d theta_k)` at piston velocity `v` and
    /// bristle deflection `z`: LuGre `g = (F_C + (F_S - F_C) e) / k0`,
    /// `phi = v - |v| z / g`, `f_m = k0 z + k1 phi + F_v v` (seed 000 eq.
    /// 118-120); tanh `f_m = tanh(v/v_t) (F_C + (F_S - F_C) e) + F_v v`.
    pub fn parameter_derivative(&self, v: f64, z: f64, k: usize) -> (f64, f64) {
        match self {
            Friction::None => (0.0, 0.0),
            Friction::LuGre(f) => {
                if k == 2 {
                    return (v, 0.0);
                }
                let r = v / f.stribeck_velocity;
                let e = (-r * r).exp();
                let dlevel = if k == 0 { e } else { 1.0 - e };
                let g = f.g(v).0;
                let dphi = v.abs() * z / (g * g) * dlevel / f.bristle_stiffness;
                (f.bristle_damping * dphi, dphi)
            }
            Friction::Tanh(f) => {
                if k == 2 {
                    return (v, 0.0);
                }
                let t = (v / f.tanh_velocity).tanh();
                let e = (-v.abs() / f.stribeck_velocity).exp();
                (t * if k == 0 { e } else { 1.0 - e }, 0.0)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The level derivatives of both models against central differences.
    #[test]
    fn parameter_derivatives_match_differences() {
        let models = [
            Friction::LuGre(LuGreFriction::ylinen_table_1()),
            Friction::Tanh(crate::coupled::TanhFriction {
                static_force: 1000.0,
                coulomb_force: 300.0,
                viscous_coefficient: 2000.0,
                stribeck_velocity: 0.01,
                tanh_velocity: 1e-3,
                pressure_coefficient: 0.0,
            }),
        ];
        for f in models {
            for k in 0..3 {
                for (v, z) in [(0.0, 0.0), (3e-3, 5e-5), (-0.02, -1e-4), (0.1, 1.2e-5)] {
                    let theta = f.parameter_value(k);
                    let h = 1e-6 * theta;
                    let (up, down) = (
                        f.with_parameter(k, theta + h).unwrap(),
                        f.with_parameter(k, theta - h).unwrap(),
                    );
                    let (fu, fd) = (up.evaluate(v, z), down.evaluate(v, z));
                    let num_f = (fu.0.force - fd.0.force) / (2.0 * h);
                    let num_phi = fu.1.zip(fd.1).map_or(0.0, |(a, b)| (a.rate - b.rate) / (2.0 * h));
                    let (an_f, an_phi) = f.parameter_derivative(v, z, k);
                    assert!(
                        (an_f - num_f).abs() <= 1e-6 * num_f.abs() + 1e-9,
                        "{k} {v}: {an_f} vs {num_f}"
                    );
                    assert!(
                        (an_phi - num_phi).abs() <= 1e-6 * num_phi.abs() + 1e-12,
                        "{k} {v}: {an_phi} vs {num_phi}"
                    );
                }
            }
        }
        assert!(
            Friction::LuGre(LuGreFriction::ylinen_table_1())
                .with_parameter(0, 50.0)
                .is_none()
        );
    }

    /// The friction model reads from a machine file as a tagged object.
    #[test]
    fn friction_reads_from_json_by_model_tag() {
        let f: Friction = serde_json::from_str(
            r#"{"model": "lugre", "static_force": 1000, "coulomb_force": 100, "viscous_coefficient": 1000,
                "stribeck_velocity": 0.002, "bristle_stiffness": 8e6, "bristle_damping": 2828,
                "pressure_coefficient": 0}"#,
        )
        .unwrap();
        assert_eq!(f, Friction::LuGre(LuGreFriction::ylinen_table_1()));
        let none: Friction = serde_json::from_str(r#"{"model": "none"}"#).unwrap();
        assert_eq!(none, Friction::None);
        assert!(serde_json::from_str::<Friction>(r#"{"model": "magic"}"#).is_err());
    }
}
