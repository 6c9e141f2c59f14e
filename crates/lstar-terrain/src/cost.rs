//! Cost models: what a move costs, which moves are forbidden, and the bounds the searches need.

use std::sync::Arc;

use crate::error::TerrainError;
use crate::move_cost::{CostUnit, MoveCost};
use crate::raster::Raster;

/// How the planar length `ds` of a move is measured.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum DsUnits {
    /// Metres from the cell size (geographic rasters converted by latitude, see
    /// [`Raster::metric_cell_size`]). On an ungeoreferenced raster with 1-unit cells this gives
    /// the Moving AI lengths 1 and √2.
    #[default]
    Metric,
    /// The founding paper's units, whatever the cell size: 10 for an orthogonal move, 14 for a
    /// diagonal one (10·√2 rounded down) and 22 for a knight move (10·√5 rounded down).
    Paper,
}

impl DsUnits {
    /// Paper units: an orthogonal move.
    pub const PAPER_ORTHOGONAL: f64 = 10.0;
    /// Paper units: a diagonal move.
    pub const PAPER_DIAGONAL: f64 = 14.0;
    /// Paper units: a knight move.
    pub const PAPER_KNIGHT: f64 = 22.0;
}

/// The slope rule: a move is forbidden if `dh/ds > max_up` or `−dh/ds > max_down`.
///
/// The test is made as `dh > max_up·ds` (no division), so a limit of `+∞` disables one side.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SlopeLimit {
    /// Largest climb per unit of planar length (a gradient, not an angle: 0.85 ≈ 40.4°).
    pub max_up: f64,
    /// Largest descent per unit of planar length.
    pub max_down: f64,
}

impl SlopeLimit {
    /// The founding paper's limit, 0.85.
    pub const PAPER: f64 = 0.85;

    /// The same limit up and down.
    #[must_use]
    pub fn symmetric(max: f64) -> Self {
        Self {
            max_up: max,
            max_down: max,
        }
    }
}

impl Default for SlopeLimit {
    /// 0.85 both ways.
    fn default() -> Self {
        Self::symmetric(Self::PAPER)
    }
}

/// Which length a move is charged.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Length {
    /// The planar length `ds`.
    #[default]
    Planar,
    /// The 3-D surface length `sqrt(ds² + dh²)`.
    Surface,
}

/// Where the roughness of a cell comes from.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum RoughnessSource {
    /// Local relief: `vertical_scale·(max − min)` of the finite heights in the 3×3 window
    /// centred on the cell (clipped at the raster edge), in height units.
    #[default]
    Relief,
    /// A raster the user supplies, aligned with the elevation raster. Values must be `≥ 0`;
    /// a non-finite value makes the cell an obstacle.
    Raster(Arc<Raster<f32>>),
}

/// The founding paper's named extension: a cost multiplier `1 + k·roughness(to)` on every move,
/// and an optional hard limit above which a cell is an obstacle.
#[derive(Clone, Debug, PartialEq)]
pub struct Roughness {
    /// Multiplier slope `k ≥ 0`, per unit of roughness.
    pub k: f64,
    /// Where roughness comes from.
    pub source: RoughnessSource,
    /// Cells with roughness above this are obstacles.
    pub limit: Option<f64>,
}

impl Roughness {
    /// Local-relief roughness with multiplier `k` and no limit.
    #[must_use]
    pub fn relief(k: f64) -> Self {
        Self {
            k,
            source: RoughnessSource::Relief,
            limit: None,
        }
    }

    /// Roughness from a user raster with multiplier `k` and no limit.
    #[must_use]
    pub fn from_raster(k: f64, raster: Arc<Raster<f32>>) -> Self {
        Self {
            k,
            source: RoughnessSource::Raster(raster),
            limit: None,
        }
    }

    /// The same, with cells rougher than `limit` made obstacles.
    #[must_use]
    pub fn with_limit(self, limit: f64) -> Self {
        Self {
            limit: Some(limit),
            ..self
        }
    }
}

