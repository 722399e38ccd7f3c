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
        assert_eq!(scientific(Some(1.23456e-7)), "1.235e-7");
        assert_eq!(scientific(Some(f64::NAN)), MISSING);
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
}
