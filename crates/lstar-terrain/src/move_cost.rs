//! The cost-function contract: what one move costs, from its geometry alone.
//!
//! A [`MoveCost`] turns a move's planar length `ds` and signed height change `dh` into a cost
//! (a time, an energy or an abstract cost, see [`CostUnit`]). The terrain space applies the
//! slope limit, obstacles and per-cell terms (roughness, friction) around it, and takes the
//! heuristic and the bounds the searches need from the function itself, so that L\* stays exact
//! with any function. The contract is on [`MoveCost`].

use core::fmt;

use crate::cost::SlopeLimit;
use crate::error::TerrainError;

/// The unit of a cost.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum CostUnit {
    /// An abstract cost (the founding paper's model, distances).
    Cost,
    /// A time in seconds.
    Seconds,
    /// An energy in joules.
    Joules,
    /// An energy in kilojoules.
    Kilojoules,
}

impl CostUnit {
    /// The short name written into the JSON and `GeoJSON` outputs: `cost`, `s`, `J` or `kJ`.
    #[must_use]
    pub fn symbol(self) -> &'static str {
        match self {
            Self::Cost => "cost",
            Self::Seconds => "s",
            Self::Joules => "J",
            Self::Kilojoules => "kJ",
        }
    }
}

impl fmt::Display for CostUnit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.symbol())
    }
}

/// A move cost function.
///
/// # The contract
/// For every move the slope limit allows (`−max_down·ds ≤ dh ≤ max_up·ds`) and
/// [`allows`](MoveCost::allows) accepts:
/// 1. `cost(ds, dh)` is finite and `> 0`;
/// 2. it is **positively homogeneous**: `cost(λ·ds, λ·dh) = λ·cost(ds, dh)` for `λ > 0` (a time
///    `ds / speed(dh/ds)`, an energy per metre times `ds`, and every linear model are);
/// 3. `lower_bound(ds, dh, limit) ≤ cost(ds, dh)`, and `lower_bound` is non-decreasing in its
///    planar argument and subadditive (`lb(p₁ + p₂, z₁ + z₂) ≤ lb(p₁, z₁) + lb(p₂, z₂)`), which
///    makes the heuristic `lower_bound(planar distance to the goal, height to the goal)`
///    consistent;
/// 4. `min_cost_per_metre(limit) ≤ cost(1, s)` for every allowed slope `s`;
/// 5. `max_cost(ds, climb, descent) ≥ cost(ds, dh)` for every `dh` in `[−descent, climb]`.
///
/// The property tests of each function check 3–5 on random moves.
///
/// `ds` is the planar length of the move in metres (or the raster's units), `dh` its height
/// change after the vertical scale, positive uphill. The search calls
/// [`cost`](MoveCost::cost) in its hot loop, monomorphised: implementations should be
/// `#[inline]` and free of allocation.
///
/// # Example
/// A function is one `impl`; [`TerrainSpace::with_cost`](crate::TerrainSpace::with_cost) runs
/// the searches on it.
/// ```
/// use std::borrow::Cow;
/// use lstar_terrain::{
///     CostModel, CostUnit, MoveCost, Neighbourhood, Raster, SlopeLimit, TerrainOptions,
///     TerrainSpace,
/// };
///
/// /// Two seconds per metre, plus six per metre climbed.
/// #[derive(Clone, Debug)]
/// struct Climb;
///
/// impl MoveCost for Climb {
///     fn cost(&self, ds: f64, dh: f64) -> f64 { 2.0 * ds + 6.0 * dh.max(0.0) }
///     fn unit(&self) -> CostUnit { CostUnit::Seconds }
///     fn min_cost_per_metre(&self, _limit: SlopeLimit) -> f64 { 2.0 }
///     fn max_cost(&self, ds: f64, climb: f64, _descent: f64) -> f64 { 2.0 * ds + 6.0 * climb }
/// }
///
/// let dem = Raster::new(3, 1, vec![0.0f32, 0.5, 0.25]).unwrap();
/// let model = CostModel::slope_rule(); // the slope limit, units and vertical scale
/// let options = TerrainOptions::default();
/// let space =
///     TerrainSpace::with_cost(Cow::Borrowed(&dem), Neighbourhood::Four, model, Climb, &options)
///         .unwrap();
/// assert_eq!(space.move_cost(0, 1), Some(2.0 + 3.0));
/// assert_eq!(space.move_cost(1, 2), Some(2.0)); // descending costs its length only
/// ```
pub trait MoveCost: Clone + fmt::Debug + Send + Sync {
    /// The cost of an allowed move.
    fn cost(&self, ds: f64, dh: f64) -> f64;

