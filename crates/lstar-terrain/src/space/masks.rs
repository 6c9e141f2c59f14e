//! Preparing a [`TerrainSpace`]: the move lengths, the free cells, the allowed-move masks
//! (decided row by row with branch-free, vectorised loops) and the bounds the searches need.

#![allow(clippy::many_single_char_names)] // grid arithmetic: (c, r), (a, b, d), z

use crate::cost::{CostModel, DsUnits, RoughnessSource, SlopeLimit};
use crate::error::TerrainError;
use crate::move_cost::MoveCost;
use crate::neighbourhood::{side_cells, Corners, Neighbourhood, OFFSETS};
use crate::raster::Raster;

use super::{aligned, Heuristic, TerrainOptions};

/// The planar length of each direction from a row: 16 per table row.
pub(super) fn ds_table(
    raster: &Raster<f32>,
    units: DsUnits,
) -> Result<(Vec<f64>, bool), TerrainError> {
    let height = raster.height();
    let uniform = units == DsUnits::Paper || !raster.crs.geographic;
    let rows = if uniform { 1 } else { height };
    let mut table = vec![f64::INFINITY; rows * 16];
    for r in 0..rows {
        if !uniform {
            #[allow(clippy::cast_precision_loss)]
            let lat = raster.row_center_y(r as f64);
            if !(lat > -90.0 && lat < 90.0) {
                return Err(TerrainError::InvalidParameter {
                    field: "latitude of a row centre",
                    value: lat,
                    expected: "strictly between -90 and 90 degrees",
                });
            }
        }
        for (d, &(dc, dr)) in OFFSETS.iter().enumerate() {
            if !uniform {
                #[allow(clippy::cast_possible_wrap, clippy::cast_possible_truncation)]
                let to = r as i64 + i64::from(dr);
                #[allow(clippy::cast_possible_wrap)]
                if to < 0 || to >= height as i64 {
                    continue;
                }
            }
            let ds = match units {
                DsUnits::Paper => match (dc.abs(), dr.abs()) {
                    (1, 0) | (0, 1) => DsUnits::PAPER_ORTHOGONAL,
                    (1, 1) => DsUnits::PAPER_DIAGONAL,
                    _ => DsUnits::PAPER_KNIGHT,
                },
                DsUnits::Metric => {
                    // Cell size at the mid-latitude of the two centres.
                    #[allow(clippy::cast_precision_loss)]
                    let (sx, sy) = raster.metric_cell_size(r as f64 + f64::from(dr) / 2.0);
                    let x = f64::from(dc.abs()) * sx;
                    let y = f64::from(dr.abs()) * sy;
                    if dr == 0 {
                        x
                    } else if dc == 0 {
                        y
                    } else {
                        x.hypot(y)
                    }
                }
            };
            if !(ds.is_finite() && ds > 0.0) {
                return Err(TerrainError::InvalidParameter {
                    field: "cell size",
                    value: ds,
                    expected: "a finite length > 0 (check pixel sizes and latitudes)",
                });
            }
            table[r * 16 + d] = ds;
        }
    }
    Ok((table, uniform))
}

/// Roughness per cell when the model has a roughness term, else empty.
pub(super) fn roughness(model: &CostModel, raster: &Raster<f32>) -> Result<Vec<f32>, TerrainError> {
    Ok(match model.roughness.as_ref().map(|r| &r.source) {
        None => Vec::new(),
        Some(RoughnessSource::Raster(r)) => {
            aligned("roughness raster", (r.width(), r.height()), raster)?;
            if let Some(&bad) = r.data().iter().find(|v| **v < 0.0) {
                return Err(TerrainError::InvalidParameter {
                    field: "roughness raster",
                    value: f64::from(bad),
                    expected: "values >= 0 (NaN marks an obstacle)",
                });
            }
            r.data().to_vec()
        }
        Some(RoughnessSource::Relief) => relief(
            raster.data(),
            raster.width(),
            raster.height(),
            model.vertical_scale,
        ),
    })
}

/// The address offset of each direction on a raster `width` cells wide.
pub(super) fn offsets(width: usize) -> [isize; 16] {
    #[allow(clippy::cast_possible_wrap)]
    let w = width as isize;
    OFFSETS.map(|(dc, dr)| dc as isize + dr as isize * w)
}

