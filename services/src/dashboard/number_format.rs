//! Number formatting for tables and axis labels. A value that is missing or
//! not finite is shown as a dash, never as `NaN` or `inf`.

/// Shown for a missing or non-finite value.
pub const MISSING: &str = "–";

/// `value` with `decimals` digits after the point, or [`MISSING`].
pub fn fixed(value: Option<f64>, decimals: usize) -> String {
    match value {
        Some(v) if v.is_finite() => format!("{v:.decimals$}"),
        _ => MISSING.to_string(),
    }
}

/// Percentages below this (and not zero) are written in scientific notation.
const SMALLEST_FIXED_PERCENT: f64 = 0.005;

/// Damage below this share (1e-7 %: a billion such duty cycles would not
/// use up a weld) reads "no measurable damage", not a figure nobody can act
/// on (`2.11e-53 %`).
const SMALLEST_SHOWN_DAMAGE: f64 = 1e-9;

/// A damage fraction as a percentage: `0.1234` -> `12.34 %`; a nonzero
/// percentage that two decimals would show as zero in scientific notation
/// with three significant digits: `2.5e-9` -> `2.50e-7 %`.
pub fn percent(fraction: Option<f64>) -> String {
    match fraction {
        Some(f) if f.is_finite() => {
            let pct = f * 100.0;
            if pct != 0.0 && pct.abs() < SMALLEST_FIXED_PERCENT {
                format!("{pct:.2e} %")
            } else {
                format!("{pct:.2} %")
            }
        }
        _ => MISSING.to_string(),
    }
}

/// A damage fraction as people read it: `0 %` when there is none, "no
/// measurable damage" when there is too little to matter, else [`percent`].
pub fn damage_share(fraction: Option<f64>) -> String {
    match fraction {
        Some(0.0) => "0 %".to_string(),
        Some(f) if f.is_finite() && f.abs() < SMALLEST_SHOWN_DAMAGE => "no measurable damage".to_string(),
        other => percent(other),
    }
}

/// Lives longer than this many years read "more than 100 years".
pub const LONGEST_SHOWN_YEARS: f64 = 100.0;

/// A remaining life in calendar time at the asset's usage: `more than 100
/// years`, `about 12 years`, `about 7 months`, `less than a month`.
pub fn calendar_life(years: Option<f64>) -> String {
    match years {
        Some(y) if y.is_infinite() && y > 0.0 => format!("more than {LONGEST_SHOWN_YEARS:.0} years"),
        Some(y) if !y.is_finite() => MISSING.to_string(),
        Some(y) if y > LONGEST_SHOWN_YEARS => format!("more than {LONGEST_SHOWN_YEARS:.0} years"),
        Some(y) if y >= 2.0 => format!("about {y:.0} years"),
        Some(y) if y * 12.0 >= 1.0 => format!("about {:.0} months", y * 12.0),
        Some(_) => "less than a month".to_string(),
        None => MISSING.to_string(),
    }
}

/// Hours with thousands separators (`12 345 h`), or [`MISSING`].
pub fn hours(value: Option<f64>) -> String {
    match value {
        Some(h) if h.is_finite() && h.abs() < 1e15 => format!("{} h", group_thousands(h.round() as i64)),
        Some(h) if h.is_infinite() && h > 0.0 => "unlimited".to_string(),
        _ => MISSING.to_string(),
    }
}

/// An integer with a thin space between groups of three digits.
fn group_thousands(value: i64) -> String {
    let digits = value.unsigned_abs().to_string();
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push('\u{2009}');
        }
        out.push(c);
    }
    if value < 0 { format!("-{out}") } else { out }
}

/// Tick steps below this are labelled in scientific notation.
const SMALLEST_FIXED_STEP: f64 = 1e-3;

