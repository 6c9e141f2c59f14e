//! Irmischer and Clarke's walking speeds, on and off road.

use crate::cost::SlopeLimit;
use crate::functions::bounds::{max_of, move_range, slope_range};
use crate::move_cost::{CostUnit, MoveCost};

/// Irmischer and Clarke's walking speed, in m/s, for the signed slope in percent
/// `S = 100·dh/ds`: `v = 0.11 + A·exp(−(S + m)² / (2·30²))`, time `ds / v` in seconds.
///
/// - on road (`irmischer-clarke`): `A = 1`, `m = 5` (fastest at −5 %, 1.11 m/s);
/// - off road (`irmischer-clarke-offpath`): `A = 0.67`, `m = 2` (fastest at −2 %, 0.78 m/s).
///
/// These are the paper's male models, with the **signed** slope: descents are faster than
/// climbs of the same grade. R `leastcostpath` (`cost.R`, `"irmischer-clarke male"` and
/// `"irmischer-clarke offpath male"`) evaluates the same formula on `|S|`, which makes the
/// function symmetric (fastest on the flat) and gives e.g. `0.11 + exp(−25/1800)` m/s at `S = 0`
/// where this function gives the same value but is faster at `S = −5`.
///
/// Source: I. J. Irmischer, K. C. Clarke, "Measuring and modeling the speed of human
/// navigation", Cartography and Geographic Information Science 45(2), 2018.
///
/// ```
/// use lstar_terrain::functions::IrmischerClarke;
/// use lstar_terrain::MoveCost;
///
/// let ic = IrmischerClarke::on_road();
/// assert!((ic.cost(111.0, -5.55) - 100.0).abs() < 1e-9); // −5 %: 1.11 m/s
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IrmischerClarke {
    amplitude: f64,
    /// The fastest slope is `−shift` percent.
    shift: f64,
}

impl IrmischerClarke {
    /// On road (the paper's on-road male model).
    #[must_use]
    pub fn on_road() -> Self {
        Self {
            amplitude: 1.0,
            shift: 5.0,
        }
    }

    /// Off road (the paper's off-road male model).
    #[must_use]
    pub fn off_road() -> Self {
        Self {
            amplitude: 0.67,
            shift: 2.0,
        }
    }

    /// Walking speed in m/s at slope `s` (a gradient, not percent).
    #[inline]
    #[must_use]
    pub fn speed(&self, s: f64) -> f64 {
        let x = 100.0 * s + self.shift;
        0.11 + self.amplitude * (-(x * x) / (2.0 * 30.0 * 30.0)).exp()
    }

    /// Seconds per planar metre at slope `s`.
    #[inline]
    #[must_use]
    pub fn per_metre(&self, s: f64) -> f64 {
        1.0 / self.speed(s)
    }
}

impl MoveCost for IrmischerClarke {
    #[inline]
    fn cost(&self, ds: f64, dh: f64) -> f64 {
        ds / self.speed(dh / ds)
    }

    fn unit(&self) -> CostUnit {
        CostUnit::Seconds
    }

    fn min_cost_per_metre(&self, limit: SlopeLimit) -> f64 {
        let (lo, hi) = slope_range(limit);
        self.per_metre((-self.shift / 100.0).clamp(lo, hi))
    }

    fn max_cost(&self, ds: f64, climb: f64, descent: f64) -> f64 {
        let (lo, hi) = move_range(ds, climb, descent);
        ds * max_of(&[self.per_metre(lo), self.per_metre(hi)])
    }
}
