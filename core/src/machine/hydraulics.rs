//! The hydraulic part of a machine description: the fluid, the pressure
//! nodes and the components between them. Field names carry their units
//! (`volume_l`, `flow_lpm`, `setting_bar`, `diameter_mm`) as circuit
//! drawings and data sheets give them; the builder converts to SI.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The hydraulic fluid.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FluidSpec {
    /// Density, kg/m^3.
    pub density_kg_m3: f64,
    /// Bulk modulus of the oil, MPa (e.g. 1100 for 1.1 GPa).
    pub bulk_modulus_mpa: f64,
    /// Kinematic viscosity, mm^2/s (cSt).
    pub viscosity_cst: f64,
    /// Volume fraction of entrained air at atmospheric pressure (0: none);
    /// with air the effective bulk modulus drops at low pressure.
    #[serde(default)]
    pub air_fraction: f64,
}

/// A pressure node.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct HydraulicNodeSpec {
    /// Unique id, e.g. `V1`, `port-a`.
    pub id: String,
    /// Fluid volume at the node, l. Absent or 0: a zero-volume junction
    /// between orifices and line ends (an algebraic pressure).
    #[serde(default)]
    pub volume_l: f64,
    /// Initial gauge pressure, bar (for a tank: its constant pressure).
    #[serde(default)]
    pub initial_pressure_bar: f64,
    /// A tank: the pressure is held at `initial_pressure_bar`.
    #[serde(default)]
    pub tank: bool,
    /// Pressure-driven node: the pressure follows this input (in a pressure
    /// unit), e.g. a cylinder chamber driven by its measured pressure.
    #[serde(default)]
    pub pressure_input: Option<String>,
}

/// Second-order spool response of a valve (seed 003): saturation, transport
/// delay, natural frequency and damping.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SpoolSpec {
    /// Natural frequency of the spool response, Hz.
    #[serde(default = "default_spool_hz")]
    pub natural_frequency_hz: f64,
    /// Damping ratio of the spool response.
    #[serde(default = "default_spool_zeta")]
    pub damping_ratio: f64,
    /// Transport delay of the command, ms.
    #[serde(default)]
    pub delay_ms: f64,
    /// Padé order (1 or 2) of the delay, whose states become unknowns
    /// (seed 003 proportional valve); absent: the command is shifted exactly.
    #[serde(default)]
    pub pade_order: Option<usize>,
    /// Saturation of the relative command, lower end.
    #[serde(default = "minus_one")]
    pub min: f64,
    /// Saturation of the relative command, upper end.
    #[serde(default = "one")]
    pub max: f64,
}

impl Default for SpoolSpec {
    fn default() -> Self {
        Self {
            natural_frequency_hz: default_spool_hz(),
            damping_ratio: default_spool_zeta(),
            delay_ms: 0.0,
            pade_order: None,
            min: -1.0,
            max: 1.0,
        }
    }
}

fn default_spool_hz() -> f64 {
    50.0
}
fn default_spool_zeta() -> f64 {
    0.8
}
fn minus_one() -> f64 {
    -1.0
}
fn one() -> f64 {
    1.0
}
fn default_cd() -> f64 {
    crate::hyd::orifice::CD_SHARP
}
fn default_modes() -> usize {
    4
}
fn yes() -> bool {
    true
}
fn default_fillet() -> f64 {
    0.1
}

/// Relative openings of the four paths of a 4/3 valve against the relative
/// spool position (seed 003 tables), each `[[x, opening], ...]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct OpeningTablesSpec {
    /// P-A path.
    pub pa: Vec<[f64; 2]>,
    /// B-T path.
    pub bt: Vec<[f64; 2]>,
    /// P-B path.
    pub pb: Vec<[f64; 2]>,
    /// A-T path.
    pub at: Vec<[f64; 2]>,
}