/// The free cells and what the bounds need from them.
pub(super) struct FreeCells {
    /// One bit per cell, kept by the space.
    pub(super) bits: Vec<u64>,
    /// One byte per cell (0 or 1), for the vectorised move decisions.
    pub(super) bytes: Vec<u8>,
    /// The lowest and highest free height (`+∞`, `−∞` without a free cell).
    pub(super) zmin: f64,
    pub(super) zmax: f64,
    /// The least and largest roughness multiplier over the free cells (1 without roughness).
    pub(super) m_min: f64,
    pub(super) m_max: f64,
}

impl FreeCells {
    /// A cell is free when its height is finite, no obstacle mark or NaN friction blocks it and
    /// its roughness is finite and within the model's limit. Each rule is one pass over a byte
    /// per cell, so the common case (heights only) is one vectorised loop.
    pub(super) fn of(
        raster: &Raster<f32>,
        options: &TerrainOptions,
        fric: &crate::friction::FrictionTerm,
        rough: &[f32],
        model: &CostModel,
    ) -> Self {
        let z = raster.data();
        let mut bytes: Vec<u8> = z.iter().map(|h| u8::from(h.is_finite())).collect();
        if let Some(mask) = &options.obstacles {
            for (b, &blocked) in bytes.iter_mut().zip(mask.data()) {
                *b &= u8::from(!blocked);
            }
        }
        if fric.is_on() {
            for (i, b) in bytes.iter_mut().enumerate() {
                *b &= u8::from(fric.free(i));
            }
        }
        let (mut m_min, mut m_max) = (f64::INFINITY, 1.0f64);
        if let Some(roughness) = &model.roughness {
            for (b, &r) in bytes.iter_mut().zip(rough) {
                let r = f64::from(r);
                if *b == 0 {
                    continue;
                }
                if r.is_finite() && roughness.limit.is_none_or(|l| r <= l) {
                    let m = 1.0 + roughness.k * r;
                    m_min = m_min.min(m);
                    m_max = m_max.max(m);
                } else {
                    *b = 0;
                }
            }
        }
        if !m_min.is_finite() {
            m_min = 1.0;
        }
        // In f32 (then widened, exactly): the free heights are finite, so min and max are
        // plain comparisons.
        let (lo, hi) = free_range(&bytes, z);
        let bits = bytes
            .chunks(64)
            .map(|chunk| {
                chunk
                    .iter()
                    .enumerate()
                    .fold(0u64, |word, (k, &b)| word | u64::from(b) << k)
            })
            .collect();
        Self {
            bits,
            bytes,
            zmin: f64::from(lo),
            zmax: f64::from(hi),
            m_min,
            m_max,
        }
    }
}

/// The lowest and highest height of the free cells (`+∞`, `−∞` without one), in eight lanes so
/// that the loop is vectorised. Free heights are finite, so min and max are plain comparisons
/// and their order does not matter.
fn free_range(free: &[u8], z: &[f32]) -> (f32, f32) {
    const LANES: usize = 8;
    let (mut lo, mut hi) = ([f32::INFINITY; LANES], [f32::NEG_INFINITY; LANES]);
    let mut add = |k: usize, b: u8, h: f32| {
        let (l, u) = if b != 0 {
            (h, h)
        } else {
            (f32::INFINITY, f32::NEG_INFINITY)
        };
        lo[k] = if l < lo[k] { l } else { lo[k] };
        hi[k] = if u > hi[k] { u } else { hi[k] };
    };
    let (bytes, heights) = (free.chunks_exact(LANES), z.chunks_exact(LANES));
    let tail = bytes.remainder().iter().zip(heights.remainder());
    for (b, h) in bytes.zip(heights) {
        for k in 0..LANES {
            add(k, b[k], h[k]);
        }
    }
    for (&b, &h) in tail {
        add(0, b, h);
    }
    let lo = lo.iter().copied().fold(f32::INFINITY, f32::min);
    let hi = hi.iter().copied().fold(f32::NEG_INFINITY, f32::max);
    (lo, hi)
}

