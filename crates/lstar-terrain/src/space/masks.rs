//! Preparing a [`TerrainSpace`](super::TerrainSpace): the move lengths, the free cells, the allowed-move masks
//! (decided row by row with branch-free, vectorised loops) and the bounds the searches need.

#![allow(clippy::many_single_char_names)] // grid arithmetic: (c, r), (a, b, d), z

use crate::cost::{CostModel, DsUnits, RoughnessSource, SlopeLimit};
use crate::error::TerrainError;
use crate::move_cost::MoveCost;
use crate::neighbourhood::{side_cells, Corners, Neighbourhood, OFFSETS};
use crate::raster::Raster;

use super::{aligned, Heuristic, TerrainOptions};

mod isa;
mod rows;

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
    /// The lowest and highest free height (`+∞`, `−∞` without a free cell), found while the
    /// moves are decided ([`Grid::moves`]).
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
    ///
    /// Without another rule than finite heights and without knight moves (which read the free
    /// bytes), the bytes are not kept: the bits come from the heights directly.
    pub(super) fn of(
        raster: &Raster<f32>,
        options: &TerrainOptions,
        fric: &crate::friction::FrictionTerm,
        rough: &[f32],
        model: &CostModel,
        neighbourhood: Neighbourhood,
    ) -> Self {
        let z = raster.data();
        if Self::finite_is_free(options, fric, model) && neighbourhood != Neighbourhood::Sixteen {
            return Self {
                bits: finite_bits(z),
                bytes: Vec::new(),
                zmin: f64::INFINITY,
                zmax: f64::NEG_INFINITY,
                m_min: 1.0,
                m_max: 1.0,
            };
        }
        let mut bytes = lstar_core::mem::filled(z.len(), 0u8);
        for (b, h) in bytes.iter_mut().zip(z) {
            *b = u8::from(h.is_finite());
        }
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
        Self {
            bits: pack_bits(&bytes),
            bytes,
            zmin: f64::INFINITY,
            zmax: f64::NEG_INFINITY,
            m_min,
            m_max,
        }
    }

    /// Whether the free cells are exactly the finite heights.
    pub(super) fn finite_is_free(
        options: &TerrainOptions,
        fric: &crate::friction::FrictionTerm,
        model: &CostModel,
    ) -> bool {
        options.obstacles.is_none() && !fric.is_on() && model.roughness.is_none()
    }
}

/// The finite heights as bits, 64 to a word (as [`pack_bits`] of their bytes), by the copy
/// [`isa`] selects.
fn finite_bits(z: &[f32]) -> Vec<u64> {
    #[cfg(target_arch = "x86_64")]
    if isa::avx2() {
        // SAFETY: `isa::avx2` has just seen AVX2 on this processor, the one feature
        // `finite_bits_avx2` is compiled for.
        return unsafe { finite_bits_avx2(z) };
    }
    finite_bits_with(z, finite_word)
}

/// [`finite_bits`] with 32 heights per compare-and-gather ([`finite_word_avx2`]).
///
/// # Safety
/// The processor must have AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn finite_bits_avx2(z: &[f32]) -> Vec<u64> {
    debug_assert!(is_x86_feature_detected!("avx2"));
    // SAFETY: this function runs only with AVX2 (its own contract).
    finite_bits_with(z, |sixty_four| unsafe { finite_word_avx2(sixty_four) })
}

/// The bits of whole words from `word`, the tail's from bytes.
#[inline(always)]
#[allow(clippy::inline_always)] // compiled into each instruction-set copy
fn finite_bits_with(z: &[f32], word: impl Fn(&[f32; 64]) -> u64) -> Vec<u64> {
    let chunks = z.chunks_exact(64);
    let tail = chunks.remainder();
    let mut bits: Vec<u64> = chunks
        .map(|chunk| word(chunk.try_into().expect("64 heights")))
        .collect();
    if !tail.is_empty() {
        let bytes: Vec<u8> = tail.iter().map(|h| u8::from(h.is_finite())).collect();
        bits.extend(pack_bits(&bytes));
    }
    bits
}