/// Constant-flow (or input-driven) pump from `inlet` to `outlet`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PumpSpec {
    /// Unique id.
    pub id: String,
    /// Suction node (usually a tank).
    pub inlet: String,
    /// Delivery node.
    pub outlet: String,
    /// Nominal flow, l/min (ignored when `flow` names an input).
    #[serde(default)]
    pub flow_lpm: f64,
    /// Input id giving the flow (its unit converts to m^3/s).
    #[serde(default)]
    pub flow: Option<String>,
    /// Leakage, l/min per bar of pressure rise.
    #[serde(default)]
    pub leakage_lpm_per_bar: f64,
    /// Pressure compensation: outlet pressure where the flow starts to fall, bar.
    #[serde(default)]
    pub limit_bar: Option<f64>,
    /// Pressure band over which the compensated flow falls to zero, bar.
    #[serde(default)]
    pub limit_band_bar: Option<f64>,
}

/// Zeroth-order orifice (Ellman-Piché blend, seed 000 eq. 88-89), fixed or
/// opened by an input (relative opening 0..1).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct OrificeSpec {
    /// Unique id.
    pub id: String,
    /// Upstream node (positive flow from -> to).
    pub from: String,
    /// Downstream node.
    pub to: String,
    /// Diameter of the full opening, mm.
    pub diameter_mm: f64,
    /// Discharge coefficient.
    #[serde(default = "default_cd")]
    pub discharge_coefficient: f64,
    /// Input id giving the relative opening (absent: always open).
    #[serde(default)]
    pub opening: Option<String>,
    /// Limit switch id (`limit_switches`) whose state opens the orifice
    /// (seed 001 ch. 4: valves switched by limit switches); not with `opening`.
    #[serde(default)]
    pub switch: Option<String>,
    /// With `switch`: open while the switch is off, closed while it is on.
    #[serde(default)]
    pub closed_when_on: bool,
}

/// First-order orifice with fluid inertia (seed 000 eq. 90): the flow is a
/// state. Use it next to zero-volume junctions, where a zeroth-order
/// orifice near zero flow makes Newton chatter.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct InertialOrificeSpec {
    /// Unique id.
    pub id: String,
    /// Upstream node (positive flow from -> to).
    pub from: String,
    /// Downstream node.
    pub to: String,
    /// Diameter, mm.
    pub diameter_mm: f64,
    /// Length of the fluid column, mm (default: the diameter).
    #[serde(default)]
    pub length_mm: Option<f64>,
    /// Discharge coefficient.
    #[serde(default = "default_cd")]
    pub discharge_coefficient: f64,
}

/// Transmission line (seed 000 ch. 2.4), modal model chosen from its ends:
/// an end at a node with volume takes that pressure, an end at a junction
/// takes the flow.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LineSpec {
    /// Unique id.
    pub id: String,
    /// End a.
    pub from: String,
    /// End b.
    pub to: String,
    /// Length, m.
    pub length_m: f64,
    /// Inner diameter, mm.
    pub inner_diameter_mm: f64,
    /// Number of modes.
    #[serde(default = "default_modes")]
    pub modes: usize,
    /// Riemann windowing of the modal gains.
    #[serde(default = "yes")]
    pub window: bool,
    /// Factor on the line's laminar friction number (1: Hagen-Poiseuille
    /// losses only; above 1 for fittings, bends and hose walls).
    #[serde(default = "one")]
    pub loss_factor: f64,
    /// Gauge pressure at which the line takes the fluid's bulk modulus, bar
    /// (default 0). With entrained air, the line's working pressure: the
    /// modal line is linear, and the modulus at 0 bar gauge is the air's.
    #[serde(default)]
    pub reference_pressure_bar: f64,
}

