//! The eight-neighbour part of the move masks in one pass per row.
//!
//! Row `r` and the row below it hold four pairs of cells per column `c`: east `(c, r)–(c+1, r)`,
//! south `(c, r)–(c, r+1)`, south-east `(c, r)–(c+1, r+1)` and south-west `(c, r)–(c−1, r+1)`.
//! One loop over the columns decides all four moves and their reverses from one height
//! difference per pair (`vs·(a − b) = −vs·(b − a)` exactly) and packs them into a word per
//! column whose bits are already the direction numbers: the forward moves 0, 1, 4, 5 belong to
//! `(c, r)`, the reverses 2, 3, 6, 7 to the other cell of the pair. A second loop, over 16-bit
//! lanes, gathers each cell's bits from its own word and its neighbours' (the reverses), applies
//! the side-cell rule of the diagonals, and keeps the bits of row `r + 1` for the next row, so
//! that every mask is written once.
//!
//! Heights of non-free cells and of the border are NaN in the row buffers, so a pair with an
//! obstacle or outside the raster fails every comparison: the loops have no bounds and no
//! free-cell tests but the diagonals' side cells.
//!
//! **Single precision where it decides the same.** With a symmetric slope rule (`max_up =
//! max_down`) both moves of a pair pass exactly when `|g(D)| ≤ U`, where `D = b − a` is the
//! difference in `f64`, `g(D) = vs·D` rounded and `U = max_up·ds`. `g` is odd and
//! non-decreasing, so that is `|D| ≤ T` with `T` the largest `f64` whose `g` is `≤ U`. Let `t` be
//! the largest `f32 ≤ T` and `t⁺` the next `f32`. With `d = |b − a|` rounded to `f32` (rounding
//! is monotone and `t`, `t⁺` are representable in both formats): `d < t` implies `|b − a| ≤ t
//! ≤ T`, so `|D| ≤ T`; `d > t⁺` implies `|b − a| > t⁺ > T`, so `|D| > T`. Only `d ∈ {t, t⁺}`
//! (or an overflow to `∞`) is undecided, and a row with such a pair is decided again in `f64`
//! by the comparisons of [`CostModel::accepts`](crate::CostModel::accepts). The `f32` loop runs
//! four lanes per SSE2 instruction where the `f64` one runs two.

use std::mem::MaybeUninit;

use super::{isa, Grid};
use crate::cost::SlopeLimit;
use crate::neighbourhood::Corners;

/// The pair word's bits (direction numbers): forward moves of `(c, r)` and the reverses.
const E: u16 = 1 << 0;
const S: u16 = 1 << 1;
const W_OF_NEXT: u16 = 1 << 2;
const N_OF_BELOW: u16 = 1 << 3;
const SE: u16 = 1 << 4;
const SW: u16 = 1 << 5;
const NW_OF_BELOW_RIGHT: u16 = 1 << 6;
const NE_OF_BELOW_LEFT: u16 = 1 << 7;

/// The pairs in the order east, south, south-east, south-west: (forward, reverse) directions.
const PAIRS: [(usize, usize); 4] = [(0, 2), (1, 3), (4, 6), (5, 7)];

/// One row of heights, NaN where not free, with one NaN cell at each end.
struct Row {
    z: Vec<f32>,
}

impl Row {
    fn new(width: usize) -> Self {
        Self {
            z: vec![f32::NAN; width + 2],
        }
    }

    /// Row `r` of the grid, or an all-obstacle row beyond the last, with its heights added to
    /// `range`. `finite_is_free`: the free cells are the finite heights (no other rule), so the
    /// free bytes need not be read.
    #[inline(always)]
    #[allow(clippy::inline_always)] // compiled into each instruction-set copy of `eight`
    fn load(&mut self, grid: &Grid<'_>, r: usize, finite_is_free: bool, range: &mut Columns) {
        let w = grid.width;
        let z = &mut self.z[1..=w];
        if r >= grid.height {
            z.fill(f32::NAN);
            return;
        }
        let src_z = &grid.z[r * w..][..w];
        if finite_is_free {
            for ((to, &v), (lo, hi)) in z.iter_mut().zip(src_z).zip(range.lanes()) {
                *to = if v.is_finite() { v } else { f32::NAN };
                Columns::add(*to, lo, hi);
            }
        } else {
            let src_free = &grid.free[r * w..][..w];
            let cells = z.iter_mut().zip(src_z).zip(src_free);
            for (((to, &v), &free), (lo, hi)) in cells.zip(range.lanes()) {
                *to = if free != 0 { v } else { f32::NAN };
                Columns::add(*to, lo, hi);
            }
        }
    }
}