/// What the searches need besides the moves: the heuristic and the edge-cost bounds.
pub(super) struct Bounds {
    pub(super) heuristic: Heuristic,
    pub(super) climb_in_heuristic: bool,
    pub(super) flat_scale: f64,
    pub(super) fric_min: f64,
    pub(super) dg_min: f64,
    pub(super) dg_max: Option<f64>,
}

/// What deciding the moves needs.
pub(super) struct Grid<'g> {
    pub(super) width: usize,
    pub(super) height: usize,
    pub(super) z: &'g [f32],
    /// 1 for a free cell, 0 for an obstacle.
    pub(super) free: &'g [u8],
    pub(super) ds: &'g [f64],
    pub(super) uniform: bool,
    pub(super) offsets: [isize; 16],
}

/// How a diagonal or knight move looks at its side cells, as a constant of [`Stripe::mark`].
const SIDES_IGNORED: u8 = 0;
const SIDES_BOTH: u8 = 1;
const SIDES_EITHER: u8 = 2;

/// The direction of the move back, for the directions that go east or south (`dr > 0`, or
/// `dr = 0` and `dc > 0`): each such direction and its reverse are decided in one pass.
const FORWARD: [(usize, usize); 8] = [
    (0, 2),
    (1, 3),
    (4, 6),
    (5, 7),
    (8, 12),
    (9, 13),
    (10, 14),
    (11, 15),
];

/// A direction's planar length and the slope rule's bounds on `dh` for it: `max_up·ds` and
/// `max_down·ds` (`+∞` without a rule).
#[derive(Clone, Copy)]
struct Bound {
    d: usize,
    ds: f64,
    up: f64,
    down: f64,
}

/// One direction and its reverse over the cells of one row that have a neighbour in that
/// direction: equal-length slices of the sources, the targets and the side cells.
struct Stripe<'s> {
    src_z: &'s [f32],
    dst_z: &'s [f32],
    src_free: &'s [u8],
    dst_free: &'s [u8],
    side_a: &'s [u8],
    side_b: &'s [u8],
    forward: Bound,
    back: Bound,
    vs: f64,
}

impl Stripe<'_> {
    /// Sets the forward bit of `masks[c]` (the sources) and the reverse bit of `back[c]` (for
    /// the targets) where the move is a candidate that the slope rule and `cost` accept. A move
    /// and its reverse share their candidacy (the same two cells and side cells) and, negated,
    /// their `dh`: `vs·(a − b) = −(vs·(b − a))` exactly in floating point. No branch but the
    /// function's own test (none for the default), so the loop is vectorised.
    #[inline(always)]
    #[allow(clippy::inline_always)] // one copy per side rule, each a vectorised loop
    fn mark<C: MoveCost, const SIDES: u8>(
        &self,
        masks: &mut [u16],
        back: &mut [u16],
        model: &CostModel,
        cost: &C,
    ) {
        let n = masks.len();
        let back = &mut back[..n];
        let (src_z, dst_z) = (&self.src_z[..n], &self.dst_z[..n]);
        let (src_free, dst_free) = (&self.src_free[..n], &self.dst_free[..n]);
        let (side_a, side_b) = (&self.side_a[..n], &self.side_b[..n]);
        let (f, b) = (self.forward, self.back);
        for c in 0..n {
            let dh = self.vs * (f64::from(dst_z[c]) - f64::from(src_z[c]));
            let side = match SIDES {
                SIDES_BOTH => side_a[c] & side_b[c],
                SIDES_EITHER => side_a[c] | side_b[c],
                _ => 1,
            };
            let candidate = src_free[c] & dst_free[c] & side;
            // `model.accepts(ds, dh)` with the bounds hoisted: the same comparisons.
            let mut ok = candidate & u8::from(dh <= f.up) & u8::from(-dh <= f.down);
            let mut ok_back = candidate & u8::from(-dh <= b.up) & u8::from(dh <= b.down);
            debug_assert_eq!(ok == 1, candidate == 1 && model.accepts(f.ds, dh));
            debug_assert_eq!(
                ok_back == 1,
                candidate == 1
                    && model.accepts(b.ds, self.vs * (f64::from(src_z[c]) - f64::from(dst_z[c])))
            );
            if ok != 0 && !cost.allows(f.ds, dh) {
                ok = 0;
            }
            if ok_back != 0
                && !cost.allows(b.ds, self.vs * (f64::from(src_z[c]) - f64::from(dst_z[c])))
            {
                ok_back = 0;
            }
            masks[c] |= u16::from(ok) << f.d;
            back[c] = u16::from(ok_back) << b.d;
        }
    }
}