/// 4/3 directional valve with spool dynamics (seed 000 ch. 2.5.4, seed 003).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DirectionalValveSpec {
    /// Unique id.
    pub id: String,
    /// Ports P, T, A, B.
    pub ports: [String; 4],
    /// Input id of the relative spool command (-1..1; +1 opens P-A and B-T).
    pub command: String,
    /// Full-open diameters of the paths P-A, B-T, P-B, A-T, mm.
    pub path_diameters_mm: [f64; 4],
    /// Discharge coefficient.
    #[serde(default = "default_cd")]
    pub discharge_coefficient: f64,
    /// Leakage diameter of a closed path, mm.
    #[serde(default)]
    pub leakage_diameter_mm: f64,
    /// Overlap (> 0) or underlap (< 0) as relative spool travel.
    #[serde(default)]
    pub overlap: f64,
    /// Relative width of the rounded opening corners.
    #[serde(default = "default_fillet")]
    pub fillet: f64,
    /// Tables of relative openings instead of the geometric edges.
    #[serde(default)]
    pub opening_tables: Option<Box<OpeningTablesSpec>>,
    /// Open centre: diameter of the P-T path at the centre, mm (absent: closed centre).
    #[serde(default)]
    pub open_centre_diameter_mm: Option<f64>,
    /// Spool response.
    #[serde(default)]
    pub spool: SpoolSpec,
}

/// Pressure relief valve with spool dynamics (seed 000 eq. 104-113).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ReliefValveSpec {
    /// Unique id.
    pub id: String,
    /// Inlet node.
    pub inlet: String,
    /// Outlet node (usually a tank).
    pub outlet: String,
    /// Inlet pressure at the rated flow, bar.
    pub setting_bar: f64,
    /// Flow at which `setting_bar` holds, l/min.
    pub rated_flow_lpm: f64,
    /// Spool diameter, mm.
    #[serde(default = "prv_spool_mm")]
    pub spool_diameter_mm: f64,
    /// Port diameter (full opening), mm.
    #[serde(default = "prv_port_mm")]
    pub port_diameter_mm: f64,
    /// Spool mass, kg.
    #[serde(default = "prv_mass")]
    pub spool_mass_kg: f64,
    /// Spring rate, N/mm.
    #[serde(default = "prv_spring")]
    pub spring_n_mm: f64,
    /// Viscous damping of the spool, N s/m.
    #[serde(default = "prv_damping")]
    pub damping_n_s_m: f64,
}

/// Check valve from `from` to `to`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CheckValveSpec {
    /// Unique id.
    pub id: String,
    /// Inlet.
    pub from: String,
    /// Outlet.
    pub to: String,
    /// Cracking pressure, bar.
    pub crack_bar: f64,
    /// Pressure rise to full opening, bar.
    #[serde(default = "one")]
    pub open_band_bar: f64,
    /// Full-open diameter, mm.
    pub diameter_mm: f64,
}

/// Load holding (counterbalance) valve (seed 001 ch. 4.3.1, eq. 4.1):
/// free flow `valve -> load` through the check valve; flow `load -> valve`
/// through the pilot-assisted relief.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LoadHoldingValveSpec {
    /// Unique id.
    pub id: String,
    /// Load side (cylinder chamber).
    pub load: String,
    /// Valve side (towards the directional valve).
    pub valve: String,
    /// Pilot line node.
    pub pilot: String,
    /// Relief setting, bar.
    pub setting_bar: f64,
    /// Pilot area ratio.
    pub pilot_ratio: f64,
    /// Pressure band to full opening, bar.
    #[serde(default = "lhv_band")]
    pub open_band_bar: f64,
    /// Full-open diameter of the relief and of the check, mm.
    pub diameter_mm: f64,
    /// Cracking pressure of the check, bar.
    #[serde(default = "lhv_crack")]
    pub check_crack_bar: f64,
}

/// Gas accumulator (seed 002 eq. 6.5-6.6).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AccumulatorSpec {
    /// Unique id.
    pub id: String,
    /// The node it sits on.
    pub node: String,
    /// Shell (gas) volume, l.
    pub volume_l: f64,
    /// Precharge gauge pressure, bar.
    pub precharge_bar: f64,
    /// Polytropic exponent (1 isothermal .. 1.4 adiabatic).
    #[serde(default = "accumulator_exponent")]
    pub polytropic_exponent: f64,
}

