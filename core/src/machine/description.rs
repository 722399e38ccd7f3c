//! The machine description: one file (JSON or TOML) holding the structure,
//! the hydraulic circuit, the inputs and the simulation settings.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::calibration::CalibrationSpec;
use super::components::{LimitSwitchSpec, ReducedBodySpec, SlidingJointSpec};
use super::compose::{self, FileOrigin};
use super::cylinder::CylinderSpec;
use super::fault::MachineError;
use super::hot_spot::HotSpotSpec;
use super::hydraulics::{FluidSpec, HydraulicsSpec};
use super::input::InputSpec;
use super::load::Format;
use super::payload::PayloadSpec;
use super::sensor::SensorSpec;
use super::structure::StructureSpec;

/// Time integration scheme of a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum IntegratorSpec {
    /// Newmark with the numerical damping `alpha` of seed 000 eq. 146
    /// (gamma = 1/2 + alpha, beta = (gamma + 1/2)^2 / 4).
    Newmark {
        /// Numerical damping parameter (0: trapezoidal, undamped).
        alpha: f64,
    },
    /// Generalized-alpha (Chung-Hulbert) with spectral radius at infinity `rho_inf`.
    GeneralizedAlpha {
        /// Spectral radius at infinite frequency, 0..1, for second-order unknowns.
        rho_inf: f64,
        /// The same for first-order unknowns (pressures, spool and line states).
        #[serde(default = "first_order_rho")]
        first_order_rho_inf: f64,
    },
}

fn first_order_rho() -> f64 {
    0.5
}

impl Default for IntegratorSpec {
    fn default() -> Self {
        IntegratorSpec::GeneralizedAlpha {
            rho_inf: 0.8,
            first_order_rho_inf: 0.5,
        }
    }
}

/// Settings of a transient run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SimulationSpec {
    /// End time of the scenario, s (telemetry sets its own).
    #[serde(default)]
    pub t_end_s: Option<f64>,
    /// Integration scheme.
    #[serde(default)]
    pub integrator: IntegratorSpec,
    /// Relative tolerance of the local error.
    #[serde(default = "default_rtol")]
    pub rtol: f64,
    /// Largest step, ms.
    #[serde(default = "default_max_step")]
    pub max_step_ms: f64,
    /// Interval of the output rows, ms.
    #[serde(default = "default_output_interval")]
    pub output_interval_ms: f64,
}

fn default_rtol() -> f64 {
    1e-3
}
fn default_max_step() -> f64 {
    10.0
}
fn default_output_interval() -> f64 {
    10.0
}

impl Default for SimulationSpec {
    fn default() -> Self {
        Self {
            t_end_s: None,
            integrator: IntegratorSpec::default(),
            rtol: default_rtol(),
            max_step_ms: default_max_step(),
            output_interval_ms: default_output_interval(),
        }
    }
}

/// A whole machine.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MachineDescription {
    /// Short name, e.g. `cmm-lift`.
    pub name: String,
    /// What the machine is and where its data come from.
    #[serde(default)]
    pub description: String,
    /// Hydraulic fluid (needed when there is a circuit).
    #[serde(default)]
    pub fluid: Option<FluidSpec>,
    /// Inputs (signals elements read), each optionally driven by a telemetry channel.
    #[serde(default)]
    pub inputs: Vec<InputSpec>,
    /// The structure.
    #[serde(default)]
    pub structure: StructureSpec,
    /// The hydraulic circuit.
    #[serde(default)]
    pub hydraulics: HydraulicsSpec,
    /// Hydraulic cylinders between structural nodes and circuit nodes.
    #[serde(default)]
    pub cylinders: Vec<CylinderSpec>,
    /// Sensors: model quantities compared with telemetry channels.
    #[serde(default)]
    pub sensors: Vec<SensorSpec>,
    /// Weld hot spots whose stress histories are recorded.
    #[serde(default)]
    pub hot_spots: Vec<HotSpotSpec>,
    /// Run settings.
    #[serde(default)]
    pub simulation: SimulationSpec,
    /// Flexible bodies reduced by Craig-Bampton.
    #[serde(default)]
    pub reduced_bodies: Vec<ReducedBodySpec>,
    /// Sliding (prismatic) joints.
    #[serde(default)]
    pub sliding_joints: Vec<SlidingJointSpec>,
    /// Limit switches on cylinder strokes that open and close orifices.
    #[serde(default)]
    pub limit_switches: Vec<LimitSwitchSpec>,
    /// Payloads the machine picks up and sets down.
    #[serde(default)]
    pub payloads: Vec<PayloadSpec>,
    /// Parameters a calibration may move, and its last result.
    #[serde(default)]
    pub calibration: CalibrationSpec,
    /// The crane design class the machine is built for (ISO 4301-1), against
    /// which its design working period is monitored (ISO 12482).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub design_class: Option<crate::fatigue::design_working_period::DesignClass>,
}

fn strip_nulls(v: &mut serde_json::Value) {
    match v {
        serde_json::Value::Object(m) => {
            m.retain(|_, x| !x.is_null());
            m.values_mut().for_each(strip_nulls);
        }
        serde_json::Value::Array(a) => a.iter_mut().for_each(strip_nulls),
        _ => {}
    }
}

impl MachineDescription {
    /// Parses a description in the given format (syntax and type errors
    /// name line and column). A description that `extends` a built-in
    /// machine is resolved first; one that extends a file needs
    /// [`MachineDescription::parse_file`].
    pub fn parse(text: &str, format: Format) -> Result<Self, MachineError> {
        compose::parse_description(text, format, None)
    }

    /// Parses a description read from the file `origin.path`: its
    /// `extends` may name a built-in machine or a file relative to it,
    /// which `origin.read` reads.
    pub fn parse_file(text: &str, format: Format, origin: FileOrigin<'_>) -> Result<Self, MachineError> {
        compose::parse_description(text, format, Some(origin))
    }

    /// The description as text in `format` (a calibrated file written back):
    /// parsing it gives the same description.
    pub fn to_text(&self, format: Format) -> String {
        match format {
            Format::Json => serde_json::to_string_pretty(self).expect("a machine description serialises"),
            Format::Toml => {
                // through JSON's value tree without its nulls (an absent key
                // reads back as the same `None` or default; TOML has no null)
                let mut value = serde_json::to_value(self).expect("a machine description serialises");
                strip_nulls(&mut value);
                toml::to_string(&value).expect("a machine description without nulls is a TOML table")
            }
        }
    }

    /// The JSON Schema of the format, generated from these types, with the
    /// keys of a file that extends another (`extends`, `remove`).
    pub fn json_schema() -> serde_json::Value {
        let mut schema =
            serde_json::to_value(schemars::schema_for!(MachineDescription)).unwrap_or(serde_json::Value::Null);
        compose::add_composition_keys(&mut schema);
        schema
    }
}
