//! Human-readable totals: times as "2 h 14 min", energies in kJ.

use crate::move_cost::CostUnit;

/// A total cost written for people: a time as `2 h 14 min`, `14 min 5 s` or `42.0 s`, an
/// energy in kJ (`1234.5 kJ`), an abstract cost as a plain number.
///
/// ```
/// use lstar_terrain::functions::format_cost;
/// use lstar_terrain::CostUnit;
///
/// assert_eq!(format_cost(8040.0, CostUnit::Seconds), "2 h 14 min");
/// assert_eq!(format_cost(845.2, CostUnit::Seconds), "14 min 5 s");
/// assert_eq!(format_cost(42.04, CostUnit::Seconds), "42.0 s");
/// assert_eq!(format_cost(12_345.0, CostUnit::Joules), "12.3 kJ");
/// assert_eq!(format_cost(1234.56, CostUnit::Kilojoules), "1234.6 kJ");
/// assert_eq!(format_cost(17.5, CostUnit::Cost), "17.5");
/// ```
#[must_use]
pub fn format_cost(value: f64, unit: CostUnit) -> String {
    match unit {
        CostUnit::Seconds => format_time(value),
        CostUnit::Joules => format!("{:.1} kJ", value / 1000.0),
        CostUnit::Kilojoules => format!("{value:.1} kJ"),
        _ => format!("{value}"),
    }
}

fn format_time(seconds: f64) -> String {
    if !seconds.is_finite() || seconds < 0.0 {
        return format!("{seconds} s");
    }
    if seconds < 59.95 {
        return format!("{seconds:.1} s");
    }
    // Whole minutes or seconds: the cast cannot overflow for any time a search produces.
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let (s, m) = (seconds.round() as u64, (seconds / 60.0).round() as u64);
    if s < 3600 {
        format!("{} min {} s", s / 60, s % 60)
    } else {
        format!("{} h {} min", m / 60, m % 60)
    }
}
