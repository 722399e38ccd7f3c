//! Limit switch on a cylinder stroke (seed 001 ch. 4: "limit switches
//! attached to the hydraulic cylinders' position" switch the directional
//! valves between the normal and the regenerative cycle 10 cm from the
//! cylinder ends). The switch state `s` (0 = off, 1 = on) is an algebraic
//! unknown that valve openings read (an [`crate::hyd::Orifice`] with
//! [`crate::hyd::Opening::Spool`]), so the switching is part of the Newton
//! system with its Jacobian instead of an event.
//!
//! With the stroke `x = |x_rod - x_cap| - L0` (seed 000 eq. 128; `L0` the
//! length at zero stroke), the row is `s - e(t) w(x) = 0`, where
//! `w(x) = sigma(x - x_on) (1 - sigma(x - x_off))` is on inside the window
//! `[x_on, x_off]` (either end may be open), `sigma(y) = smoothstep(y / width + 1/2)`
//! (C1: switches over `width` centred on each threshold), and `e(t)` an
//! optional enabling signal (clamped to [0, 1], e.g. the fast-loading button).
//! `ds/du_rod = -e w'(x) n^T = -ds/du_cap`, `n` the unit axis.

use nalgebra::Vector3;

use super::axis::Axis;
use super::error::CylinderError;
use crate::hyd::smooth::smoothstep;
use crate::model::{
    Element, EvalContext, Field, LocalContribution, LocalState, Order, OutputSpec, SignalId, UnknownId, Unknowns,
};

/// Where a limit switch is on, in stroke (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SwitchWindow {
    /// On above this stroke (`None`: from the start of the stroke).
    pub on_above: Option<f64>,
    /// On below this stroke (`None`: to the end of the stroke).
    pub on_below: Option<f64>,
    /// Width of each smooth transition, m (> 0).
    pub width: f64,
}

impl SwitchWindow {
    /// The window value `w(x)` in [0, 1] and `dw/dx`.
    pub fn value(&self, x: f64) -> (f64, f64) {
        let mut w = (1.0, 0.0);
        if let Some(lo) = self.on_above {
            let (s, ds) = smoothstep((x - lo) / self.width + 0.5);
            w = (w.0 * s, w.1 * s + w.0 * ds / self.width);
        }
        if let Some(hi) = self.on_below {
            let (s, ds) = smoothstep((x - hi) / self.width + 0.5);
            w = (w.0 * (1.0 - s), w.1 * (1.0 - s) - w.0 * ds / self.width);
        }
        w
    }
}

/// A limit switch between the cap-end and rod-end points of a cylinder.
#[derive(Clone, Debug)]
pub struct LimitSwitch {
    name: String,
    ids: Vec<UnknownId>,
    cap_position: Vector3<f64>,
    rod_position: Vector3<f64>,
    length_at_zero_stroke: f64,
    window: SwitchWindow,
    enable: Option<SignalId>,
}

impl LimitSwitch {
    /// Adds the switch state `{name}.s` (0 off .. 1 on; algebraic, field
    /// Spool, scale 1).
    pub fn add_state_unknown(unknowns: &mut Unknowns, name: &str) -> UnknownId {
        unknowns.add(format!("{name}.s"), Order::Algebraic, Field::Spool, 1.0)
    }

    /// The switch state unknown.
    pub fn state_unknown(&self) -> UnknownId {
        self.ids[6]
    }

    /// A switch reading the stroke between node translations `cap` and
    /// `rod` (reference positions `cap_position`, `rod_position`; length
    /// `length_at_zero_stroke` at zero stroke), writing the state unknown `state`.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        name: impl Into<String>,
        cap: [UnknownId; 3],
        rod: [UnknownId; 3],
        cap_position: [f64; 3],
        rod_position: [f64; 3],
        length_at_zero_stroke: f64,
        state: UnknownId,
        window: SwitchWindow,
        enable: Option<SignalId>,
    ) -> Result<Self, CylinderError> {
        let name = name.into();
        let bad = |field: &'static str, value: f64, requirement: &'static str| CylinderError::InvalidParameter {
            element: name.clone(),
            field,
            value,
            requirement,
        };
        for (field, p) in [("cap_position", cap_position), ("rod_position", rod_position)] {
            if let Some(&v) = p.iter().find(|c| !c.is_finite()) {
                return Err(bad(field, v, "coordinates must be finite"));
            }
        }
        if !(length_at_zero_stroke.is_finite() && length_at_zero_stroke > 0.0) {
            return Err(bad(
                "length_at_zero_stroke",
                length_at_zero_stroke,
                "must be finite and > 0",
            ));
        }
        if !(window.width.is_finite() && window.width > 0.0) {
            return Err(bad("window.width", window.width, "must be finite and > 0"));
        }
        for (field, v) in [
            ("window.on_above", window.on_above),
            ("window.on_below", window.on_below),
        ] {
            if let Some(v) = v
                && !v.is_finite()
            {
                return Err(bad(field, v, "must be finite"));
            }
        }
        if let (Some(lo), Some(hi)) = (window.on_above, window.on_below)
            && hi - lo < window.width
        {
            return Err(bad(
                "window.on_below",
                hi,
                "must exceed window.on_above by at least the width",
            ));
        }
        let cap_p = Vector3::from(cap_position);
        let rod_p = Vector3::from(rod_position);
        if (rod_p - cap_p).norm() <= 0.0 {
            return Err(bad("rod_position", 0.0, "must differ from cap_position"));
        }
        let mut ids = cap.to_vec();
        ids.extend(rod);
        ids.push(state);
        Ok(Self {
            name,
            ids,
            cap_position: cap_p,
            rod_position: rod_p,
            length_at_zero_stroke,
            window,
            enable,
        })
    }

    fn axis(&self, u: &[f64]) -> Axis {
        let x_cap = self.cap_position + Vector3::new(u[0], u[1], u[2]);
        let x_rod = self.rod_position + Vector3::new(u[3], u[4], u[5]);
        Axis::new(
            x_cap,
            x_rod,
            Vector3::zeros(),
            (self.rod_position - self.cap_position).normalize(),
        )
    }

    fn enabled(&self, ctx: &EvalContext) -> f64 {
        self.enable
            .map_or(1.0, |id| ctx.signals.value(id, ctx.t).clamp(0.0, 1.0))
    }
}