/// A cost model: a value that says what a move costs, or that it is forbidden.
///
/// For a move of planar length `ds` (see [`DsUnits`]) between heights `z_from` and `z_to`, with
/// `dh = vertical_scale·(z_to − z_from)`:
///
/// 1. **Slope rule** (if [`slope`](Self::slope) is set): the move is forbidden if
///    `dh > max_up·ds` or `−dh > max_down·ds`.
/// 2. **Cost**: `m·(L + up_weight·max(dh, 0) + down_weight·max(−dh, 0))`, where `L` is `ds`
///    ([`Length::Planar`]) or `sqrt(ds² + dh²)` ([`Length::Surface`]), and
///    `m = 1 + k·roughness(to)` with a [`Roughness`] term, else 1.
///
/// Since weights are `≥ 0`, `L ≥ ds` and `m ≥ 1`, **every accepted move costs at least `ds`,
/// plus `up_weight` times its climb plus `down_weight` times its descent**. The heuristic of
/// [`crate::TerrainSpace`] is the grid distance in planar lengths (octile for 8 neighbours,
/// Manhattan for 4, Euclidean for 16) plus `up_weight·max(dz, 0) + down_weight·max(−dz, 0)` for
/// the height difference `dz` to the goal. Both parts obey the triangle inequality over moves, so
/// the heuristic is consistent, and `dg_min` is the shortest planar move times the smallest `m`.
///
/// | constructor | units | slope rule | up / down weight | length | formula |
/// |---|---|---|---|---|---|
/// | [`distance`](Self::distance) | metric | none | 0 / 0 | planar | `ds` (Moving AI: 1 and √2) |
/// | [`slope_rule`](Self::slope_rule) | metric | 0.85 / 0.85 | 1 / 0 | planar | `ds + max(dh, 0)` |
/// | [`paper`](Self::paper) | 10 / 14 | 0.85 / 0.85 | 1 / 0 | planar | `ds + max(dh, 0)` |
/// | [`surface`](Self::surface) | metric | 0.85 / 0.85 | 0 / 0 | surface | `sqrt(ds² + dh²)` |
///
/// **Default weights.** `up_weight = 1`: a metre of climb costs as much as a metre of planar
/// travel, so climbing is never free and a flat detour wins over a climb of the same extra
/// length. Hikers' rules of thumb charge more (Naismith's rule is about 8); set it with
/// [`with_up_weight`](Self::with_up_weight). `down_weight = 0`: descending within the limit
/// costs only its length.
///
/// In the founding paper's units, heights act as cell weights: a move costs 10 or 14 plus the
/// height gained, and the heuristic is `10·max(dc, dr) + 4·min(dc, dr)` (consistent because
/// 14 ≤ 10 + 4 and each move costs at least its 10/14) plus the height still to gain.
///
/// # Example
/// ```
/// use lstar_terrain::{CostModel, Length};
///
/// let model = CostModel::slope_rule().with_up_weight(2.0).unwrap();
/// assert_eq!(model.move_cost(10.0, 4.0, 0.0), Some(18.0)); // 10 + 2·4
/// assert_eq!(model.move_cost(10.0, -4.0, 0.0), Some(10.0)); // descending is free
/// assert_eq!(model.move_cost(10.0, 9.0, 0.0), None); // 0.9 > 0.85
///
/// let surface = CostModel::surface();
/// assert_eq!(surface.length, Length::Surface);
/// assert_eq!(surface.move_cost(3.0, 2.0, 0.0), Some(13f64.sqrt()));
///
/// assert!(CostModel::slope_rule().with_down_weight(-1.0).is_err());
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct CostModel {
    /// How planar lengths are measured.
    pub ds: DsUnits,
    /// The slope rule, if any.
    pub slope: Option<SlopeLimit>,
    /// Cost per unit of climb (`≥ 0`).
    pub up_weight: f64,
    /// Cost per unit of descent (`≥ 0`).
    pub down_weight: f64,
    /// Factor applied to height differences (`> 0`), e.g. to convert feet to metres.
    pub vertical_scale: f64,
    /// Planar or surface length.
    pub length: Length,
    /// The roughness term, if any.
    pub roughness: Option<Roughness>,
}

impl Default for CostModel {
    /// [`CostModel::slope_rule`].
    fn default() -> Self {
        Self::slope_rule()
    }
}

fn check(
    field: &'static str,
    value: f64,
    ok: bool,
    expected: &'static str,
) -> Result<(), TerrainError> {
    if ok {
        Ok(())
    } else {
        Err(TerrainError::InvalidParameter {
            field,
            value,
            expected,
        })
    }
}