/// The lowest and highest free height of each column so far: kept per column rather than in
/// one pair so that the loop that adds a row is vectorised (a `min` of each lane).
struct Columns {
    lo: Vec<f32>,
    hi: Vec<f32>,
}

impl Columns {
    fn new(width: usize) -> Self {
        Self {
            lo: vec![f32::INFINITY; width],
            hi: vec![f32::NEG_INFINITY; width],
        }
    }

    fn lanes(&mut self) -> impl Iterator<Item = (&mut f32, &mut f32)> {
        self.lo.iter_mut().zip(self.hi.iter_mut())
    }

    /// NaN (not free) fails both comparisons; free heights are finite, so the order in which
    /// they come does not matter.
    #[inline(always)]
    #[allow(clippy::inline_always)]
    fn add(v: f32, lo: &mut f32, hi: &mut f32) {
        *lo = if v < *lo { v } else { *lo };
        *hi = if v > *hi { v } else { *hi };
    }

    /// `(lowest, highest)`: `(+∞, −∞)` without a free cell.
    fn range(&self) -> Range {
        let lo = self.lo.iter().copied().fold(f32::INFINITY, f32::min);
        let hi = self.hi.iter().copied().fold(f32::NEG_INFINITY, f32::max);
        (lo, hi)
    }
}

/// The lowest and highest free height (`+∞`, `−∞` without a free cell).
pub(super) type Range = (f32, f32);

/// The neighbouring floats (`next_up`, `next_down`, stable only since Rust 1.86).
trait Step: Copy {
    fn up(self) -> Self;
    fn down(self) -> Self;
}

macro_rules! step {
    ($t:ty) => {
        impl Step for $t {
            fn up(self) -> Self {
                if self.is_nan() || self == <$t>::INFINITY {
                    self
                } else if self == 0.0 {
                    <$t>::from_bits(1)
                } else if self > 0.0 {
                    <$t>::from_bits(self.to_bits() + 1)
                } else {
                    <$t>::from_bits(self.to_bits() - 1)
                }
            }

            fn down(self) -> Self {
                -(-self).up()
            }
        }
    };
}
step!(f32);
step!(f64);

/// The largest `f64` `t` whose scaled difference `vs·t` (rounded) is at most `u ≥ 0`.
fn largest_within(u: f64, vs: f64) -> f64 {
    debug_assert!(u >= 0.0 && vs > 0.0);
    if u == f64::INFINITY {
        return u;
    }
    let mut t = u / vs;
    while vs * t > u {
        t = t.down();
    }
    while vs * t.up() <= u {
        t = t.up();
    }
    t
}

/// The `f32` test of one pair: `|d| < t` passes, `|d| > t⁺` fails, in between is undecided.
#[derive(Clone, Copy)]
struct Single {
    t: f32,
    t_next: f32,
}

impl Single {
    fn new(u: f64, vs: f64) -> Self {
        let big = largest_within(u, vs);
        // The largest f32 at most `big`.
        #[allow(clippy::cast_possible_truncation)]
        let mut t = big as f32;
        if f64::from(t) > big {
            t = t.down();
        }
        Self { t, t_next: t.up() }
    }
}

/// The `f64` bounds of one pair: forward `dh ≤ up_f`, `−dh ≤ down_f`; reverse `−dh ≤ up_b`,
/// `dh ≤ down_b` (`model.accepts` hoisted).
#[derive(Clone, Copy, PartialEq)]
struct Double {
    up_f: f64,
    down_f: f64,
    up_b: f64,
    down_b: f64,
}

/// What one row's pairs are decided with.
struct Rules {
    double: [Double; 4],
    /// When every bound of every pair is the same (a symmetric rule).
    single: Option<[Single; 4]>,
    vs: f64,
}

impl Rules {
    fn of(grid: &Grid<'_>, r: usize, limit: SlopeLimit, vs: f64) -> Self {
        let ds = |row: usize, d: usize| grid.ds[if grid.uniform { 0 } else { row * 16 } + d];
        let below = (r + 1).min(grid.height - 1);
        let double = PAIRS.map(|(d, d_back)| {
            let back_row = if d == 0 { r } else { below };
            let (f, b) = (ds(r, d), ds(back_row, d_back));
            Double {
                up_f: limit.max_up * f,
                down_f: limit.max_down * f,
                up_b: limit.max_up * b,
                down_b: limit.max_down * b,
            }
        });
        // Exactly equal bounds (the same bits), not nearly: the single-precision test is exact.
        #[allow(clippy::float_cmp)]
        let symmetric = double
            .iter()
            .all(|p| p.up_f == p.down_f && p.up_f == p.up_b && p.up_f == p.down_b && p.up_f >= 0.0);
        let single = symmetric.then(|| double.map(|p| Single::new(p.up_f, vs)));
        Self { double, single, vs }
    }
}

