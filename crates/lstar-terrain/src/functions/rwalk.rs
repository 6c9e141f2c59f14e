//! GRASS GIS r.walk's walking time.

use crate::cost::SlopeLimit;
use crate::functions::bounds::{max_of, move_range, slope_range};
use crate::move_cost::{CostUnit, MoveCost};

/// GRASS r.walk's walking time (Aitken 1977, Langmuir 1984), in seconds:
///
/// `T = a·ΔS + k·Δh`, with `k = b` when `Δh ≥ 0`, `k = c` on moderate descents
/// (`slope_factor ≤ Δh/ΔS < 0`) and `k = d` on steep ones (`Δh/ΔS < slope_factor`).
///
/// Defaults as in r.walk's `walk_coeff` and `slope_factor`: `a = 0.72` s/m, `b = 6.0`,
/// `c = 1.9998`, `d = −1.9998`, `slope_factor = −0.2125` (≈ tan −12°). With the defaults a
/// moderate descent saves about 2 s per metre dropped, a steep one costs 2 s more.
///
/// r.walk adds `λ·friction·ΔS` for a friction map; that term is the terrain's friction
/// option, not part of this function. r.walk measures every move (orthogonal, diagonal and
/// knight) from the cell-centre height difference `Δh` and the planar distance `ΔS` between
/// the two centres, which is what the terrain space passes here, so with a zero friction map
/// the accumulated costs match r.walk's output.
///
/// Source: GRASS GIS `raster/r.walk/main.c` (the per-neighbour cost terms and the parameter
/// defaults, read from the source) and its manual page.
///
/// ```
/// use lstar_terrain::functions::Rwalk;
/// use lstar_terrain::MoveCost;
///
/// let r = Rwalk::default();
/// assert!((r.cost(10.0, 1.0) - (7.2 + 6.0)).abs() < 1e-12); // climb
/// assert!((r.cost(10.0, -1.0) - (7.2 - 1.9998)).abs() < 1e-12); // moderate descent
/// assert!((r.cost(10.0, -3.0) - (7.2 + 3.0 * 1.9998)).abs() < 1e-12); // steep descent
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rwalk {
    /// Seconds per planar metre on the flat (`> 0`).
    pub a: f64,
    /// Seconds per metre of climb (`≥ 0`).
    pub b: f64,
    /// Seconds per metre of moderate descent, counted on the negative `Δh` (positive values
    /// make moderate descents faster; `a + c·slope_factor > 0` keeps every move positive).
    pub c: f64,
    /// Seconds per metre of steep descent, counted on the negative `Δh` (`≤ 0`).
    pub d: f64,
    /// The slope between moderate and steep descents (`< 0`).
    pub slope_factor: f64,
}

impl Default for Rwalk {
    fn default() -> Self {
        Self {
            a: 0.72,
            b: 6.0,
            c: 1.9998,
            d: -1.9998,
            slope_factor: -0.2125,
        }
    }
}

impl Rwalk {
    /// Checks the coefficients: the name of the first bad one and what it must be.
    ///
    /// # Errors
    /// `(field, expected)` for the first coefficient that could make a move cost `≤ 0`.
    pub fn check(&self) -> Result<(), (&'static str, &'static str)> {
        let finite = [self.a, self.b, self.c, self.d, self.slope_factor]
            .iter()
            .all(|v| v.is_finite());
        if !finite {
            return Err(("a, b, c, d, slope_factor", "finite numbers"));
        }
        if self.a <= 0.0 {
            return Err(("a", "a number > 0 (seconds per metre on the flat)"));
        }
        if self.b < 0.0 {
            return Err(("b", "a number >= 0"));
        }
        if self.d > 0.0 {
            return Err(("d", "a number <= 0"));
        }
        if self.slope_factor >= 0.0 {
            return Err(("slope_factor", "a number < 0"));
        }
        if self.a + self.c * self.slope_factor <= 0.0 {
            return Err(("c", "a value with a + c * slope_factor > 0"));
        }
        Ok(())
    }

    /// The coefficient of `Δh` at slope `s`.
    #[inline]
    fn k(&self, s: f64) -> f64 {
        if s >= 0.0 {
            self.b
        } else if s < self.slope_factor {
            self.d
        } else {
            self.c
        }
    }

    /// Seconds per planar metre at slope `s`.
    #[inline]
    #[must_use]
    pub fn per_metre(&self, s: f64) -> f64 {
        self.a + self.k(s) * s
    }
}

impl MoveCost for Rwalk {
    /// r.walk's terms, in r.walk's order: the slope class from `Δh/ΔS`, then `Δh·k + ΔS·a`.
    #[inline]
    fn cost(&self, ds: f64, dh: f64) -> f64 {
        dh * self.k(dh / ds) + ds * self.a
    }

    fn unit(&self) -> CostUnit {
        CostUnit::Seconds
    }

    /// The infimum of the three linear pieces over the allowed slopes: `a` (climbs, and the
    /// flat end of the moderate piece when `c ≤ 0`), the moderate piece at its steepest
    /// allowed slope, and the steep piece next to `slope_factor` when allowed.
    fn min_cost_per_metre(&self, limit: SlopeLimit) -> f64 {
        let (lo, _) = slope_range(limit);
        let mut m = self.a;
        if lo < 0.0 {
            m = m.min(self.a + self.c * lo.max(self.slope_factor));
        }
        if lo < self.slope_factor {
            m = m.min(self.a + self.d * self.slope_factor);
        }
        m
    }

    fn max_cost(&self, ds: f64, climb: f64, descent: f64) -> f64 {
        let (lo, hi) = move_range(ds, climb, descent);
        let moderate = self.a + self.c * lo.max(self.slope_factor);
        let steep = self.a + self.d * lo.min(self.slope_factor);
        ds * max_of(&[
            self.per_metre(hi),
            self.per_metre(lo),
            self.a,
            moderate,
            steep,
        ])
    }
}
