//! The day life is reckoned on: today's UTC date, from the store's clock.

use hydrotwin_core::fatigue::CivilDate;

use crate::store::now_ms;

/// Today's UTC date.
pub fn today() -> CivilDate {
    CivilDate::from_days_since_epoch(now_ms().div_euclid(86_400_000))
}