/// A hydraulic component.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum ComponentSpec {
    /// Constant-flow (or input-driven) pump from `inlet` to `outlet`.
    Pump(PumpSpec),
    /// Zeroth-order orifice (Ellman-Piché blend, seed 000 eq. 88-89), fixed or
    /// opened by an input (relative opening 0..1).
    Orifice(OrificeSpec),
    /// First-order orifice with fluid inertia (seed 000 eq. 90): the flow is a
    /// state. Use it next to zero-volume junctions, where a zeroth-order
    /// orifice near zero flow makes Newton chatter.
    InertialOrifice(InertialOrificeSpec),
    /// Transmission line (seed 000 ch. 2.4), modal model chosen from its ends:
    /// an end at a node with volume takes that pressure, an end at a junction
    /// takes the flow.
    Line(LineSpec),
    /// 4/3 directional valve with spool dynamics (seed 000 ch. 2.5.4, seed 003).
    DirectionalValve(DirectionalValveSpec),
    /// Pressure relief valve with spool dynamics (seed 000 eq. 104-113).
    ReliefValve(ReliefValveSpec),
    /// Check valve from `from` to `to`.
    CheckValve(CheckValveSpec),
    /// Load holding (counterbalance) valve (seed 001 ch. 4.3.1, eq. 4.1):
    /// free flow `valve -> load` through the check valve; flow `load -> valve`
    /// through the pilot-assisted relief.
    LoadHoldingValve(LoadHoldingValveSpec),
    /// Gas accumulator (seed 002 eq. 6.5-6.6).
    Accumulator(AccumulatorSpec),
}

fn prv_spool_mm() -> f64 {
    10.0
}
fn prv_port_mm() -> f64 {
    6.0
}
fn prv_mass() -> f64 {
    0.05
}
fn prv_spring() -> f64 {
    200.0
}
fn prv_damping() -> f64 {
    140.0
}
fn lhv_band() -> f64 {
    10.0
}
fn lhv_crack() -> f64 {
    0.5
}
fn accumulator_exponent() -> f64 {
    1.4
}

/// What a component spec says about itself: its type name in files, its
/// id, and the nodes and inputs it refers to (with the field names they
/// come from, for fault messages).
pub trait ComponentKind {
    /// The type name as written in files (`type = "check_valve"`).
    const KIND: &'static str;
    /// The component's id.
    fn id(&self) -> &str;
    /// The nodes it connects.
    fn nodes(&self) -> Vec<(&'static str, &str)>;
    /// The inputs it reads.
    fn inputs(&self) -> Vec<(&'static str, &str)> {
        Vec::new()
    }
}

/// Runs `$body` with `$c` bound to the spec inside any [`ComponentSpec`]
/// variant (the one list of the variants that the enum's methods and the
/// builder dispatch through).
macro_rules! each_component {
    ($value:expr, $c:ident => $body:expr) => {
        match $value {
            ComponentSpec::Pump($c) => $body,
            ComponentSpec::Orifice($c) => $body,
            ComponentSpec::InertialOrifice($c) => $body,
            ComponentSpec::Line($c) => $body,
            ComponentSpec::DirectionalValve($c) => $body,
            ComponentSpec::ReliefValve($c) => $body,
            ComponentSpec::CheckValve($c) => $body,
            ComponentSpec::LoadHoldingValve($c) => $body,
            ComponentSpec::Accumulator($c) => $body,
        }
    };
}
pub(in crate::machine) use each_component;

fn kind_of<C: ComponentKind>(_: &C) -> &'static str {
    C::KIND
}

impl ComponentSpec {
    /// The component's id.
    pub fn id(&self) -> &str {
        each_component!(self, c => c.id())
    }

