//! Campbell et al.'s Lorentz travel-rate curve (2019).

use core::f64::consts::PI;

use crate::cost::SlopeLimit;
use crate::functions::bounds::{maximise, minimise, move_range, slope_range};
use crate::move_cost::{CostUnit, MoveCost};

/// The median (50th percentile) coefficients of the paper's Table, as in `leastcostpath`.
const A: f64 = -2.171;
const B: f64 = 10.064;
const C: f64 = 63.66;
const D: f64 = 0.628;
const E: f64 = -0.00463;

/// Campbell et al.'s travel rate, in m/s, for the slope angle `θ` in degrees
/// (`θ = atan(dh/ds)`): the Lorentz curve plus a linear term,
/// `v(θ) = c·1/(π·b·(1 + ((θ − a)/b)²)) + d + e·θ`, time `ds / v` in seconds. Median
/// coefficients: `a = −2.171`, `b = 10.064`, `c = 63.66`, `d = 0.628`, `e = −0.00463`
/// (fastest near −2°, about 2.65 m/s: the data are fitness-tracker records, runners included).
///
/// `v` stays above 0.2 m/s over all angles (−90° to 90°). Its extrema over an interval of
/// angles are located numerically (dense scan refined by golden section, 10⁻⁹ margin).
///
/// Source: M. J. Campbell, P. E. Dennison, B. W. Butler, W. G. Page, "Using crowdsourced
/// fitness tracker data to model the relationship between slope and travel rates", Applied
/// Geography 106, 2019. Checked against R `leastcostpath` (`cost.R`, function
/// `"campbell 2019"`, `percentile = 0.5`, which takes the angle as `atan(x)·180/π`).
///
/// ```
/// use lstar_terrain::functions::Campbell2019;
/// use lstar_terrain::MoveCost;
///
/// let v0 = 63.66 / (std::f64::consts::PI * 10.064 * (1.0 + (2.171f64 / 10.064).powi(2))) + 0.628;
/// assert!((Campbell2019.cost(10.0, 0.0) - 10.0 / v0).abs() < 1e-9);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Campbell2019;

impl Campbell2019 {
    /// Travel rate in m/s at the angle `deg` in degrees.
    #[inline]
    #[must_use]
    pub fn speed_deg(&self, deg: f64) -> f64 {
        let u = (deg - A) / B;
        C * (1.0 / (PI * B * (1.0 + u * u))) + D + E * deg
    }

    /// Seconds per planar metre at slope `s`.
    #[inline]
    #[must_use]
    pub fn per_metre(&self, s: f64) -> f64 {
        1.0 / self.speed_deg(s.atan().to_degrees())
    }
}

impl MoveCost for Campbell2019 {
    #[inline]
    fn cost(&self, ds: f64, dh: f64) -> f64 {
        ds / self.speed_deg((dh / ds).atan().to_degrees())
    }

    fn unit(&self) -> CostUnit {
        CostUnit::Seconds
    }

    fn min_cost_per_metre(&self, limit: SlopeLimit) -> f64 {
        let (lo, hi) = slope_range(limit);
        let (a, b) = (lo.atan().to_degrees(), hi.atan().to_degrees());
        minimise(|deg| 1.0 / self.speed_deg(deg), a, b)
    }

    fn max_cost(&self, ds: f64, climb: f64, descent: f64) -> f64 {
        let (lo, hi) = move_range(ds, climb, descent);
        let (a, b) = (lo.atan().to_degrees(), hi.atan().to_degrees());
        ds * maximise(|deg| 1.0 / self.speed_deg(deg), a, b)
    }
}
