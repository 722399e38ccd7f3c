//! Calendar dates and timestamps of Unix times (proleptic Gregorian, UTC):
//! the dashboard's axis labels and the times the store, the recordings and
//! the pages name.

/// The `YYYY-MM-DD` date (UTC) of a Unix time in seconds.
///
/// Days are converted to a civil date with the era-based algorithm of
/// H. Hinnant, "chrono-Compatible Low-Level Date Algorithms" (days_from_civil
/// inverse): 400-year eras of 146097 days, years starting on 1 March.
pub fn date_of_unix_seconds(unix_s: f64) -> String {
    let days = (unix_s / 86_400.0).floor() as i64;
    let (year, month, day) = civil_from_days(days);
    format!("{year:04}-{month:02}-{day:02}")
}

/// The RFC 3339 UTC timestamp (`YYYY-MM-DDTHH:MM:SSZ`, whole seconds) of a
/// Unix time in milliseconds.
pub fn timestamp_of_unix_ms(unix_ms: i64) -> String {
    let seconds = unix_ms.div_euclid(1000);
    let (year, month, day) = civil_from_days(seconds.div_euclid(86_400));
    let of_day = seconds.rem_euclid(86_400);
    format!(
        "{year:04}-{month:02}-{day:02}T{:02}:{:02}:{:02}Z",
        of_day / 3600,
        of_day % 3600 / 60,
        of_day % 60
    )
}

/// (year, month 1..=12, day 1..=31) of the day number counted from 1970-01-01.
fn civil_from_days(days: i64) -> (i64, u32, u32) {
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let day_of_era = z.rem_euclid(146_097);
    let year_of_era = (day_of_era - day_of_era / 1460 + day_of_era / 36_524 - day_of_era / 146_096) / 365;
    let day_of_year = day_of_era - (365 * year_of_era + year_of_era / 4 - year_of_era / 100);
    let month_index = (5 * day_of_year + 2) / 153;
    let day = (day_of_year - (153 * month_index + 2) / 5 + 1) as u32;
    let month = if month_index < 10 {
        month_index + 3
    } else {
        month_index - 9
    } as u32;
    let year = year_of_era + era * 400 + i64::from(month <= 2);
    (year, month, day)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference dates from the Unix epoch definition (POSIX) and well-known timestamps:
    /// 0 = 1970-01-01, 951782400 = 2000-02-29 (leap day of a century leap year),
    /// 1709251199 = 2024-02-29T23:59:59, -86400 = 1969-12-31.
    #[test]
    fn date_of_unix_seconds_matches_known_timestamps() {
        assert_eq!(date_of_unix_seconds(0.0), "1970-01-01");
        assert_eq!(date_of_unix_seconds(951_782_400.0), "2000-02-29");
        assert_eq!(date_of_unix_seconds(1_709_251_199.0), "2024-02-29");
        assert_eq!(date_of_unix_seconds(1_709_251_200.0), "2024-03-01");
        assert_eq!(date_of_unix_seconds(-86_400.0), "1969-12-31");
    }

    /// The start of tests/data/cmm-lift-duty-1.csv, 1767592800 s, is
    /// 2026-01-05 06:00:00 UTC (tests/data/README.md); milliseconds are cut,
    /// and -1 ms is the last second of 1969.
    #[test]
    fn timestamp_of_unix_ms_matches_known_instants() {
        assert_eq!(timestamp_of_unix_ms(1_767_592_800_000), "2026-01-05T06:00:00Z");
        assert_eq!(timestamp_of_unix_ms(1_709_251_199_999), "2024-02-29T23:59:59Z");
        assert_eq!(timestamp_of_unix_ms(-1), "1969-12-31T23:59:59Z");
    }
}