impl Grid<'_> {
    /// The accepted-move mask of every cell, decided for one direction and its reverse at a
    /// time over whole rows: the border is the range of each row a direction covers, not a test
    /// per cell.
    pub(super) fn moves<C: MoveCost>(
        &self,
        neighbourhood: Neighbourhood,
        corners: Corners,
        model: &CostModel,
        cost: &C,
    ) -> Vec<u16> {
        let mut moves = Vec::with_capacity(self.z.len());
        lstar_core::mem::advise_huge_pages(&moves);
        moves.resize(self.z.len(), 0u16);
        let mut back = vec![0u16; self.width];
        for r in 0..self.height {
            for &(d, d_back) in &FORWARD[..neighbourhood.len() / 2] {
                self.mark_row(&mut moves, &mut back, r, (d, d_back), corners, model, cost);
            }
        }
        moves
    }

    /// The bits of direction `d` in row `r` and of its reverse `d_back` in the row it leads to.
    #[allow(clippy::cast_possible_wrap, clippy::cast_sign_loss)] // indices inside the raster
    #[allow(clippy::too_many_arguments)]
    fn mark_row<C: MoveCost>(
        &self,
        moves: &mut [u16],
        back: &mut [u16],
        r: usize,
        (d, d_back): (usize, usize),
        corners: Corners,
        model: &CostModel,
        cost: &C,
    ) {
        let (w, (dc, dr)) = (self.width as isize, OFFSETS[d]);
        let (dc, dr) = (dc as isize, dr as isize);
        let tr = r as isize + dr;
        if tr >= self.height as isize || dc.abs() >= w {
            return;
        }
        // Columns `lo..lo + n` have their target `(c + dc, tr)` inside the raster.
        let lo = (-dc).max(0);
        let n = (w - dc.abs()) as usize;
        let at = |row: isize, col: isize| (row * w + col) as usize;
        let (src, dst) = (at(r as isize, lo), at(tr, lo + dc));
        let limit = model.limit();
        let bound = |row: usize, d: usize| {
            let ds = self.ds[if self.uniform { 0 } else { row * 16 } + d];
            Bound {
                d,
                ds,
                up: limit.max_up * ds,
                down: limit.max_down * ds,
            }
        };
        let stripe = |a: usize, b: usize| Stripe {
            src_z: &self.z[src..src + n],
            dst_z: &self.z[dst..dst + n],
            src_free: &self.free[src..src + n],
            dst_free: &self.free[dst..dst + n],
            side_a: &self.free[a..a + n],
            side_b: &self.free[b..b + n],
            forward: bound(r, d),
            back: bound(tr as usize, d_back),
            vs: model.vertical_scale,
        };
        let masks = &mut moves[src..src + n];
        // Side cells lie between the source and the target, so inside the raster too.
        let sides =
            side_cells(d).map(|s| s.map(|(sc, sr)| at(r as isize + sr as isize, lo + sc as isize)));
        match (sides, corners) {
            (None, _) | (Some(_), Corners::Ignore) => {
                stripe(dst, dst).mark::<C, SIDES_IGNORED>(masks, back, model, cost);
            }
            (Some([a, b]), Corners::NoCutting) => {
                stripe(a, b).mark::<C, SIDES_BOTH>(masks, back, model, cost);
            }
            (Some([a, b]), Corners::AllowCutting) => {
                stripe(a, b).mark::<C, SIDES_EITHER>(masks, back, model, cost);
            }
        }
        for (m, &bits) in moves[dst..dst + n].iter_mut().zip(&back[..n]) {
            *m |= bits;
        }
    }

    /// Bounds and heuristic of the space, and the overflow check of its magnitudes.
    pub(super) fn bounds<C: MoveCost>(
        &self,
        neighbourhood: Neighbourhood,
        model: &CostModel,
        cost: &C,
        free: &FreeCells,
        fric: &crate::friction::FrictionTerm,
        rough: &[f32],
    ) -> Result<Bounds, TerrainError> {
        let limit = model.limit();
        let per_metre = cost.min_cost_per_metre(limit);
        let climb_in_heuristic = cost.lower_bound_uses_dz();
        let (heuristic, shortest) = self.heuristic(neighbourhood);
        let fric_min = fric.min_factor(|i| self.free[i] != 0);
        let heuristic = if climb_in_heuristic {
            heuristic
        } else {
            heuristic.scaled(per_metre * fric_min)
        };
        let dg_min = if shortest.is_finite() {
            shortest * per_metre * free.m_min * fric_min
        } else {
            1.0
        };
        let (zmin, zmax) = (free.zmin, free.zmax);
        let relief = if zmax >= zmin {
            model.vertical_scale * (zmax - zmin)
        } else {
            0.0
        };
        let costliest = self.max_move_cost(neighbourhood, cost, limit, relief);
        crate::overflow::check(model, zmax - zmin, rough, costliest, self.z.len())?;
        let longest = self
            .ds
            .iter()
            .copied()
            .filter(|v| v.is_finite())
            .fold(0.0, f64::max);
        let max_move = free.m_max * costliest;
        let dg_max = Some(fric.max_cost(max_move, longest)).filter(|v| v.is_finite() && *v > 0.0);
        Ok(Bounds {
            heuristic,
            climb_in_heuristic,
            flat_scale: if climb_in_heuristic {
                per_metre * fric_min
            } else {
                1.0
            },
            fric_min,
            dg_min,
            dg_max,
        })
    }

    /// The largest cost of any move of the neighbourhood before the roughness multiplier, when
    /// no two cells differ by more than `relief` in scaled height.
    fn max_move_cost<C: MoveCost>(
        &self,
        neighbourhood: Neighbourhood,
        cost: &C,
        limit: SlopeLimit,
        relief: f64,
    ) -> f64 {
        let n_dirs = neighbourhood.len();
        self.ds
            .chunks_exact(16)
            .flat_map(|row| row[..n_dirs].iter().copied())
            .filter(|v| v.is_finite())
            .map(|ds| {
                let climb = relief.min(limit.max_up * ds);
                let descent = relief.min(limit.max_down * ds);
                cost.max_cost(ds, climb, descent)
            })
            .fold(0.0, f64::max)
    }

    /// The planar part of the heuristic and the shortest move.
    pub(super) fn heuristic(&self, neighbourhood: Neighbourhood) -> (Heuristic, f64) {
        let ds = self.ds;
        let n_dirs = neighbourhood.len();
        let dirs_min = |range: core::ops::Range<usize>| {
            ds.chunks_exact(16)
                .flat_map(|row| row[range.clone()].iter().copied())
                .filter(|v| v.is_finite())
                .fold(f64::INFINITY, f64::min)
        };
        let mut a = dirs_min(0..1).min(dirs_min(2..3));
        let mut b = dirs_min(1..2).min(dirs_min(3..4));
        if !a.is_finite() {
            a = if b.is_finite() { b } else { 1.0 };
        }
        if !b.is_finite() {
            b = a;
        }
        let shortest = dirs_min(0..n_dirs);
        let heuristic = match neighbourhood {
            Neighbourhood::Four => Heuristic::Manhattan { a, b },
            Neighbourhood::Eight => {
                let mut d = dirs_min(4..8);
                if !d.is_finite() {
                    d = a + b;
                }
                // Keep the formula a lower bound: d ≤ a + b, and a, b ≤ d.
                let d = d.min(a + b);
                let (a, b) = (a.min(d), b.min(d));
                Heuristic::Octile { a, b, e: d - a - b }
            }
            Neighbourhood::Sixteen => {
                // The largest c with c·(Euclidean length in the smallest cell sizes) below
                // every move's length.
                let mut c: f64 = 1.0;
                for (d, &(dc, dr)) in OFFSETS.iter().enumerate() {
                    let len = dirs_min(d..d + 1);
                    if len.is_finite() {
                        let x = a * f64::from(dc);
                        let y = b * f64::from(dr);
                        c = c.min(len / (x * x + y * y).sqrt());
                    }
                }
                Heuristic::Euclid { a, b, c }
            }
        };
        (heuristic, shortest)
    }
}