impl CostModel {
    /// Distance only: every move costs its planar length, no slope rule. On a 1-unit raster,
    /// the Moving AI octile lengths (1 and √2).
    #[must_use]
    pub fn distance() -> Self {
        Self {
            ds: DsUnits::Metric,
            slope: None,
            up_weight: 0.0,
            down_weight: 0.0,
            vertical_scale: 1.0,
            length: Length::Planar,
            roughness: None,
        }
    }

    /// The slope rule with defaults: limits 0.85 up and down, cost `ds + 1·max(dh, 0)`, metric.
    #[must_use]
    pub fn slope_rule() -> Self {
        Self {
            slope: Some(SlopeLimit::default()),
            up_weight: 1.0,
            ..Self::distance()
        }
    }

    /// The founding paper's model: [`CostModel::slope_rule`] in paper units (10 / 14).
    #[must_use]
    pub fn paper() -> Self {
        Self {
            ds: DsUnits::Paper,
            ..Self::slope_rule()
        }
    }

    /// Surface length under the slope rule: cost `sqrt(ds² + dh²)`, no extra weight on climbs.
    #[must_use]
    pub fn surface() -> Self {
        Self {
            length: Length::Surface,
            slope: Some(SlopeLimit::default()),
            ..Self::distance()
        }
    }

    /// With another length unit.
    #[must_use]
    pub fn with_units(self, ds: DsUnits) -> Self {
        Self { ds, ..self }
    }

    /// With another length.
    #[must_use]
    pub fn with_length(self, length: Length) -> Self {
        Self { length, ..self }
    }

    /// With the slope rule `max_up` / `max_down`.
    ///
    /// # Errors
    /// [`TerrainError::InvalidParameter`] if a limit is NaN or negative.
    pub fn with_slope_limit(self, max_up: f64, max_down: f64) -> Result<Self, TerrainError> {
        let model = Self {
            slope: Some(SlopeLimit { max_up, max_down }),
            ..self
        };
        model.validate()?;
        Ok(model)
    }

    /// Without the slope rule.
    #[must_use]
    pub fn without_slope_limit(self) -> Self {
        Self {
            slope: None,
            ..self
        }
    }

    /// With another climb weight.
    ///
    /// # Errors
    /// [`TerrainError::InvalidParameter`] unless finite and `≥ 0`.
    pub fn with_up_weight(self, up_weight: f64) -> Result<Self, TerrainError> {
        let model = Self { up_weight, ..self };
        model.validate()?;
        Ok(model)
    }

    /// With another descent weight.
    ///
    /// # Errors
    /// [`TerrainError::InvalidParameter`] unless finite and `≥ 0`.
    pub fn with_down_weight(self, down_weight: f64) -> Result<Self, TerrainError> {
        let model = Self {
            down_weight,
            ..self
        };
        model.validate()?;
        Ok(model)
    }

    /// With another vertical scale.
    ///
    /// # Errors
    /// [`TerrainError::InvalidParameter`] unless finite and `> 0`.
    pub fn with_vertical_scale(self, vertical_scale: f64) -> Result<Self, TerrainError> {
        let model = Self {
            vertical_scale,
            ..self
        };
        model.validate()?;
        Ok(model)
    }

    /// With a roughness term.
    ///
    /// # Errors
    /// [`TerrainError::InvalidParameter`] if `k` is not finite and `≥ 0`, or the limit is NaN or
    /// negative.
    pub fn with_roughness(self, roughness: Roughness) -> Result<Self, TerrainError> {
        let model = Self {
            roughness: Some(roughness),
            ..self
        };
        model.validate()?;
        Ok(model)
    }

    /// Checks every parameter.
    ///
    /// # Errors
    /// [`TerrainError::InvalidParameter`] naming the first bad field: weights must be finite and
    /// `≥ 0`; the vertical scale finite and `> 0`; slope limits `≥ 0` (`+∞` allowed, NaN not);
    /// roughness `k` finite and `≥ 0`, its limit `≥ 0` and not NaN.
    pub fn validate(&self) -> Result<(), TerrainError> {
        self.slope_cost().validate()?;
        self.validate_terrain()
    }

