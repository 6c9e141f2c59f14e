//! Márquez-Pérez et al.'s modified Tobler hiking function.

/// The modified Tobler hiking function: speed `v(s) = 4.8·exp(−5.3·|0.7·s + 0.03|)` km/h for
/// the signed slope `s = dh/ds`, time `ds / v` in seconds. Fastest at `s = −0.03/0.7`
/// (4.8 km/h, 0.75 s/m).
///
/// Source: J. Márquez-Pérez, I. Vallejo-Villalta, J. I. Álvarez-Francoso, "Estimated travel
/// time for walking trails in natural areas", Geografisk Tidsskrift 117(1), 2017. Checked
/// against R `leastcostpath` (`cost.R`, function `"modified tobler"`, speed in km/h as written
/// there).
///
/// ```
/// use lstar_terrain::functions::MarquezPerez;
/// use lstar_terrain::MoveCost;
///
/// // Flat ground: 4.8·exp(−5.3·0.03) km/h.
/// let v = 4.8 * (-5.3f64 * 0.03).exp() / 3.6;
/// assert!((MarquezPerez.cost(10.0, 0.0) - 10.0 / v).abs() < 1e-9);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MarquezPerez;

impl MarquezPerez {
    /// Seconds per planar metre at slope `s`: `3.6 / v(s)`.
    #[inline]
    #[must_use]
    pub fn per_metre(&self, s: f64) -> f64 {
        0.75 * (5.3 * (0.7 * s + 0.03).abs()).exp()
    }
}

slope_function_cost!(
    MarquezPerez,
    Seconds,
    min: |f, lo, hi| f.per_metre((-0.03f64 / 0.7).clamp(lo, hi)),
);
