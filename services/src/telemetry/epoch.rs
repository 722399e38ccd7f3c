//! Times of telemetry on the calendar: Unix epoch seconds from 1970-01-01
//! (0 s) to 2200-01-01 (7 258 118 400 s). Anything else is a mistake of the
//! caller (most often epoch milliseconds), not a duty cycle to store.

/// 1970-01-01T00:00:00Z, epoch s.
pub const EARLIEST_EPOCH_S: f64 = 0.0;
/// 2200-01-01T00:00:00Z, epoch s.
pub const LATEST_EPOCH_S: f64 = 7_258_118_400.0;

/// Checks that `[start_s, start_s + span_s]` lies within 1970..2200; the
/// error says the value, the bounds and, when the value divided by 1000
/// would fit, that it looks like milliseconds.
pub fn check_epoch_span(start_s: f64, span_s: f64) -> Result<(), String> {
    let fits = |t: f64| (EARLIEST_EPOCH_S..LATEST_EPOCH_S).contains(&t);
    let end = start_s + span_s;
    if fits(start_s) && fits(end) {
        return Ok(());
    }
    let bad = if fits(start_s) { end } else { start_s };
    let hint = if fits(bad / 1000.0) {
        "; it looks like milliseconds, send seconds"
    } else {
        ""
    };
    let what = if fits(start_s) { "the last sample at " } else { "" };
    Err(format!(
        "{what}{bad:e} s is not a time between 1970-01-01 and 2200-01-01 (Unix epoch seconds {EARLIEST_EPOCH_S} to {LATEST_EPOCH_S}){hint}"
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn times_outside_1970_to_2200_are_refused_naming_milliseconds() {
        check_epoch_span(1_767_592_800.0, 3600.0).unwrap();
        check_epoch_span(0.0, 1.0).unwrap();
        let e = check_epoch_span(1_767_592_800_000.0, 1.0).unwrap_err();
        assert!(
            e.starts_with("1.7675928e12 s is not a time between 1970") && e.contains("milliseconds"),
            "{e}"
        );
        let e = check_epoch_span(1e308, 0.0).unwrap_err();
        assert!(!e.contains("milliseconds"), "{e}");
        assert!(check_epoch_span(-1.0, 2.0).is_err());
        let e = check_epoch_span(LATEST_EPOCH_S - 1.0, 10.0).unwrap_err();
        assert!(e.starts_with("the last sample at "), "{e}");
        assert!(check_epoch_span(f64::NAN, 0.0).is_err());
    }
}