    /// [`validate`](Self::validate) without the weights, which only [`SlopeCost`] reads: the
    /// fields a terrain space reads whatever its cost function.
    pub(crate) fn validate_terrain(&self) -> Result<(), TerrainError> {
        check(
            "vertical_scale",
            self.vertical_scale,
            self.vertical_scale.is_finite() && self.vertical_scale > 0.0,
            "a finite number > 0",
        )?;
        if let Some(s) = self.slope {
            let e = "a number >= 0 (+inf for no limit)";
            check("max_up", s.max_up, s.max_up >= 0.0, e)?;
            check("max_down", s.max_down, s.max_down >= 0.0, e)?;
        }
        if let Some(r) = &self.roughness {
            check(
                "roughness.k",
                r.k,
                r.k.is_finite() && r.k >= 0.0,
                "a finite number >= 0",
            )?;
            if let Some(l) = r.limit {
                check("roughness.limit", l, l >= 0.0, "a number >= 0")?;
            }
        }
        Ok(())
    }

    /// Whether the slope rule accepts a move of planar length `ds` and height change `dh`
    /// (already scaled). A NaN `dh` is never accepted.
    #[inline]
    #[must_use]
    pub fn accepts(&self, ds: f64, dh: f64) -> bool {
        match self.slope {
            Some(s) => dh <= s.max_up * ds && -dh <= s.max_down * ds,
            None => !dh.is_nan(),
        }
    }

    /// The cost of a move of planar length `ds` and scaled height change `dh` into a cell of
    /// roughness `rough_to` (ignored without a roughness term), or `None` if the slope rule or
    /// the roughness limit forbids it.
    #[inline]
    #[must_use]
    pub fn move_cost(&self, ds: f64, dh: f64, rough_to: f64) -> Option<f64> {
        if !self.accepts(ds, dh) {
            return None;
        }
        let base = self.slope_cost().cost(ds, dh);
        match &self.roughness {
            None => Some(base),
            Some(r) => {
                if !rough_to.is_finite() || r.limit.is_some_and(|l| rough_to > l) {
                    return None;
                }
                Some(base * (1.0 + r.k * rough_to))
            }
        }
    }

    /// The slope rule as a [`SlopeLimit`], with `+∞` both ways when there is none.
    #[must_use]
    pub fn limit(&self) -> SlopeLimit {
        self.slope
            .unwrap_or_else(|| SlopeLimit::symmetric(f64::INFINITY))
    }

    /// The move cost function of this model: its weights and length as a [`SlopeCost`].
    #[must_use]
    pub fn slope_cost(&self) -> SlopeCost {
        SlopeCost {
            up_weight: self.up_weight,
            down_weight: self.down_weight,
            length: self.length,
        }
    }
}

/// The founding paper's cost function, the default [`MoveCost`]:
/// `L + up_weight·max(dh, 0) + down_weight·max(−dh, 0)`, with `L` the planar length `ds` or the
/// surface length `sqrt(ds² + dh²)`, in abstract [`CostUnit::Cost`] units.
///
/// Every move costs at least `ds`, so [`min_cost_per_metre`](MoveCost::min_cost_per_metre) is 1
/// and the lower bound adds the climb (or descent) still to come to the planar distance.
///
/// ```
/// use lstar_terrain::{Length, MoveCost, SlopeCost, SlopeLimit};
///
/// let f = SlopeCost { up_weight: 2.0, down_weight: 0.5, length: Length::Planar };
/// assert_eq!(f.cost(10.0, 4.0), 18.0); // 10 + 2·4
/// assert_eq!(f.cost(10.0, -4.0), 12.0); // 10 + 0.5·4
/// assert_eq!(f.lower_bound(30.0, 5.0, SlopeLimit::default()), 40.0);
/// assert!(f.max_cost(10.0, 8.5, 8.5) >= f.cost(10.0, 8.5));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SlopeCost {
    /// Cost per unit of climb (`≥ 0`).
    pub up_weight: f64,
    /// Cost per unit of descent (`≥ 0`).
    pub down_weight: f64,
    /// Planar or surface length.
    pub length: Length,
}

impl Default for SlopeCost {
    /// The weights and length of [`CostModel::slope_rule`]: `ds + max(dh, 0)`.
    fn default() -> Self {
        CostModel::slope_rule().slope_cost()
    }
}

