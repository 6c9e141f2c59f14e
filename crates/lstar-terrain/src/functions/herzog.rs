//! Herzog's sixth-degree polynomial for the energy of walking.

use crate::functions::bounds::{maximise, minimise, poly};

/// `1.64 + 19.825·s + 93.419·s² − 78.199·s³ − 517.39·s⁴ + 278.19·s⁵ + 1337.8·s⁶`.
const C: [f64; 7] = [1.64, 19.825, 93.419, -78.199, -517.39, 278.19, 1337.8];

/// Every critical point of the polynomial lies in `[−R, R]` (Cauchy's bound on the roots of its
/// derivative, `1 + 2069.56/8026.8 < 1.3`); beyond, it grows with `|s|`.
const R: f64 = 1.3;

/// Herzog's energy cost of walking, a sixth-degree polynomial fitted to Minetti et al.'s
/// measurements (2002), per planar metre, for the signed slope `s = dh/ds`:
/// `1337.8·s⁶ + 278.19·s⁵ − 517.39·s⁴ − 78.199·s³ + 93.419·s² + 19.825·s + 1.64`.
///
/// A relative energy (proportional to J/(kg·m)), so the unit is the abstract `cost`. Least
/// near `s = −0.1` (≈ 0.617); its minimum and maximum over a slope interval are located
/// numerically (a dense scan refined by golden section, with a 10⁻⁹ safety margin).
///
/// Sources: I. Herzog, "Theory and practice of cost functions", Fusion of Cultures, CAA 2010
/// (published 2013); A. E. Minetti et al., "Energy cost of walking and running at extreme uphill
/// and downhill slopes", Journal of Applied Physiology 93, 2002. Checked against R
/// `leastcostpath` (`cost.R`, function `"herzog"`, which returns the reciprocal of the same
/// polynomial).
///
/// ```
/// use lstar_terrain::functions::Herzog;
/// use lstar_terrain::MoveCost;
///
/// assert!((Herzog.cost(10.0, 0.0) - 16.4).abs() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Herzog;

impl Herzog {
    /// Cost per planar metre at slope `s`.
    #[inline]
    #[must_use]
    pub fn per_metre(&self, s: f64) -> f64 {
        poly(&C, s)
    }
}

slope_function_cost!(
    Herzog,
    Cost,
    min: |f, lo, hi| minimise(|s| f.per_metre(s), lo.max(-R), hi.min(R)),
    max: |f, lo, hi| maximise(|s| f.per_metre(s), lo, hi),
);
