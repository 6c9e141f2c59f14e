//! Numeric helpers shared by the cost functions: the slope range a limit allows, and the least
//! and largest value of a cost per metre over a slope interval.

use crate::cost::SlopeLimit;

/// Relative safety margin applied to numerically located extrema, so that a bound found by
/// search stays on the safe side of the true extremum despite rounding.
pub(crate) const MARGIN: f64 = 1e-9;

/// The slopes `[−max_down, max_up]` a limit allows (either end may be infinite).
#[inline]
pub(crate) fn slope_range(limit: SlopeLimit) -> (f64, f64) {
    (-limit.max_down, limit.max_up)
}

/// The slopes `[−descent/ds, climb/ds]` of a move of length `ds`.
#[inline]
pub(crate) fn move_range(ds: f64, climb: f64, descent: f64) -> (f64, f64) {
    (-descent / ds, climb / ds)
}

/// The least value of `f` on `[lo, hi]` (finite), located by a dense scan refined by golden
/// section around the best sample, lowered by [`MARGIN`]. Exact for the smooth functions of
/// this module, whose extrema are isolated and far wider than the scan step.
pub(crate) fn minimise(f: impl Fn(f64) -> f64, lo: f64, hi: f64) -> f64 {
    let best = scan(&f, lo, hi, |a, b| a < b);
    best * (1.0 - MARGIN)
}

/// The largest value of `f` on `[lo, hi]` (finite), raised by [`MARGIN`].
pub(crate) fn maximise(f: impl Fn(f64) -> f64, lo: f64, hi: f64) -> f64 {
    let best = scan(&f, lo, hi, |a, b| a > b);
    best * (1.0 + MARGIN)
}

/// The best value of `f` under `better`, over the ends, 4096 samples and a golden-section
/// refinement of the best sample's bracket.
fn scan(f: &impl Fn(f64) -> f64, lo: f64, hi: f64, better: impl Fn(f64, f64) -> bool) -> f64 {
    const N: u32 = 4096;
    if hi <= lo {
        return f(lo);
    }
    let step = (hi - lo) / f64::from(N);
    let at = |i: u32| if i == N { hi } else { lo + step * f64::from(i) };
    let (mut best_i, mut best) = (0, f(lo));
    for i in 1..=N {
        let v = f(at(i));
        if better(v, best) {
            (best_i, best) = (i, v);
        }
    }
    let (mut a, mut b) = (at(best_i.saturating_sub(1)), at((best_i + 1).min(N)));
    let g = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..100 {
        let (x1, x2) = (b - g * (b - a), a + g * (b - a));
        let (v1, v2) = (f(x1), f(x2));
        for v in [v1, v2] {
            if better(v, best) {
                best = v;
            }
        }
        if better(v1, v2) {
            b = x2;
        } else {
            a = x1;
        }
    }
    best
}

/// The root of an increasing function `g` on `[lo, hi]`, clamped to the interval: the point
/// where a convex function with derivative `g` is least.
pub(crate) fn increasing_root(g: impl Fn(f64) -> f64, lo: f64, hi: f64) -> f64 {
    if g(lo) >= 0.0 {
        return lo;
    }
    if g(hi) <= 0.0 {
        return hi;
    }
    let (mut a, mut b) = (lo, hi);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if m <= a || m >= b {
            break;
        }
        if g(m) < 0.0 {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

/// Horner evaluation of `c[0] + c[1]·x + c[2]·x² + …`.
#[inline]
pub(crate) fn poly(c: &[f64], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &k| acc * x + k)
}

/// The largest of the values (NaN-free input).
pub(crate) fn max_of(values: &[f64]) -> f64 {
    values.iter().copied().fold(f64::NEG_INFINITY, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[allow(clippy::float_cmp)] // exact by construction
    fn extrema_of_a_parabola() {
        let f = |x: f64| (x - 0.3) * (x - 0.3) + 2.0;
        let lo = minimise(f, -1.0, 1.0);
        assert!(lo <= 2.0 && lo > 2.0 - 1e-8, "{lo}");
        let hi = maximise(f, -1.0, 1.0);
        assert!(hi >= f(-1.0) && hi < f(-1.0) + 1e-8, "{hi}");
        assert!((increasing_root(|x| 2.0 * (x - 0.3), -1.0, 1.0) - 0.3).abs() < 1e-12);
        assert_eq!(increasing_root(|x| x - 5.0, -1.0, 1.0), 1.0);
        assert_eq!(poly(&[1.0, 2.0, 3.0], 2.0), 17.0);
    }
}