/// An axis tick label: as many decimals as the tick step needs (1-2-5 steps);
/// for steps below 0.001 scientific notation with the mantissa digits the
/// step needs (`2.5e-9`), zero as `0`.
pub fn tick_label(value: f64, step: f64) -> String {
    if step.is_finite() && step > 0.0 && step < SMALLEST_FIXED_STEP {
        if value.abs() < 0.5 * step {
            return "0".to_string();
        }
        let decimals = (value.abs().log10().floor() - step.log10().floor()).clamp(1.0, 6.0) as usize;
        return format!("{value:.decimals$e}");
    }
    let decimals = if step >= 1.0 || step <= 0.0 || !step.is_finite() {
        0
    } else {
        (-step.log10()).ceil().clamp(0.0, 12.0) as usize
    };
    let text = format!("{value:.decimals$}");
    // "-0" and "-0.0" read as zero.
    if text.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') {
        text.trim_start_matches('-').to_string()
    } else {
        text
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Missing and non-finite values read as a dash in every formatter.
    #[test]
    fn non_finite_values_render_as_a_dash() {
        for v in [None, Some(f64::NAN), Some(f64::NEG_INFINITY)] {
            assert_eq!(fixed(v, 2), MISSING);
            assert_eq!(percent(v), MISSING);
            assert_eq!(hours(v), MISSING);
        }
        assert_eq!(hours(Some(f64::INFINITY)), "unlimited");
    }

    /// Percent, grouped hours and tick labels with the decimals the step needs.
    #[test]
    fn values_format_with_units_and_grouping() {
        assert_eq!(percent(Some(0.12345)), "12.35 %");
        assert_eq!(hours(Some(1_234_567.4)), "1\u{2009}234\u{2009}567 h");
        assert_eq!(hours(Some(999.0)), "999 h");
        assert_eq!(tick_label(2.5, 0.5), "2.5");
        assert_eq!(tick_label(-0.0001, 0.01), "0.00");
        assert_eq!(tick_label(200.0, 50.0), "200");
    }

    /// Damage of one short duty cycle (1e-11 as a fraction) stays readable:
    /// percentages under 0.005 % in scientific notation, zero as `0.00 %`;
    /// tick steps under 0.001 in scientific notation, 1-2-5 ticks distinct.
    #[test]
    fn tiny_values_format_in_scientific_notation() {
        assert_eq!(percent(Some(2.5e-9)), "2.50e-7 %");
        assert_eq!(percent(Some(-4e-8)), "-4.00e-6 %");
        assert_eq!(percent(Some(0.0)), "0.00 %");
        assert_eq!(percent(Some(5e-5)), "0.01 %");
        assert_eq!(tick_label(0.0, 2e-10), "0");
        assert_eq!(tick_label(1e-17, 2e-10), "0");
        assert_eq!(tick_label(4e-10, 2e-10), "4.0e-10");
        assert_eq!(tick_label(1.05e-9, 5e-11), "1.05e-9");
        let labels: Vec<String> = (0..6).map(|k| tick_label(1e-9 + k as f64 * 2e-10, 2e-10)).collect();
        for pair in labels.windows(2) {
            assert_ne!(pair[0], pair[1], "{labels:?}");
        }
    }

    /// Damage people read: none, too little to matter, or the percentage;
    /// lives in calendar time, unlimited ones as more than 100 years.
    #[test]
    fn damage_and_life_read_as_people_say_them() {
        assert_eq!(damage_share(Some(0.0)), "0 %");
        assert_eq!(damage_share(Some(2.11e-55)), "no measurable damage");
        assert_eq!(damage_share(Some(9.9e-10)), "no measurable damage");
        assert_eq!(damage_share(Some(9.5e-6)), "9.50e-4 %");
        assert_eq!(damage_share(Some(0.05)), "5.00 %");
        assert_eq!(damage_share(None), MISSING);
        assert_eq!(calendar_life(Some(5.7e6)), "more than 100 years");
        assert_eq!(calendar_life(Some(f64::INFINITY)), "more than 100 years");
        assert_eq!(calendar_life(Some(12.4)), "about 12 years");
        assert_eq!(calendar_life(Some(0.6)), "about 7 months");
        assert_eq!(calendar_life(Some(0.05)), "less than a month");
        assert_eq!(calendar_life(Some(f64::NAN)), MISSING);
    }
}
