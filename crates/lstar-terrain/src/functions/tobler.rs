//! Tobler's hiking function, on and off path.

/// Tobler's hiking function: walking speed `v(s) = f · 6·exp(−3.5·|s + 0.05|)` km/h for the
/// signed slope `s = dh/ds`, time `ds / v` in seconds.
///
/// `f = 1` on paths (`tobler`), `f = 0.6` off path (`tobler-offpath`, Tobler's own factor for
/// cross-country travel). The fastest slope is `s = −0.05` (a gentle descent), at 6 km/h
/// (0.6 s/m) on paths; the heuristic's factor is the time per metre at that slope, or at the
/// nearest slope the limit allows.
///
/// Source: W. Tobler, "Three presentations on geographical analysis and modeling", NCGIA
/// technical report 93-1, 1993. Checked against R `leastcostpath` (`cost.R`, functions
/// `"tobler"` and `"tobler offpath"`, which return the speed in m/s as
/// `6·exp(−3.5·|x + 0.05|)/3.6`, times 0.6 off path).
///
/// ```
/// use lstar_terrain::functions::Tobler;
/// use lstar_terrain::MoveCost;
///
/// let t = Tobler::on_path();
/// assert!((t.cost(100.0, -5.0) - 60.0).abs() < 1e-9); // 100 m at the best slope: 6 km/h
/// assert!(Tobler::off_path().cost(100.0, -5.0) > 99.999);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tobler {
    /// Seconds per metre at the best slope: `3.6 / (6·f)`.
    pace: f64,
}

impl Tobler {
    /// On paths: 6 km/h at `s = −0.05`.
    #[must_use]
    pub fn on_path() -> Self {
        Self::with_speed_factor(1.0)
    }

    /// Off path: Tobler's factor 0.6 on the speed.
    #[must_use]
    pub fn off_path() -> Self {
        Self::with_speed_factor(0.6)
    }

    fn with_speed_factor(f: f64) -> Self {
        Self {
            pace: 3.6 / (6.0 * f),
        }
    }

    /// Seconds per planar metre at slope `s`.
    #[inline]
    #[must_use]
    pub fn per_metre(&self, s: f64) -> f64 {
        self.pace * (3.5 * (s + 0.05).abs()).exp()
    }
}

slope_function_cost!(Tobler, Seconds, min: |f, lo, hi| f.per_metre((-0.05f64).clamp(lo, hi)));