/// Bit `k` set when `z[k]` is finite: SSE2 (part of every x86-64) compares 16 heights' exponent
/// bits at a time and gathers the signs with `pmovmskb`.
#[cfg(target_arch = "x86_64")]
fn finite_word(z: &[f32; 64]) -> u64 {
    use core::arch::x86_64::{
        __m128i, _mm_and_si128, _mm_cmpeq_epi32, _mm_loadu_si128, _mm_movemask_epi8,
        _mm_packs_epi16, _mm_packs_epi32, _mm_set1_epi32,
    };
    let mut word = 0u64;
    for (k, sixteen) in z.chunks_exact(16).enumerate() {
        debug_assert_eq!(sixteen.len(), 16);
        // SAFETY: SSE2 is in the x86-64 baseline, so the intrinsics exist; each unaligned load
        // reads four f32 inside `sixteen` (offsets 0, 4, 8, 12 of its 16).
        let mask = unsafe {
            let exp = _mm_set1_epi32(0x7F80_0000);
            let load = |o: usize| -> __m128i {
                // An all-ones exponent: infinite or NaN.
                _mm_cmpeq_epi32(
                    _mm_and_si128(_mm_loadu_si128(sixteen.as_ptr().add(o).cast()), exp),
                    exp,
                )
            };
            let lo = _mm_packs_epi32(load(0), load(4));
            let hi = _mm_packs_epi32(load(8), load(12));
            _mm_movemask_epi8(_mm_packs_epi16(lo, hi))
        };
        // The mask has a bit per non-finite height.
        #[allow(clippy::cast_sign_loss)]
        let finite = !(mask as u32) & 0xFFFF;
        word |= u64::from(finite) << (16 * k);
    }
    word
}

/// [`finite_word`] with AVX2: 32 heights per compare and `vpmovmskb`.
///
/// # Safety
/// The processor must have AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn finite_word_avx2(z: &[f32; 64]) -> u64 {
    use core::arch::x86_64::{
        __m256i, _mm256_and_si256, _mm256_cmpeq_epi32, _mm256_loadu_si256, _mm256_movemask_epi8,
        _mm256_packs_epi16, _mm256_packs_epi32, _mm256_permutevar8x32_epi32, _mm256_set1_epi32,
        _mm256_setr_epi32,
    };
    debug_assert!(is_x86_feature_detected!("avx2"));
    let mut word = 0u64;
    for (k, half) in z.chunks_exact(32).enumerate() {
        debug_assert_eq!(half.len(), 32);
        // SAFETY: AVX2 is this function's contract; each unaligned load reads eight f32 inside
        // `half` (offsets 0, 8, 16, 24 of its 32).
        let mask = unsafe {
            let exp = _mm256_set1_epi32(0x7F80_0000);
            let load = |o: usize| -> __m256i {
                // An all-ones exponent: infinite or NaN.
                _mm256_cmpeq_epi32(
                    _mm256_and_si256(_mm256_loadu_si256(half.as_ptr().add(o).cast()), exp),
                    exp,
                )
            };
            // The packs work within 128-bit halves: dwords 0–3 hold heights 0–3, 8–11, 16–19,
            // 24–27 and dwords 4–7 heights 4–7, 12–15, 20–23, 28–31; the permutation restores
            // the order.
            let ab = _mm256_packs_epi32(load(0), load(8));
            let cd = _mm256_packs_epi32(load(16), load(24));
            let order = _mm256_setr_epi32(0, 4, 1, 5, 2, 6, 3, 7);
            _mm256_movemask_epi8(_mm256_permutevar8x32_epi32(
                _mm256_packs_epi16(ab, cd),
                order,
            ))
        };
        // The mask has a bit per non-finite height.
        #[allow(clippy::cast_sign_loss)]
        let finite = !(mask as u32);
        word |= u64::from(finite) << (32 * k);
    }
    word
}

/// Bit `k` set when `z[k]` is finite.
#[cfg(not(target_arch = "x86_64"))]
fn finite_word(z: &[f32; 64]) -> u64 {
    let bytes: Vec<u8> = z.iter().map(|h| u8::from(h.is_finite())).collect();
    pack_bits(&bytes)[0]
}