/// Word bits 8 and 9: cell `(c, r)` is free, cell `(c, r + 1)` is free (for the side cells).
const FREE_HERE: u16 = 1 << 8;
const FREE_BELOW: u16 = 1 << 9;

/// The free bits of a word from the cell's height and the height below it.
#[inline(always)]
#[allow(clippy::inline_always)]
fn free_bits(z: f32, below: f32) -> u16 {
    (if z.is_nan() { 0 } else { FREE_HERE }) | (if below.is_nan() { 0 } else { FREE_BELOW })
}

/// Pair words of one row: `above` is row `r`, `below` row `r + 1`; `out[c + 1]` for column `c`.
/// Returns `false` when some pair is undecided in single precision (nothing is then trusted).
#[inline(always)]
#[allow(clippy::inline_always)] // compiled into each instruction-set copy of `eight`
fn pairs_single(above: &Row, below: &Row, t: &[Single; 4], out: &mut [u16]) -> bool {
    let w = out.len() - 2;
    let (a, e) = (&above.z[1..=w], &above.z[2..w + 2]);
    let (s, se, sw) = (&below.z[1..=w], &below.z[2..w + 2], &below.z[..w]);
    let out = &mut out[1..=w];
    // `d < t` decides the pair's bits; `d ≤ t⁺` differs from it exactly when undecided.
    let mut undecided = 0u32;
    let mut test = |d: f32, k: usize, bits: u16| {
        let (pass, pass_next) = (d < t[k].t, d <= t[k].t_next);
        undecided |= u32::from(pass ^ pass_next);
        if pass {
            bits
        } else {
            0
        }
    };
    for c in 0..w {
        let z = a[c];
        out[c] = test((e[c] - z).abs(), 0, E | W_OF_NEXT)
            | test((s[c] - z).abs(), 1, S | N_OF_BELOW)
            | test((se[c] - z).abs(), 2, SE | NW_OF_BELOW_RIGHT)
            | test((sw[c] - z).abs(), 3, SW | NE_OF_BELOW_LEFT)
            | free_bits(z, s[c]);
    }
    undecided == 0
}

/// Pair words of one row in double precision, by the comparisons of `CostModel::accepts`.
fn pairs_double(above: &Row, below: &Row, rules: &Rules, out: &mut [u16]) {
    let w = out.len() - 2;
    let (a, e) = (&above.z[1..=w], &above.z[2..w + 2]);
    let (s, se, sw) = (&below.z[1..=w], &below.z[2..w + 2], &below.z[..w]);
    let out = &mut out[1..=w];
    let vs = rules.vs;
    let decide = |from: f32, to: f32, p: &Double, fwd: u16, back: u16| {
        let dh = vs * (f64::from(to) - f64::from(from));
        let f = if dh <= p.up_f && -dh <= p.down_f {
            fwd
        } else {
            0
        };
        let b = if -dh <= p.up_b && dh <= p.down_b {
            back
        } else {
            0
        };
        f | b
    };
    let p = &rules.double;
    for c in 0..w {
        let z = a[c];
        out[c] = decide(z, e[c], &p[0], E, W_OF_NEXT)
            | decide(z, s[c], &p[1], S, N_OF_BELOW)
            | decide(z, se[c], &p[2], SE, NW_OF_BELOW_RIGHT)
            | decide(z, sw[c], &p[3], SW, NE_OF_BELOW_LEFT)
            | free_bits(z, s[c]);
    }
}

/// How a diagonal looks at its two side cells, as a constant of [`gather`].
const SIDES_IGNORED: u8 = 0;
const SIDES_BOTH: u8 = 1;
const SIDES_EITHER: u8 = 2;

/// The side rule on two free bits already shifted to the diagonal's bit (other bits ignored).
#[inline(always)]
#[allow(clippy::inline_always)]
fn side<const RULE: u8>(a: u16, b: u16) -> u16 {
    match RULE {
        SIDES_BOTH => a & b,
        SIDES_EITHER => a | b,
        _ => u16::MAX,
    }
}