impl MoveCost for SlopeCost {
    #[allow(clippy::inline_always)] // the hot loop of every search
    #[inline(always)]
    fn cost(&self, ds: f64, dh: f64) -> f64 {
        match self.length {
            Length::Planar => base_cost::<false>(ds, dh, self.up_weight, self.down_weight),
            Length::Surface => base_cost::<true>(ds, dh, self.up_weight, self.down_weight),
        }
    }

    fn unit(&self) -> CostUnit {
        CostUnit::Cost
    }

    /// 1: a level move costs its length, and no move costs less.
    fn min_cost_per_metre(&self, _limit: SlopeLimit) -> f64 {
        1.0
    }

    /// `planar + up_weight·max(dz, 0) + down_weight·max(−dz, 0)`; a NaN `dz` adds nothing.
    #[inline]
    fn lower_bound(&self, planar: f64, dz: f64, _limit: SlopeLimit) -> f64 {
        // f64::max ignores NaN.
        planar + self.up_weight * dz.max(0.0) + self.down_weight * (-dz).max(0.0)
    }

    fn lower_bound_uses_dz(&self) -> bool {
        self.up_weight > 0.0 || self.down_weight > 0.0
    }

    /// The weights, for the planar length (a surface length is not linear).
    fn linear_weights(&self) -> Option<(f64, f64)> {
        (self.length == Length::Planar).then_some((self.up_weight, self.down_weight))
    }

    fn max_cost(&self, ds: f64, climb: f64, descent: f64) -> f64 {
        let len = match self.length {
            Length::Planar => ds,
            Length::Surface => {
                let dh = climb.max(descent);
                (ds * ds + dh * dh).sqrt()
            }
        };
        len + (self.up_weight * climb).max(self.down_weight * descent)
    }

    /// Weights finite and `≥ 0`.
    fn validate(&self) -> Result<(), TerrainError> {
        let w = "a finite number >= 0";
        let weight_ok = |v: f64| v.is_finite() && v >= 0.0;
        check("up_weight", self.up_weight, weight_ok(self.up_weight), w)?;
        check(
            "down_weight",
            self.down_weight,
            weight_ok(self.down_weight),
            w,
        )
    }
}