impl Element for LimitSwitch {
    fn name(&self) -> &str {
        &self.name
    }

    fn unknowns(&self) -> &[UnknownId] {
        &self.ids
    }

    fn evaluate(&self, ctx: &EvalContext, s: &LocalState, out: &mut LocalContribution) {
        let axis = self.axis(s.u);
        let e = self.enabled(ctx);
        let (w, dw) = self.window.value(axis.length - self.length_at_zero_stroke);
        out.residual[6] += s.u[6] - e * w;
        out.k[(6, 6)] += 1.0;
        for k in 0..3 {
            let d = e * dw * axis.n[k];
            out.k[(6, k)] += d;
            out.k[(6, 3 + k)] -= d;
        }
    }

    fn output_specs(&self) -> Vec<OutputSpec> {
        vec![OutputSpec::new("stroke", "m"), OutputSpec::new("state", "1")]
    }

    fn outputs(&self, _ctx: &EvalContext, s: &LocalState, out: &mut [f64]) {
        out[0] = self.axis(s.u).length - self.length_at_zero_stroke;
        out[1] = s.u[6];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::jacobian_check::{JacobianCheck, StateBox, check_at, check_jacobians};
    use crate::model::{Interpolation, Signal, Signals};

    fn switch(enable: Option<SignalId>) -> LimitSwitch {
        let id = |i| UnknownId(i);
        LimitSwitch::new(
            "ls",
            [id(0), id(1), id(2)],
            [id(3), id(4), id(5)],
            [0.1, -0.2, 0.3],
            [1.3, 0.4, 0.1],
            1.2,
            id(6),
            SwitchWindow {
                on_above: Some(0.1),
                on_below: Some(0.4),
                width: 0.02,
            },
            enable,
        )
        .unwrap()
    }

    /// Jacobians across both transitions (strokes 0..0.5 m sweep the window
    /// edges), with and without a half-way enabling signal.
    #[test]
    fn limit_switch_jacobians_match_finite_differences() {
        let mut signals = Signals::new();
        let en = signals.add("fast", Signal::ramp(0.0, 2.0, 0.0, 1.0, Interpolation::Linear).unwrap());
        let b = StateBox::uniform(7, (-0.25, 0.25), (0.0, 0.0), (0.0, 0.0));
        let cfg = JacobianCheck {
            samples: 24,
            t: 1.0,
            ..JacobianCheck::default()
        };
        check_jacobians(&switch(None), &signals, &b, &cfg).unwrap();
        check_jacobians(&switch(Some(en)), &signals, &b, &cfg).unwrap();
        // exactly inside a transition: rod end moved along the axis to stroke 0.105
        let axis = Vector3::new(1.2, 0.6, -0.2).normalize();
        let mut u = vec![0.0; 7];
        let d = axis * (0.105 - (1.4f64 - 1.2));
        u[3..6]
            .copy_from_slice((d + Vector3::new(1.3, 0.4, 0.1) - Vector3::new(0.1, -0.2, 0.3) - axis * 1.4).as_slice());
        let z = vec![0.0; 7];
        check_at(&switch(None), &signals, &u, &z, &z, &b, &cfg).unwrap();
    }

    /// The window is 0 outside, 1 inside and 1/2 at each threshold (smoothstep centred on it).
    #[test]
    fn window_is_half_on_at_the_thresholds() {
        let w = SwitchWindow {
            on_above: Some(0.1),
            on_below: Some(0.4),
            width: 0.02,
        };
        assert_eq!(w.value(0.05).0, 0.0);
        assert_eq!(w.value(0.25).0, 1.0);
        assert_eq!(w.value(0.45).0, 0.0);
        assert!((w.value(0.1).0 - 0.5).abs() < 1e-15);
        assert!((w.value(0.4).0 - 0.5).abs() < 1e-15);
    }
}
