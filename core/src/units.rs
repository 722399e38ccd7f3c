//! Units at the edges. Names of channels and file fields end in a unit
//! suffix (`p_lift_a_bar`, `x_lift_mm`, `q_pump_lpm`); values are converted
//! to SI on the way in and from SI on the way out. The code itself is SI.

use serde::{Deserialize, Serialize};

/// A unit a channel or field can carry, and its conversion to SI.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Unit {
    /// Seconds.
    Second,
    /// Milliseconds.
    Millisecond,
    /// Metres.
    Metre,
    /// Millimetres.
    Millimetre,
    /// Centimetres.
    Centimetre,
    /// Pascal.
    Pascal,
    /// Kilopascal.
    Kilopascal,
    /// Megapascal (also N/mm^2, the unit of stresses).
    Megapascal,
    /// Bar (1e5 Pa).
    Bar,
    /// Cubic metres per second.
    CubicMetrePerSecond,
    /// Litres per minute.
    LitrePerMinute,
    /// Cubic metres.
    CubicMetre,
    /// Litres.
    Litre,
    /// Cubic centimetres.
    CubicCentimetre,
    /// Newton.
    Newton,
    /// Kilonewton.
    Kilonewton,
    /// Kilogram.
    Kilogram,
    /// Radian.
    Radian,
    /// Degree.
    Degree,
    /// Metres per second.
    MetrePerSecond,
    /// Millimetres per second.
    MillimetrePerSecond,
    /// Percent (-100..100 for spool commands); SI value is the fraction.
    Percent,
    /// Dimensionless fraction.
    Fraction,
    /// Degrees Celsius; SI value is kelvin.
    Celsius,
    /// Kelvin.
    Kelvin,
    /// Hertz.
    Hertz,
    /// Volt (analogue command signals).
    Volt,
    /// Milliampere (analogue command signals).
    Milliampere,
}

/// Suffixes recognised at the end of a name, longest first where one is the
/// tail of another.
const SUFFIXES: [(&str, Unit); 29] = [
    ("m3_s", Unit::CubicMetrePerSecond),
    ("mm_s", Unit::MillimetrePerSecond),
    ("m_s", Unit::MetrePerSecond),
    ("l_min", Unit::LitrePerMinute),
    ("lpm", Unit::LitrePerMinute),
    ("ms", Unit::Millisecond),
    ("s", Unit::Second),
    ("mm", Unit::Millimetre),
    ("cm3", Unit::CubicCentimetre),
    ("cm", Unit::Centimetre),
    ("m3", Unit::CubicMetre),
    ("m", Unit::Metre),
    ("kpa", Unit::Kilopascal),
    ("mpa", Unit::Megapascal),
    ("pa", Unit::Pascal),
    ("bar", Unit::Bar),
    ("l", Unit::Litre),
    ("kn", Unit::Kilonewton),
    ("n", Unit::Newton),
    ("kg", Unit::Kilogram),
    ("rad", Unit::Radian),
    ("deg", Unit::Degree),
    ("pct", Unit::Percent),
    ("frac", Unit::Fraction),
    ("c", Unit::Celsius),
    ("k", Unit::Kelvin),
    ("hz", Unit::Hertz),
    ("v", Unit::Volt),
    ("ma", Unit::Milliampere),
];

/// The physical dimension of a unit: channels only drive inputs of the same dimension.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Dimension {
    /// s.
    Time,
    /// m.
    Length,
    /// Pa.
    Pressure,
    /// m^3/s.
    Flow,
    /// m^3.
    Volume,
    /// N.
    Force,
    /// kg.
    Mass,
    /// rad.
    Angle,
    /// m/s.
    Velocity,
    /// Fractions and percentages, and analogue command signals scaled to them.
    Ratio,
    /// K.
    Temperature,
    /// 1/s.
    Frequency,
    /// V.
    Voltage,
    /// A.
    Current,
}

impl Unit {
    /// The dimension of the unit.
    pub fn dimension(self) -> Dimension {
        match self {
            Unit::Second | Unit::Millisecond => Dimension::Time,
            Unit::Metre | Unit::Millimetre | Unit::Centimetre => Dimension::Length,
            Unit::Pascal | Unit::Kilopascal | Unit::Megapascal | Unit::Bar => Dimension::Pressure,
            Unit::CubicMetrePerSecond | Unit::LitrePerMinute => Dimension::Flow,
            Unit::CubicMetre | Unit::Litre | Unit::CubicCentimetre => Dimension::Volume,
            Unit::Newton | Unit::Kilonewton => Dimension::Force,
            Unit::Kilogram => Dimension::Mass,
            Unit::Radian | Unit::Degree => Dimension::Angle,
            Unit::MetrePerSecond | Unit::MillimetrePerSecond => Dimension::Velocity,
            Unit::Percent | Unit::Fraction => Dimension::Ratio,
            Unit::Celsius | Unit::Kelvin => Dimension::Temperature,
            Unit::Hertz => Dimension::Frequency,
            Unit::Volt => Dimension::Voltage,
            Unit::Milliampere => Dimension::Current,
        }
    }

    /// Parses a unit name (`bar`, `MPa`, `l_min`, ...), case-insensitive.
    pub fn parse(name: &str) -> Option<Unit> {
        let lower = name.to_ascii_lowercase();
        SUFFIXES.iter().find(|(s, _)| *s == lower).map(|(_, u)| *u)
    }