/// Bytes of 0 or 1 as bits, 64 to a word: eight bytes at a time, each byte's bit moved to its
/// place by one multiply (the partial products land on distinct bits, so nothing carries).
fn pack_bits(bytes: &[u8]) -> Vec<u64> {
    const GATHER: u64 = 0x0102_0408_1020_4080;
    let byte_of = |eight: [u8; 8]| u64::from_le_bytes(eight).wrapping_mul(GATHER) >> 56;
    let word_of = |chunk: &[u8]| {
        let mut word = 0u64;
        for (k, eight) in chunk.chunks_exact(8).enumerate() {
            word |= byte_of(eight.try_into().expect("8 bytes")) << (8 * k);
        }
        let tail = chunk.chunks_exact(8).remainder();
        if !tail.is_empty() {
            let mut eight = [0u8; 8];
            eight[..tail.len()].copy_from_slice(tail);
            word |= byte_of(eight) << (chunk.len() / 8 * 8);
        }
        word
    };
    bytes.chunks(64).map(word_of).collect()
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
    /// The accepted-move mask of every cell, and the range of the free heights: the eight
    /// nearest moves row by row ([`rows`]), the knight moves of 16 neighbours one direction and
    /// its reverse at a time over whole rows (the border is the range of each row a direction
    /// covers, not a test per cell), then the cost function's own test.
    pub(super) fn moves<C: MoveCost>(
        &self,
        neighbourhood: Neighbourhood,
        corners: Corners,
        model: &CostModel,
        cost: &C,
        finite_is_free: bool,
    ) -> (Vec<u16>, rows::Range) {
        let n = self.z.len();
        let mut moves = Vec::with_capacity(n);
        lstar_core::mem::advise_huge_pages(&moves);
        lstar_core::mem::prefault(&moves); // written whole by the row loops
        let keep = if neighbourhood == Neighbourhood::Four {
            0x0F
        } else {
            0xFF
        };
        let range = rows::eight(
            self,
            (model.limit(), model.vertical_scale),
            corners,
            keep,
            finite_is_free,
            &mut moves.spare_capacity_mut()[..n],
        );
        // SAFETY: `rows::eight` wrote all `n` masks (each of the `height` rows' `width`), so the
        // first `n` elements are initialised; `n` is within the capacity reserved above. Not
        // zeroing them first saves a pass over the masks.
        unsafe { moves.set_len(n) };
        debug_assert!(moves.iter().all(|&m| m & !keep == 0));
        if neighbourhood == Neighbourhood::Sixteen {
            self.knights(&mut moves, corners, model, cost);
        }
        self.filter_allowed(&mut moves, model, cost);
        (moves, range)
    }

    /// Adds the knight moves of 16 neighbours to `moves`, by the copy [`isa`] selects.
    fn knights<C: MoveCost>(
        &self,
        moves: &mut [u16],
        corners: Corners,
        model: &CostModel,
        cost: &C,
    ) {
        #[cfg(target_arch = "x86_64")]
        if isa::avx2() {
            // SAFETY: `isa::avx2` has just seen AVX2 on this processor, the one feature
            // `knights_avx2` is compiled for.
            unsafe { self.knights_avx2(moves, corners, model, cost) };
            return;
        }
        isa::note_baseline();
        self.knight_rows(moves, corners, model, cost);
    }

    /// [`Self::knights`] compiled for AVX2 (four `f64` lanes per instruction instead of two;
    /// the same IEEE operations, no fused multiply-add, so the same bits).
    ///
    /// # Safety
    /// The processor must have AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn knights_avx2<C: MoveCost>(
        &self,
        moves: &mut [u16],
        corners: Corners,
        model: &CostModel,
        cost: &C,
    ) {
        debug_assert!(is_x86_feature_detected!("avx2"));
        isa::note_avx2();
        self.knight_rows(moves, corners, model, cost);
    }

    /// The body of [`Self::knights`]: each knight direction and its reverse, row by row.
    #[inline(always)]
    #[allow(clippy::inline_always)] // compiled into each instruction-set copy
    fn knight_rows<C: MoveCost>(
        &self,
        moves: &mut [u16],
        corners: Corners,
        model: &CostModel,
        cost: &C,
    ) {
        let mut back = vec![0u16; self.width];
        for r in 0..self.height {
            for &(d, d_back) in &FORWARD[4..] {
                self.mark_row(moves, &mut back, r, (d, d_back), corners, model, cost);
            }
        }
    }

    /// Clears the moves the cost function's own test refuses. For a function without one (the
    /// default `allows`), the loop does nothing and is compiled away: no read can fail (`get`)
    /// and nothing is written but the same mask.
    fn filter_allowed<C: MoveCost>(&self, moves: &mut [u16], model: &CostModel, cost: &C) {
        let vs = model.vertical_scale;
        for (i, mask) in moves.iter_mut().enumerate() {
            let (mut bits, mut keep) = (*mask, *mask);
            let row = if self.uniform { 0 } else { i / self.width * 16 };
            let z0 = self.z.get(i).map_or(f64::NAN, |&v| f64::from(v));
            while bits != 0 {
                let d = bits.trailing_zeros() as usize & 15;
                bits &= bits - 1;
                let j = i.wrapping_add_signed(self.offsets[d]);
                let zj = self.z.get(j).map_or(f64::NAN, |&v| f64::from(v));
                let dh = vs * (zj - z0);
                let ds = self.ds.get(row + d).copied().unwrap_or(f64::NAN);
                debug_assert!(model.accepts(ds, dh), "move {d} of cell {i}");
                if !cost.allows(ds, dh) {
                    keep &= !(1 << d);
                }
            }
            *mask = keep;
        }
    }

    /// The bits of direction `d` in row `r` and of its reverse `d_back` in the row it leads to.
    #[allow(clippy::cast_possible_wrap, clippy::cast_sign_loss)] // indices inside the raster
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    #[allow(clippy::inline_always)] // compiled into each instruction-set copy of `knights`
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

    use super::super::{bit, TerrainSpace};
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

    /// How the heights of [`random_dem`] are drawn.
    #[derive(Clone, Copy, PartialEq)]
    enum Heights {
        /// Uniform in `[0, 3)`.
        Fine,
        /// On a 0.25 grid, some one ulp off, so that many differences hit the slope limit
        /// exactly or by one ulp (the single-precision test then leaves rows to the double one).
        Coarse,
        /// One height everywhere.
        Flat,
    }

    /// A small random raster for [`row_wise_masks_match_the_per_cell_rules`]: 10 % nodata, up
    /// to `max_width` columns (wide enough, at 150, for every lane count the vectorised loops
    /// use) and 7 rows.
    #[allow(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        clippy::cast_precision_loss
    )] // small random sizes
    fn random_dem(
        state: &mut u64,
        heights: Heights,
        geographic: bool,
        max_width: usize,
    ) -> Raster<f32> {
        use crate::raster::{Crs, GeoTransform};
        let w = 1 + (uniform(state) * max_width as f64) as usize;
        let h = 1 + (uniform(state) * 7.0) as usize;
        let z: Vec<f32> = (0..w * h)
            .map(|_| {
                let (u, v) = (uniform(state), uniform(state));
                if u < 0.1 {
                    return f32::NAN;
                }
                match heights {
                    Heights::Flat => 1.5,
                    Heights::Fine => (v * 3.0) as f32,
                    Heights::Coarse => {
                        let q = (v * 12.0).floor() as f32 / 4.0;
                        match (uniform(state) * 6.0) as u32 {
                            0 => f32::from_bits(q.to_bits() + 1),
                            1 if q > 0.0 => f32::from_bits(q.to_bits() - 1),
                            _ => q,
                        }
                    }
                }
            })
            .collect();
        let dem = Raster::new(w, h, z).unwrap();
        if !geographic {
            return dem;
        }
        let step = 1.0 / 1200.0;
        let gt = GeoTransform {
            origin_x: 10.0,
            origin_y: 60.0,
            pixel_x: step,
            pixel_y: -step,
        };
        dem.with_geotransform(gt).unwrap().with_crs(Crs::wgs84())
    }

    /// One instance of [`row_wise_masks_match_the_per_cell_rules`], chosen by `case`.
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)] // small random sizes
    fn random_case(
        state: &mut u64,
        case: usize,
    ) -> (Raster<f32>, Neighbourhood, CostModel, TerrainOptions) {
        let heights = match case % 6 {
            0 | 2 | 4 => Heights::Coarse,
            5 if case % 5 == 0 => Heights::Flat,
            _ => Heights::Fine,
        };
        let max_width = if case % 4 == 3 { 150 } else { 7 };
        let dem = random_dem(state, heights, case % 5 == 0, max_width);
        let (w, h) = (dem.width(), dem.height());
        let marks: Vec<bool> = (0..w * h).map(|_| uniform(state) < 0.1).collect();
        let neighbourhood = [
            Neighbourhood::Four,
            Neighbourhood::Eight,
            Neighbourhood::Sixteen,
        ][case % 3];
        let corners = [Corners::NoCutting, Corners::AllowCutting, Corners::Ignore][case / 3 % 3];
        let options = TerrainOptions {
            corners,
            obstacles: (case % 4 != 1).then(|| Raster::new(w, h, marks).unwrap()),
            friction: None,
        };
        let limit = if heights == Heights::Coarse {
            [0.25, 0.5, 1.0][case / 2 % 3]
        } else {
            0.2 + uniform(state)
        };
        let down = if case % 4 < 2 { limit } else { limit * 1.5 };
        let vs = [1.0, 1.0, 0.5, 3.0][case / 7 % 4];
        let model = if case % 7 == 0 {
            CostModel::slope_rule().without_slope_limit()
        } else {
            CostModel::slope_rule()
                .with_slope_limit(limit, down)
                .unwrap()
        };
        let model = model.with_vertical_scale(vs).unwrap();
        (dem, neighbourhood, model, options)
    }

    /// The row-wise mask builder against the per-cell rules `update_cells` uses (an
    /// independent formulation of the same decisions), on small random rasters with nodata,
    /// flat or not, with and without obstacle marks, every neighbourhood, corner rule and
    /// border shape, metric and geographic, symmetric and asymmetric slope rules (limits hit
    /// exactly or not), vertical scales other than 1, and no slope rule. Each raster is
    /// prepared twice: by the copy the processor selects (AVX2 where it has it) and by the
    /// baseline copy, which must give the same masks.
    #[test]
    fn row_wise_masks_match_the_per_cell_rules() {
        const CASES: u32 = 1200;
        let mut state = 7u64;
        isa::RUNS.set((0, 0));
        for case in 0..CASES as usize {
            let (dem, neighbourhood, model, options) = random_case(&mut state, case);
            let prepare = |baseline: bool| {
                isa::FORCE_BASELINE.set(baseline);
                let space = TerrainSpace::with_options(
                    Cow::Borrowed(&dem),
                    neighbourhood,
                    model.clone(),
                    &options,
                );
                isa::FORCE_BASELINE.set(false);
                space.unwrap()
            };
            let (selected, baseline) = (prepare(false), prepare(true));
            for i in 0..dem.len() {
                assert_eq!(
                    selected.moves[i],
                    selected.decide(i).0,
                    "case {case}, cell {i}"
                );
            }
            assert_eq!(baseline.moves, selected.moves, "case {case}: baseline copy");
        }
        // One run of the eight-neighbour rows per preparation, one of the knight moves per
        // preparation with 16 neighbours (every third case).
        let runs = CASES + CASES / 3;
        let (baseline_runs, avx2_runs) = isa::RUNS.get();
        #[cfg(target_arch = "x86_64")]
        let expected = if is_x86_feature_detected!("avx2") {
            runs
        } else {
            0
        };
        #[cfg(not(target_arch = "x86_64"))]
        let expected = 0;
        assert_eq!(avx2_runs, expected, "AVX2 copy runs");
        assert_eq!(baseline_runs, 2 * runs - expected, "baseline copy runs");
    }

    /// The two ways to the free bits agree: from the heights (by the selected copy, the baseline
    /// one and, where the processor has it, the AVX2 one) and from bytes of 0 or 1.
    #[test]
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)] // small random values
    fn finite_bits_match_packed_bytes() {
        let mut state = 3u64;
        for len in [0, 1, 7, 8, 63, 64, 65, 130, 1000] {
            let z: Vec<f32> = (0..len)
                .map(|_| match (uniform(&mut state) * 8.0) as u32 {
                    0 => f32::NAN,
                    1 => f32::INFINITY,
                    2 => f32::NEG_INFINITY,
                    3 => -f32::MAX,
                    4 => f32::MIN_POSITIVE / 2.0,
                    _ => (uniform(&mut state) * 100.0 - 50.0) as f32,
                })
                .collect();
            let bytes: Vec<u8> = z.iter().map(|h| u8::from(h.is_finite())).collect();
            assert_eq!(finite_bits(&z), pack_bits(&bytes), "{len} heights");
            let baseline = finite_bits_with(&z, finite_word);
            assert_eq!(baseline, pack_bits(&bytes), "{len} heights, baseline copy");
            #[cfg(target_arch = "x86_64")]
            if is_x86_feature_detected!("avx2") {
                // SAFETY: the processor has AVX2, just checked.
                let avx2 = unsafe { finite_bits_avx2(&z) };
                assert_eq!(avx2, pack_bits(&bytes), "{len} heights, AVX2 copy");
            }
            for (i, &b) in bytes.iter().enumerate() {
                assert_eq!(bit(&pack_bits(&bytes), i), b == 1, "bit {i} of {len}");
            }
        }
    }
}
