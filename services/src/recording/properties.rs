//! What a recording is of, for the viewer's recording list and its
//! properties panel: besides the recording's name (`RecordingData::name`),
//! the time the recorded duty cycle started (the recording's start time)
//! and named text properties (machine, asset, run id, duty-cycle start),
//! logged as one static row of the entity `__properties/hydrotwin`.

/// The entity below Rerun's `__properties` that holds [`RecordingProperties::values`].
pub const PROPERTIES_ENTITY: &str = "hydrotwin";

/// The properties of a recording.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RecordingProperties {
    /// When the recorded duty cycle started, Unix epoch seconds (`None` for
    /// a run over the machine's own scenario, which has no wall-clock start).
    pub start_epoch_s: Option<f64>,
    /// Named text properties, in the order given (`machine`, `asset`, ...).
    pub values: Vec<(String, String)>,
}

impl RecordingProperties {
    /// The properties with `name = value` added.
    pub fn with(mut self, name: &str, value: impl Into<String>) -> Self {
        self.values.push((name.to_string(), value.into()));
        self
    }

    /// The value of property `name`, if set.
    pub fn get(&self, name: &str) -> Option<&str> {
        self.values.iter().find(|(n, _)| n == name).map(|(_, v)| v.as_str())
    }
}
