//! Llobera and Sluckin's metabolic energy of walking.

use crate::functions::bounds::{increasing_root, poly, MARGIN};

/// `2.635 + 17.37·s + 42.37·s² − 21.43·s³ + 14.93·s⁴`.
const C: [f64; 5] = [2.635, 17.37, 42.37, -21.43, 14.93];
/// Its derivative.
const D: [f64; 4] = [17.37, 2.0 * 42.37, 3.0 * -21.43, 4.0 * 14.93];

/// Llobera and Sluckin's energy of walking, in kJ per planar metre, for the signed slope
/// `s = dh/ds`: `E(s) = 2.635 + 17.37·s + 42.37·s² − 21.43·s³ + 14.93·s⁴`; a move costs
/// `ds·E(s)` kJ.
///
/// `E` is convex (its second derivative `84.74 − 128.58·s + 179.16·s²` has no real root), so
/// its least value over the allowed slopes is at the root of `E′` (near `s = −0.177`,
/// about 1.02 kJ/m) or at the limit nearest to it.
///
/// Source: M. Llobera, T. J. Sluckin, "Zigzagging: theoretical insights on climbing
/// strategies", Journal of Theoretical Biology 249, 2007. Checked against R `leastcostpath`
/// (`cost.R`, function `"llobera-sluckin"`, which returns `1/E(x)` with the same
/// coefficients).
///
/// ```
/// use lstar_terrain::functions::LloberaSluckin;
/// use lstar_terrain::MoveCost;
///
/// assert!((LloberaSluckin.cost(10.0, 0.0) - 26.35).abs() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LloberaSluckin;

impl LloberaSluckin {
    /// Kilojoules per planar metre at slope `s`.
    #[inline]
    #[must_use]
    pub fn per_metre(&self, s: f64) -> f64 {
        poly(&C, s)
    }
}

slope_function_cost!(
    LloberaSluckin,
    Kilojoules,
    // E′ is increasing, and its root lies in [−1, 1].
    min: |f, lo, hi| {
        let s = increasing_root(|x| poly(&D, x), lo.max(-1.0), hi.min(1.0));
        f.per_metre(s.clamp(lo, hi)) * (1.0 - MARGIN)
    },
);