    /// Whether the function itself forbids the move (a table's cut slopes, say), on top of the
    /// terrain's slope limit. Default: every move is allowed.
    #[inline]
    fn allows(&self, ds: f64, dh: f64) -> bool {
        let _ = (ds, dh);
        true
    }

    /// The unit of [`cost`](MoveCost::cost).
    fn unit(&self) -> CostUnit;

    /// The least cost per planar metre over the slopes `s` with `−limit.max_down ≤ s ≤
    /// limit.max_up` (limits may be `+∞`): `min_s cost(1, s)`.
    fn min_cost_per_metre(&self, limit: SlopeLimit) -> f64;

    /// A consistent lower bound of the cost of any route covering `planar` metres of planar
    /// distance and a height change `dz`. Default: `planar · min_cost_per_metre(limit)`.
    ///
    /// The terrain calls it once per generated node, with `dz` NaN when the start or the goal
    /// is a nodata cell (return a finite bound then: `f64::max` ignores NaN).
    #[inline]
    fn lower_bound(&self, planar: f64, dz: f64, limit: SlopeLimit) -> f64 {
        let _ = dz;
        planar * self.min_cost_per_metre(limit)
    }

    /// Whether [`lower_bound`](MoveCost::lower_bound) depends on `dz`. When it does not (the
    /// default), the terrain computes `min_cost_per_metre` once, folds it into its planar
    /// distance and never calls `lower_bound`, so the heuristic reads no height. Override it to
    /// `true` together with `lower_bound`; leaving it `false` keeps the search exact (the
    /// default bound is always valid), only less informed.
    #[inline]
    fn lower_bound_uses_dz(&self) -> bool {
        false
    }

    /// `Some((up, down))` when [`cost`](MoveCost::cost) is, to the bit, `ds + up·dh` for
    /// `dh ≥ 0` and `ds + down·(−dh)` for `dh < 0` (the founding paper's planar model): the
    /// terrain's grid search then prices a move with one multiply by a weight chosen by the
    /// sign of `dh`, without calling `cost`. Default: `None` (the search calls `cost`).
    ///
    /// When [`lower_bound_uses_dz`](MoveCost::lower_bound_uses_dz) is true as well,
    /// [`lower_bound`](MoveCost::lower_bound) must be, to the bit and for every `dz` but NaN,
    /// `planar + up·dz` for `dz ≥ 0` and `planar + down·(−dz)` for `dz < 0`: the grid search
    /// computes that linear bound in place of calling `lower_bound` (it still calls it when
    /// `dz` may be NaN, for a nodata start or goal).
    #[inline]
    fn linear_weights(&self) -> Option<(f64, f64)> {
        None
    }

    /// An upper bound of the cost of a move of planar length `ds` with a height change in
    /// `[−descent, climb]` (both `≥ 0`, finite). Used to size L\*'s bucket ring.
    fn max_cost(&self, ds: f64, climb: f64, descent: f64) -> f64;

    /// Checks the function's own parameters; the terrain space calls it before it prices a
    /// move. Default: nothing to check (a function whose constructor refuses bad values).
    ///
    /// # Errors
    /// [`TerrainError::InvalidParameter`] naming the first bad parameter.
    fn validate(&self) -> Result<(), TerrainError> {
        Ok(())
    }
}