/// Local relief `vs·(max − min)` of the finite heights in each 3×3 window.
fn relief(z: &[f32], width: usize, height: usize, vs: f64) -> Vec<f32> {
    let mut out = vec![f32::NAN; z.len()];
    for r in 0..height {
        for c in 0..width {
            if !z[r * width + c].is_finite() {
                continue;
            }
            let (mut lo, mut hi) = (f32::INFINITY, f32::NEG_INFINITY);
            for rr in r.saturating_sub(1)..(r + 2).min(height) {
                for cc in c.saturating_sub(1)..(c + 2).min(width) {
                    let v = z[rr * width + cc];
                    if v.is_finite() {
                        lo = lo.min(v);
                        hi = hi.max(v);
                    }
                }
            }
            #[allow(clippy::cast_possible_truncation)]
            {
                out[r * width + c] = (vs * (f64::from(hi) - f64::from(lo))) as f32;
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use std::borrow::Cow;

    use super::super::TerrainSpace;
    use super::*;

    /// A seeded splitmix64 stream in `[0, 1)`.
    fn uniform(state: &mut u64) -> f64 {
        *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut x = *state;
        x = (x ^ (x >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        x = (x ^ (x >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        #[allow(clippy::cast_precision_loss)]
        let u = (x ^ (x >> 31)) as f64 / 18_446_744_073_709_551_616.0;
        u
    }

    /// The row-wise mask builder against the per-cell rules `update_cells` uses (an
    /// independent formulation of the same decisions), on small random rasters with nodata,
    /// obstacle marks, every neighbourhood, corner rule and border shape, metric and geographic.
    #[test]
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)] // small random sizes
    fn row_wise_masks_match_the_per_cell_rules() {
        use crate::raster::{Crs, GeoTransform};
        let mut state = 7u64;
        for case in 0..400 {
            let w = 1 + (uniform(&mut state) * 7.0) as usize;
            let h = 1 + (uniform(&mut state) * 7.0) as usize;
            let z: Vec<f32> = (0..w * h)
                .map(|_| {
                    let u = uniform(&mut state);
                    if u < 0.1 {
                        f32::NAN
                    } else {
                        (uniform(&mut state) * 3.0) as f32
                    }
                })
                .collect();
            let mut dem = Raster::new(w, h, z).unwrap();
            if case % 3 == 0 {
                let step = 1.0 / 1200.0;
                let gt = GeoTransform {
                    origin_x: 10.0,
                    origin_y: 60.0,
                    pixel_x: step,
                    pixel_y: -step,
                };
                dem = dem.with_geotransform(gt).unwrap().with_crs(Crs::wgs84());
            }
            let marks: Vec<bool> = (0..w * h).map(|_| uniform(&mut state) < 0.1).collect();
            let neighbourhood = [
                Neighbourhood::Four,
                Neighbourhood::Eight,
                Neighbourhood::Sixteen,
            ][case % 3];
            let corners =
                [Corners::NoCutting, Corners::AllowCutting, Corners::Ignore][case / 3 % 3];
            let options = TerrainOptions {
                corners,
                obstacles: Some(Raster::new(w, h, marks).unwrap()),
                friction: None,
            };
            let limit = 0.2 + uniform(&mut state);
            let model = if case % 7 == 0 {
                CostModel::slope_rule().without_slope_limit()
            } else {
                CostModel::slope_rule()
                    .with_slope_limit(limit, limit * 1.5)
                    .unwrap()
            };
            let space =
                TerrainSpace::with_options(Cow::Borrowed(&dem), neighbourhood, model, &options)
                    .unwrap();
            for i in 0..w * h {
                assert_eq!(space.moves[i], space.decide(i).0, "case {case}, cell {i}");
            }
        }
    }
}
