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

/// A damage fraction as a percentage: `0.1234` -> `12.34 %`.
pub fn percent(fraction: Option<f64>) -> String {
    match fraction {
        Some(f) if f.is_finite() => format!("{:.2} %", f * 100.0),
        _ => MISSING.to_string(),
    }
}

/// Scientific notation with three decimals (`1.235e-7`) for tiny values such as the
/// damage of one run, or [`MISSING`].
pub fn scientific(value: Option<f64>) -> String {
    match value {
        Some(v) if v.is_finite() => format!("{v:.3e}"),
        _ => MISSING.to_string(),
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

/// An axis tick label: as many decimals as the tick step needs (1-2-5 steps).
pub fn tick_label(value: f64, step: f64) -> String {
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
        assert_eq!(scientific(Some(1.23456e-7)), "1.235e-7");
        assert_eq!(scientific(Some(f64::NAN)), MISSING);
        assert_eq!(tick_label(2.5, 0.5), "2.5");
        assert_eq!(tick_label(-0.0001, 0.01), "0.00");
        assert_eq!(tick_label(200.0, 50.0), "200");
    }
}