/// The cost before the roughness multiplier: `L + up·max(dh,0) + down·max(−dh,0)`, what
/// [`SlopeCost::cost`] computes.
#[allow(clippy::inline_always)] // the hot loop of every search
#[inline(always)]
fn base_cost<const SURFACE: bool>(ds: f64, dh: f64, up: f64, down: f64) -> f64 {
    let len = if SURFACE {
        (ds * ds + dh * dh).sqrt()
    } else {
        ds
    };
    len + if dh >= 0.0 { up * dh } else { down * -dh }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_bad_parameters() {
        let m = CostModel::slope_rule();
        for (res, field) in [
            (m.clone().with_up_weight(-1.0), "up_weight"),
            (m.clone().with_up_weight(f64::INFINITY), "up_weight"),
            (m.clone().with_down_weight(f64::NAN), "down_weight"),
            (m.clone().with_vertical_scale(0.0), "vertical_scale"),
            (m.clone().with_vertical_scale(f64::NAN), "vertical_scale"),
            (m.clone().with_vertical_scale(-2.0), "vertical_scale"),
            (m.clone().with_slope_limit(f64::NAN, 0.5), "max_up"),
            (m.clone().with_slope_limit(0.5, -0.1), "max_down"),
            (
                m.clone().with_roughness(Roughness::relief(-1.0)),
                "roughness.k",
            ),
            (
                m.clone()
                    .with_roughness(Roughness::relief(1.0).with_limit(f64::NAN)),
                "roughness.limit",
            ),
        ] {
            match res {
                Err(TerrainError::InvalidParameter { field: f, .. }) => assert_eq!(f, field),
                other => panic!("{field}: {other:?}"),
            }
        }
        assert!(m.with_slope_limit(f64::INFINITY, 0.0).is_ok());
    }

    #[test]
    fn slope_rule_boundaries() {
        let m = CostModel::slope_rule().with_slope_limit(0.5, 0.25).unwrap();
        assert_eq!(m.move_cost(10.0, 5.0, 0.0), Some(15.0));
        assert_eq!(m.move_cost(10.0, 5.000_001, 0.0), None);
        assert_eq!(m.move_cost(10.0, -2.5, 0.0), Some(10.0));
        assert_eq!(m.move_cost(10.0, -2.6, 0.0), None);
        assert_eq!(m.move_cost(10.0, f64::NAN, 0.0), None);
        assert_eq!(CostModel::distance().move_cost(1.0, 1e9, 0.0), Some(1.0));
        assert_eq!(CostModel::distance().move_cost(1.0, f64::NAN, 0.0), None);
    }

    #[test]
    fn roughness_multiplies_and_limits() {
        let m = CostModel::distance()
            .with_roughness(Roughness::relief(0.5).with_limit(4.0))
            .unwrap();
        assert_eq!(m.move_cost(2.0, 0.0, 2.0), Some(4.0));
        assert_eq!(m.move_cost(2.0, 0.0, 4.0), Some(6.0));
        assert_eq!(m.move_cost(2.0, 0.0, 4.5), None);
        assert_eq!(m.move_cost(2.0, 0.0, f64::NAN), None);
    }

    /// What the grid search computes from `linear_weights` (`(−down)·dh` is `down·(−dh)` to
    /// the bit: a product's magnitude does not depend on the signs).
    #[test]
    fn linear_weights_give_the_same_bits() {
        let mut rng = lstar_core::rng::SplitMix64::new(7);
        for _ in 0..10_000 {
            let f = SlopeCost {
                up_weight: rng.next_f64() * 4.0,
                down_weight: if rng.next_f64() < 0.2 {
                    0.0
                } else {
                    rng.next_f64() * 2.0
                },
                length: Length::Planar,
            };
            let (up, down) = f.linear_weights().expect("planar");
            let ds = 0.1 + rng.next_f64() * 30.0;
            let dh = match rng.next_f64() {
                x if x < 0.05 => 0.0,
                x if x < 0.1 => -0.0,
                _ => (rng.next_f64() - 0.5) * 40.0,
            };
            let weights = [-down, up];
            let linear = ds + weights[usize::from(dh >= 0.0)] * dh;
            assert_eq!(
                linear.to_bits(),
                f.cost(ds, dh).to_bits(),
                "{f:?} {ds} {dh}"
            );
        }
        let surface = SlopeCost {
            length: Length::Surface,
            ..SlopeCost::default()
        };
        assert_eq!(surface.linear_weights(), None);
    }

    /// A value for the linear bound's test: zero, the extremes of `f64` and ordinary values.
    fn magnitude() -> impl proptest::strategy::Strategy<Value = f64> {
        use proptest::prelude::*;
        prop_oneof![
            Just(0.0),
            Just(f64::MIN_POSITIVE),
            Just(5e-324),
            Just(f64::MAX),
            1e-300..1e-280f64,
            1e280..1e300f64,
            0.0..100.0f64,
            0.0..1e6f64,
        ]
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(4000))]

        /// `lower_bound` is the linear form the grid search uses in its place
        /// (`MoveCost::linear_weights`), to the bit, for every `dz` but NaN.
        #[test]
        fn lower_bound_is_the_linear_bound(
            up in magnitude(),
            down in magnitude(),
            planar in magnitude(),
            size in magnitude(),
            negative in proptest::bool::ANY,
            infinite in proptest::bool::weighted(0.02),
        ) {
            let f = SlopeCost { up_weight: up, down_weight: down, length: Length::Planar };
            let size = if infinite { f64::INFINITY } else { size };
            let dz = if negative { -size } else { size };
            let (up, down) = f.linear_weights().expect("planar");
            let linear = planar + [-down, up][usize::from(dz >= 0.0)] * dz;
            let bound = f.lower_bound(planar, dz, SlopeLimit::default());
            proptest::prop_assert_eq!(linear.to_bits(), bound.to_bits(), "{:?} {} {}", f, planar, dz);
        }
    }

    #[test]
    fn max_cost_bounds_move_cost() {
        let m = CostModel::slope_rule()
            .with_length(Length::Surface)
            .with_down_weight(0.5)
            .unwrap();
        let bound = m.slope_cost().max_cost(10.0, 8.5, 8.5);
        for dh in [-8.5, -3.0, 0.0, 4.0, 8.5] {
            assert!(m.move_cost(10.0, dh, 0.0).unwrap() <= bound);
        }
        assert!(m.move_cost(10.0, 8.5, 0.0).unwrap() >= bound - 1e-12);
    }
}