    /// Splits `p_lift_a_bar` into (`p_lift_a`, Bar). Names without a known
    /// unit suffix give `None`.
    pub fn split_suffix(name: &str) -> Option<(&str, Unit)> {
        let lower = name.to_ascii_lowercase();
        for (suffix, unit) in SUFFIXES {
            if lower.len() > suffix.len() + 1
                && lower.ends_with(suffix)
                && lower.as_bytes()[lower.len() - suffix.len() - 1] == b'_'
            {
                return Some((&name[..name.len() - suffix.len() - 1], unit));
            }
        }
        None
    }

    /// `si = value * factor + offset`.
    fn factor_offset(self) -> (f64, f64) {
        match self {
            Unit::Second | Unit::Metre | Unit::Pascal | Unit::CubicMetrePerSecond | Unit::CubicMetre => (1.0, 0.0),
            Unit::Newton | Unit::Kilogram | Unit::Radian | Unit::MetrePerSecond | Unit::Fraction => (1.0, 0.0),
            Unit::Kelvin | Unit::Hertz | Unit::Volt => (1.0, 0.0),
            Unit::Millisecond | Unit::Millimetre | Unit::MillimetrePerSecond => (1e-3, 0.0),
            Unit::Milliampere => (1e-3, 0.0),
            Unit::Centimetre => (1e-2, 0.0),
            Unit::Kilopascal | Unit::Kilonewton => (1e3, 0.0),
            Unit::Megapascal => (1e6, 0.0),
            Unit::Bar => (1e5, 0.0),
            Unit::LitrePerMinute => (1e-3 / 60.0, 0.0),
            Unit::Litre => (1e-3, 0.0),
            Unit::CubicCentimetre => (1e-6, 0.0),
            Unit::Degree => (std::f64::consts::PI / 180.0, 0.0),
            Unit::Percent => (1e-2, 0.0),
            Unit::Celsius => (1.0, 273.15),
        }
    }

    /// Converts a value in this unit to SI.
    pub fn to_si(self, value: f64) -> f64 {
        let (f, o) = self.factor_offset();
        value * f + o
    }

    /// Converts an SI value to this unit.
    pub fn from_si(self, value: f64) -> f64 {
        let (f, o) = self.factor_offset();
        (value - o) / f
    }

    /// The symbol people read (`MPa`, `l/min`, `°C`).
    pub fn symbol(self) -> &'static str {
        match self {
            Unit::Second => "s",
            Unit::Millisecond => "ms",
            Unit::Metre => "m",
            Unit::Millimetre => "mm",
            Unit::Centimetre => "cm",
            Unit::Pascal => "Pa",
            Unit::Kilopascal => "kPa",
            Unit::Megapascal => "MPa",
            Unit::Bar => "bar",
            Unit::CubicMetrePerSecond => "m³/s",
            Unit::LitrePerMinute => "l/min",
            Unit::CubicMetre => "m³",
            Unit::Litre => "l",
            Unit::CubicCentimetre => "cm³",
            Unit::Newton => "N",
            Unit::Kilonewton => "kN",
            Unit::Kilogram => "kg",
            Unit::Radian => "rad",
            Unit::Degree => "°",
            Unit::MetrePerSecond => "m/s",
            Unit::MillimetrePerSecond => "mm/s",
            Unit::Percent => "%",
            Unit::Fraction => "-",
            Unit::Celsius => "°C",
            Unit::Kelvin => "K",
            Unit::Hertz => "Hz",
            Unit::Volt => "V",
            Unit::Milliampere => "mA",
        }
    }

    /// The suffix written in names (`bar`, `lpm`, `mm`).
    pub fn suffix(self) -> &'static str {
        SUFFIXES.iter().find(|(_, u)| *u == self).map_or("", |(s, _)| *s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn channel_names_split_into_quantity_and_unit() {
        assert_eq!(Unit::split_suffix("p_lift_a_bar"), Some(("p_lift_a", Unit::Bar)));
        assert_eq!(Unit::split_suffix("x_lift_mm"), Some(("x_lift", Unit::Millimetre)));
        assert_eq!(Unit::split_suffix("q_pump_lpm"), Some(("q_pump", Unit::LitrePerMinute)));
        assert_eq!(
            Unit::split_suffix("spool_lift_pct"),
            Some(("spool_lift", Unit::Percent))
        );
        assert_eq!(Unit::split_suffix("oil_temp_c"), Some(("oil_temp", Unit::Celsius)));
        assert_eq!(
            Unit::split_suffix("v_rod_mm_s"),
            Some(("v_rod", Unit::MillimetrePerSecond))
        );
        assert_eq!(
            Unit::split_suffix("stress_hs_lug_mpa"),
            Some(("stress_hs_lug", Unit::Megapascal))
        );
        assert_eq!(Unit::split_suffix("pressure_furlongs"), None);
        assert_eq!(Unit::split_suffix("bar"), None);
    }

    /// 1 bar = 1e5 Pa; 60 l/min = 1e-3 m^3/s; 0 degC = 273.15 K.
    #[test]
    fn conversions_round_trip_and_match_definitions() {
        assert_eq!(Unit::Bar.to_si(150.0), 1.5e7);
        assert!((Unit::LitrePerMinute.to_si(60.0) - 1e-3).abs() < 1e-18);
        assert_eq!(Unit::Celsius.to_si(0.0), 273.15);
        for u in SUFFIXES.iter().map(|(_, u)| *u) {
            let x = 12.34;
            assert!((u.from_si(u.to_si(x)) - x).abs() < 1e-12, "{u:?}");
            assert_eq!(Unit::parse(u.suffix()), Some(u));
        }
    }
}