    /// The component's type name as written in files.
    pub fn kind(&self) -> &'static str {
        each_component!(self, c => kind_of(c))
    }

    /// The nodes it connects, with the field names they come from.
    pub fn nodes(&self) -> Vec<(&'static str, &str)> {
        each_component!(self, c => c.nodes())
    }

    /// The inputs it reads, with the field names they come from.
    pub fn inputs(&self) -> Vec<(&'static str, &str)> {
        each_component!(self, c => c.inputs())
    }
}

impl ComponentKind for PumpSpec {
    const KIND: &'static str = "pump";
    fn id(&self) -> &str {
        &self.id
    }
    fn nodes(&self) -> Vec<(&'static str, &str)> {
        vec![("inlet", &self.inlet), ("outlet", &self.outlet)]
    }
    fn inputs(&self) -> Vec<(&'static str, &str)> {
        self.flow.iter().map(|f| ("flow", f.as_str())).collect()
    }
}

impl ComponentKind for OrificeSpec {
    const KIND: &'static str = "orifice";
    fn id(&self) -> &str {
        &self.id
    }
    fn nodes(&self) -> Vec<(&'static str, &str)> {
        vec![("from", &self.from), ("to", &self.to)]
    }
    fn inputs(&self) -> Vec<(&'static str, &str)> {
        self.opening.iter().map(|o| ("opening", o.as_str())).collect()
    }
}

impl ComponentKind for InertialOrificeSpec {
    const KIND: &'static str = "inertial_orifice";
    fn id(&self) -> &str {
        &self.id
    }
    fn nodes(&self) -> Vec<(&'static str, &str)> {
        vec![("from", &self.from), ("to", &self.to)]
    }
}

impl ComponentKind for LineSpec {
    const KIND: &'static str = "line";
    fn id(&self) -> &str {
        &self.id
    }
    fn nodes(&self) -> Vec<(&'static str, &str)> {
        vec![("from", &self.from), ("to", &self.to)]
    }
}

impl ComponentKind for DirectionalValveSpec {
    const KIND: &'static str = "directional_valve";
    fn id(&self) -> &str {
        &self.id
    }
    fn nodes(&self) -> Vec<(&'static str, &str)> {
        let p = &self.ports;
        vec![
            ("ports[P]", &p[0]),
            ("ports[T]", &p[1]),
            ("ports[A]", &p[2]),
            ("ports[B]", &p[3]),
        ]
    }
    fn inputs(&self) -> Vec<(&'static str, &str)> {
        vec![("command", &self.command)]
    }
}

impl ComponentKind for ReliefValveSpec {
    const KIND: &'static str = "relief_valve";
    fn id(&self) -> &str {
        &self.id
    }
    fn nodes(&self) -> Vec<(&'static str, &str)> {
        vec![("inlet", &self.inlet), ("outlet", &self.outlet)]
    }
}

impl ComponentKind for CheckValveSpec {
    const KIND: &'static str = "check_valve";
    fn id(&self) -> &str {
        &self.id
    }
    fn nodes(&self) -> Vec<(&'static str, &str)> {
        vec![("from", &self.from), ("to", &self.to)]
    }
}

impl ComponentKind for LoadHoldingValveSpec {
    const KIND: &'static str = "load_holding_valve";
    fn id(&self) -> &str {
        &self.id
    }
    fn nodes(&self) -> Vec<(&'static str, &str)> {
        vec![("load", &self.load), ("valve", &self.valve), ("pilot", &self.pilot)]
    }
}

impl ComponentKind for AccumulatorSpec {
    const KIND: &'static str = "accumulator";
    fn id(&self) -> &str {
        &self.id
    }
    fn nodes(&self) -> Vec<(&'static str, &str)> {
        vec![("node", &self.node)]
    }
}

/// The hydraulic circuit.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct HydraulicsSpec {
    /// Pressure nodes.
    #[serde(default)]
    pub nodes: Vec<HydraulicNodeSpec>,
    /// Components.
    #[serde(default)]
    pub components: Vec<ComponentSpec>,
}