/// The masks of row `r` from its pair words and what row `r − 1` left in `carry`; `carry` then
/// holds the reverses that belong to row `r + 1`. `keep` drops the directions the neighbourhood
/// does not have. The side cells of a diagonal are free bits of the words: of the south-east
/// move from `(c, r)`, `(c + 1, r)` (bit 8 of the right word) and `(c, r + 1)` (bit 9 of this
/// one); of the south-west move, `(c − 1, r)` and `(c, r + 1)`.
#[inline(always)]
#[allow(clippy::inline_always)]
fn gather<const RULE: u8>(
    words: &[u16],
    keep: u16,
    carry: &mut [u16],
    masks: &mut [MaybeUninit<u16>],
) {
    let w = masks.len();
    let (left, mid, right) = (&words[..w], &words[1..=w], &words[2..w + 2]);
    let carry = &mut carry[..w];
    for c in 0..w {
        let (l, m, r) = (left[c], mid[c], right[c]);
        let se = m & SE & side::<RULE>(r >> 4, m >> 5);
        let sw = m & SW & side::<RULE>(l >> 3, m >> 4);
        masks[c] = MaybeUninit::new((m & (E | S) | se | sw | l & W_OF_NEXT | carry[c]) & keep);
        // The reverse of the south-east move from (c − 1, r): sides (c, r) and (c − 1, r + 1);
        // of the south-west move from (c + 1, r): sides (c, r) and (c + 1, r + 1).
        let nw = l & NW_OF_BELOW_RIGHT & side::<RULE>(m >> 2, l >> 3);
        let ne = r & NE_OF_BELOW_LEFT & side::<RULE>(m >> 1, r >> 2);
        carry[c] = m & N_OF_BELOW | nw | ne;
    }
}

/// Writes the masks of the eight-neighbour (or, with `keep = 0xF`, four-neighbour) moves into
/// `masks` (one per cell, every one written: the caller need not initialise them) under the
/// slope rule `limit`, and returns the range of the free heights; the cost function's own test
/// is the caller's. `finite_is_free`: as [`Row::load`].
///
/// The loops run as a copy compiled for AVX2 (eight `f32` or sixteen `u16` lanes per
/// instruction) where the processor has it, else as the baseline copy (SSE2 on x86-64). Both
/// are the same IEEE operations on the same lanes (subtract, absolute value, compare, select;
/// no fused multiply-add, no reordered reduction), so they write the same bits.
pub(super) fn eight(
    grid: &Grid<'_>,
    rule: (SlopeLimit, f64),
    corners: Corners,
    keep: u16,
    finite_is_free: bool,
    masks: &mut [MaybeUninit<u16>],
) -> Range {
    #[cfg(target_arch = "x86_64")]
    if isa::avx2() {
        // SAFETY: `isa::avx2` has just seen AVX2 on this processor (`is_x86_feature_detected!`),
        // the one feature `eight_avx2` is compiled for.
        return unsafe { eight_avx2(grid, rule, corners, keep, finite_is_free, masks) };
    }
    isa::note_baseline();
    eight_rows(grid, rule, corners, keep, finite_is_free, masks)
}

/// [`eight`] compiled for AVX2.
///
/// # Safety
/// The processor must have AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn eight_avx2(
    grid: &Grid<'_>,
    rule: (SlopeLimit, f64),
    corners: Corners,
    keep: u16,
    finite_is_free: bool,
    masks: &mut [MaybeUninit<u16>],
) -> Range {
    debug_assert!(is_x86_feature_detected!("avx2"));
    isa::note_avx2();
    eight_rows(grid, rule, corners, keep, finite_is_free, masks)
}

/// The body of [`eight`], compiled into each instruction-set copy.
#[inline(always)]
#[allow(clippy::inline_always)]
fn eight_rows(
    grid: &Grid<'_>,
    (limit, vs): (SlopeLimit, f64),
    corners: Corners,
    keep: u16,
    finite_is_free: bool,
    masks: &mut [MaybeUninit<u16>],
) -> Range {
    let (w, h) = (grid.width, grid.height);
    debug_assert_eq!(masks.len(), w * h);
    let (mut above, mut below) = (Row::new(w), Row::new(w));
    let mut range = Columns::new(w);
    below.load(grid, 0, finite_is_free, &mut range);
    let mut words = vec![0u16; w + 2];
    let mut carry = vec![0u16; w];
    for r in 0..h {
        std::mem::swap(&mut above, &mut below);
        below.load(grid, r + 1, finite_is_free, &mut range);
        let rules = Rules::of(grid, r, limit, vs);
        let decided = rules
            .single
            .is_some_and(|t| pairs_single(&above, &below, &t, &mut words));
        if !decided {
            pairs_double(&above, &below, &rules, &mut words);
        }
        let row = &mut masks[r * w..][..w];
        match corners {
            Corners::Ignore => gather::<SIDES_IGNORED>(&words, keep, &mut carry, row),
            Corners::NoCutting => gather::<SIDES_BOTH>(&words, keep, &mut carry, row),
            Corners::AllowCutting => gather::<SIDES_EITHER>(&words, keep, &mut carry, row),
        }
    }
    range.range()
}
