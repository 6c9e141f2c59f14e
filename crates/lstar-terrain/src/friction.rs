//! Friction: a per-cell raster (land cover, say) that scales or adds to every move's cost.

use crate::error::TerrainError;
use crate::raster::Raster;

/// How friction enters a move's cost.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FrictionMode {
    /// The move's cost times the mean friction of the two cells it joins. Friction must be
    /// `> 0` (a zero would make free moves, which no exact search can bound).
    Multiply,
    /// GRASS r.walk's additive term: `+ λ·F·ΔS`, with `F` the mean friction of the two cells
    /// and `ΔS` the planar length of the move. Friction must be `≥ 0`; `λ` finite and `≥ 0`
    /// (r.walk's default is 1).
    Rwalk {
        /// The weight `λ` of friction against walking time.
        lambda: f64,
    },
}

/// A friction raster and how it applies, for [`TerrainOptions::friction`](crate::TerrainOptions).
///
/// Every move (orthogonal, diagonal or knight) uses the mean of its two end cells. r.walk
/// averages the two cells for orthogonal and diagonal moves and four cells for knight moves;
/// lstar uses the two end cells throughout, so that a move's cost depends on its ends only.
/// NaN cells are obstacles.
///
/// ```
/// use lstar_terrain::{Friction, FrictionMode, Raster};
///
/// let f = Friction::new(Raster::new(2, 1, vec![1.0f32, 3.0]).unwrap(), FrictionMode::Multiply).unwrap();
/// assert_eq!(f.mode(), FrictionMode::Multiply);
/// assert_eq!(f.range(), Some((1.0, 3.0)));
/// let bad = Raster::new(2, 1, vec![1.0f32, -1.0]).unwrap();
/// assert!(Friction::new(bad, FrictionMode::Multiply).is_err());
/// ```
#[derive(Clone, Debug)]
pub struct Friction {
    raster: Raster<f32>,
    mode: FrictionMode,
}

impl Friction {
    /// A friction term after checking its values and parameter.
    ///
    /// # Errors
    /// [`TerrainError::BadCell`] for the first negative (or, with [`FrictionMode::Multiply`],
    /// zero) or infinite cell in row-major order; [`TerrainError::InvalidParameter`] for a
    /// negative or non-finite `λ`.
    pub fn new(raster: Raster<f32>, mode: FrictionMode) -> Result<Self, TerrainError> {
        let (ok, expected): (fn(f32) -> bool, _) = match mode {
            FrictionMode::Multiply => (
                |v| v > 0.0 && v.is_finite(),
                "a finite value > 0 (NaN marks an obstacle)",
            ),
            FrictionMode::Rwalk { lambda } => {
                if !(lambda.is_finite() && lambda >= 0.0) {
                    return Err(TerrainError::InvalidParameter {
                        field: "friction lambda",
                        value: lambda,
                        expected: "a finite value >= 0",
                    });
                }
                (
                    |v| v >= 0.0 && v.is_finite(),
                    "a finite value >= 0 (NaN marks an obstacle)",
                )
            }
        };
        if let Some(i) = raster.data().iter().position(|&v| !v.is_nan() && !ok(v)) {
            let (col, row) = raster.cell_of(i);
            return Err(TerrainError::BadCell {
                what: "friction raster",
                col,
                row,
                value: f64::from(raster.data()[i]),
                expected,
            });
        }
        Ok(Self { raster, mode })
    }

    /// The mode.
    #[must_use]
    pub fn mode(&self) -> FrictionMode {
        self.mode
    }

    /// The raster.
    #[must_use]
    pub fn raster(&self) -> &Raster<f32> {
        &self.raster
    }

    /// The smallest and largest friction over the non-NaN cells, `None` if all are NaN.
    #[must_use]
    pub fn range(&self) -> Option<(f64, f64)> {
        let (lo, hi) = self
            .raster
            .data()
            .iter()
            .filter(|v| !v.is_nan())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                (lo.min(f64::from(v)), hi.max(f64::from(v)))
            });
        (lo <= hi).then_some((lo, hi))
    }

    /// The per-cell values and the applied form, for the space.
    pub(crate) fn term(&self) -> FrictionTerm {
        let (lambda, multiply) = match self.mode {
            FrictionMode::Multiply => (1.0, true),
            FrictionMode::Rwalk { lambda } => (lambda, false),
        };
        FrictionTerm {
            values: self.raster.data().to_vec(),
            multiply,
            lambda,
        }
    }
}

/// Friction as the search space applies it (empty `values` without friction).
#[derive(Clone, Debug, Default)]
pub(crate) struct FrictionTerm {
    pub(crate) values: Vec<f32>,
    multiply: bool,
    lambda: f64,
}

impl FrictionTerm {
    /// Whether there is a friction term.
    #[inline]
    pub(crate) fn is_on(&self) -> bool {
        !self.values.is_empty()
    }

    /// Whether friction multiplies the cost (and so scales the lower bounds).
    pub(crate) fn multiplies(&self) -> bool {
        self.multiply && self.is_on()
    }

    /// Whether `v` may be a cell's friction (NaN: an obstacle); what is expected if not. The
    /// rule of [`Friction::new`].
    pub(crate) fn check(&self, v: f32) -> Result<(), &'static str> {
        let ok = v.is_nan() || (v.is_finite() && if self.multiply { v > 0.0 } else { v >= 0.0 });
        match (ok, self.multiply) {
            (true, _) => Ok(()),
            (false, true) => Err("a finite value > 0 (NaN marks an obstacle)"),
            (false, false) => Err("a finite value >= 0 (NaN marks an obstacle)"),
        }
    }

    /// Whether cell `i` is not an obstacle by friction.
    pub(crate) fn free(&self, i: usize) -> bool {
        self.values.get(i).is_none_or(|v| !v.is_nan())
    }

    /// The factor on every lower bound (heuristic, `dg_min`): the least friction over the free
    /// cells in multiply mode (the mean of two cells is never below it), 1 otherwise (the
    /// additive term is `≥ 0`).
    pub(crate) fn min_factor(&self, free: impl Fn(usize) -> bool) -> f64 {
        if !self.multiply || !self.is_on() {
            return 1.0;
        }
        let m = (0..self.values.len())
            .filter(|&i| free(i))
            .map(|i| f64::from(self.values[i]))
            .fold(f64::INFINITY, f64::min);
        if m.is_finite() {
            m
        } else {
            1.0
        }
    }

    /// An upper bound of the cost of any move of planar length at most `ds_max` that costs at
    /// most `max` without friction.
    pub(crate) fn max_cost(&self, max: f64, ds_max: f64) -> f64 {
        if !self.is_on() {
            return max;
        }
        let hi = self
            .values
            .iter()
            .filter(|v| !v.is_nan())
            .map(|&v| f64::from(v))
            .fold(0.0, f64::max);
        if self.multiply {
            max * hi
        } else {
            max + self.lambda * hi * ds_max
        }
    }

    /// The cost of the move `i → j` of planar length `ds` that costs `cost` without friction.
    #[allow(clippy::inline_always)] // in the search's hot loop
    #[inline(always)]
    pub(crate) fn apply(&self, cost: f64, ds: f64, from: usize, to: usize) -> f64 {
        let mean = 0.5 * (f64::from(self.values[from]) + f64::from(self.values[to]));
        if self.multiply {
            cost * mean
        } else {
            cost + self.lambda * mean * ds
        }
    }
}
