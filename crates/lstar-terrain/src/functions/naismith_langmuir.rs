//! Naismith's rule with Langmuir's corrections for descents.

use crate::functions::bounds::max_of;

/// Flat pace: 5 km/h, in seconds per metre.
const FLAT: f64 = 0.72;
/// `tan 5°`: gentler descents get no correction.
const TAN_5: f64 = 0.087_488_663_525_924_01;
/// `tan 12°`: the border between gentle and steep descents.
const TAN_12: f64 = 0.212_556_561_670_022_13;

/// Naismith's rule with Langmuir's corrections, in seconds, for the slope `s = dh/ds`
/// (`θ = atan s`), per planar metre:
///
/// | slope | pace (s/m) | rule |
/// |---|---|---|
/// | `θ ≥ 0` | `0.72 + 6·s` | 1 h per 5 km, plus 1 h per 600 m of climb (Naismith, metric) |
/// | `−5° < θ < 0` | `0.72` | no correction for gentle descents |
/// | `−12° < θ ≤ −5°` | `0.72 + 2·s` | 10 min less per 300 m of descent (Langmuir) |
/// | `θ ≤ −12°` | `0.72 − 2·s` | 10 min more per 300 m of descent (Langmuir) |
///
/// Sources: W. W. Naismith, Scottish Mountaineering Club Journal 2, 1892 (1 h per 3 miles and
/// per 2000 ft; the metric 5 km/h and 600 m are the usual rounding, used by Aitken 1977 and
/// GRASS r.walk); E. Langmuir, *Mountaincraft and Leadership*, 1984 (the descent corrections,
/// 10 min per 300 m = 2 s per metre of descent). Checked against R `leastcostpath` (`cost.R`,
/// function `"naismith"`, the same four bands); `leastcostpath` uses a speed of 1.40 m/s
/// (0.714 s/m) in the `−5° < θ ≤ 0` band where this function keeps Naismith's 5 km/h
/// (0.72 s/m), so that the pace is continuous at `θ = 0`.
///
/// ```
/// use lstar_terrain::functions::NaismithLangmuir;
/// use lstar_terrain::MoveCost;
///
/// let n = NaismithLangmuir;
/// assert!((n.cost(5000.0, 600.0) - 7200.0).abs() < 1e-9); // 5 km and 600 m up: 2 h
/// assert!((n.cost(100.0, -15.0) - (72.0 - 30.0)).abs() < 1e-9); // gentle descent
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NaismithLangmuir;

impl NaismithLangmuir {
    /// Seconds per planar metre at slope `s`.
    #[inline]
    #[must_use]
    pub fn per_metre(&self, s: f64) -> f64 {
        if s >= 0.0 {
            FLAT + 6.0 * s
        } else if s > -TAN_5 {
            FLAT
        } else if s > -TAN_12 {
            FLAT + 2.0 * s
        } else {
            FLAT - 2.0 * s
        }
    }
}

// The least cost per metre is the infimum over the allowed slopes: the pace just above
// `θ = −12°` when the limit reaches it, else at the steepest allowed gentle descent, else the
// flat pace.
slope_function_cost!(
    NaismithLangmuir,
    Seconds,
    min: |_f, lo, _| if lo <= -TAN_12 {
        FLAT - 2.0 * TAN_12
    } else if lo <= -TAN_5 {
        FLAT + 2.0 * lo
    } else {
        FLAT
    },
    max: |f, lo, hi| max_of(&[f.per_metre(lo), f.per_metre(hi), FLAT]),
);
