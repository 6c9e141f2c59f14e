//! Seeded, generated terrain for benchmarks and scale tests.
//!
//! Every raster made here is labelled *generated* wherever it is reported. The relief is fractal
//! (diamond-square midpoint displacement, whose spectrum falls off roughly as 1/f²), the lowest
//! cells become lakes (nodata, hence obstacles), and the cell size is chosen so that the slope
//! limit forbids a chosen share of the orthogonal moves.

use lstar_core::rng::SplitMix64;
use lstar_terrain::{GeoTransform, Raster};

/// Parameters of a generated DEM.
#[derive(Clone, Copy, Debug)]
pub struct FractalSpec {
    /// Columns.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// Seed of the generator.
    pub seed: u64,
    /// Roughness in (0, 1): the factor the displacement shrinks by per octave (0.5 ≈ 1/f²).
    pub persistence: f64,
    /// Share of cells, the lowest, that become lakes (obstacles).
    pub lake_share: f64,
    /// Share of orthogonal moves whose slope should exceed `slope_limit`.
    pub steep_share: f64,
    /// The slope limit the cell size is tuned against.
    pub slope_limit: f64,
}

impl FractalSpec {
    /// A square DEM of `side` cells with the benchmark defaults: 2 % lakes, 3 % of moves steeper
    /// than 0.85.
    #[must_use]
    pub fn square(side: usize, seed: u64) -> Self {
        Self {
            width: side,
            height: side,
            seed,
            persistence: 0.5,
            lake_share: 0.02,
            steep_share: 0.03,
            slope_limit: 0.85,
        }
    }
}

/// Makes a fractal DEM: heights in metres (f32, NaN for lakes), a square metric cell size chosen
/// so that `steep_share` of orthogonal moves are steeper than `slope_limit`.
///
/// # Errors
/// A message if the raster cannot be built (too many cells).
pub fn fractal(spec: &FractalSpec) -> Result<Raster<f32>, String> {
    let side = spec.width.max(spec.height).max(2);
    let n = (side - 1).next_power_of_two();
    let stride = n + 1;
    let z = diamond_square(n, spec.persistence, spec.seed);
    let (w, h) = (spec.width, spec.height);
    let mut heights = Vec::with_capacity(w * h);
    for r in 0..h {
        heights.extend_from_slice(&z[r * stride..r * stride + w]);
    }
    drop(z);
    stretch_to_metres(&mut heights);
    let cell = cell_size_for(
        &heights,
        w,
        h,
        spec.steep_share,
        spec.slope_limit,
        spec.seed,
    );
    let lake_level = quantile_sample(&heights, spec.lake_share, spec.seed ^ 0x5eed);
    if spec.lake_share > 0.0 {
        for v in &mut heights {
            if *v <= lake_level {
                *v = f32::NAN;
            }
        }
    }
    Raster::new(w, h, heights)
        .and_then(|r| r.with_geotransform(GeoTransform::unit(cell)))
        .map_err(|e| e.to_string())
}

/// The diamond-square relief on an `(n + 1) x (n + 1)` grid (`n` a power of two), row-major:
/// the amplitude of the random offsets shrinks by `persistence` per level.
fn diamond_square(n: usize, persistence: f64, seed: u64) -> Vec<f32> {
    let stride = n + 1;
    let mut z = vec![0.0f32; stride * stride];
    let mut rng = SplitMix64::new(seed);
    let mut amplitude = 1.0f64;
    #[allow(clippy::cast_possible_truncation)]
    let jitter = |rng: &mut SplitMix64, a: f64| ((rng.next_f64() * 2.0 - 1.0) * a) as f32;
    for &(r, c) in &[(0, 0), (0, n), (n, 0), (n, n)] {
        z[r * stride + c] = jitter(&mut rng, amplitude);
    }
    let mut step = n;
    while step > 1 {
        let half = step / 2;
        // Diamond step: centre of each square.
        for r in (half..n).step_by(step) {
            for c in (half..n).step_by(step) {
                let avg = (z[(r - half) * stride + c - half]
                    + z[(r - half) * stride + c + half]
                    + z[(r + half) * stride + c - half]
                    + z[(r + half) * stride + c + half])
                    / 4.0;
                z[r * stride + c] = avg + jitter(&mut rng, amplitude);
            }
        }
        // Square step: edge midpoints.
        for r in (0..=n).step_by(half) {
            let start = if (r / half) % 2 == 0 { half } else { 0 };
            for c in (start..=n).step_by(step) {
                z[r * stride + c] = edge_mean(&z, n, r, c, half) + jitter(&mut rng, amplitude);
            }
        }
        amplitude *= persistence;
        step = half;
    }
    z
}

/// The mean of the up to four grid points `half` away from `(r, c)` along the axes.
fn edge_mean(z: &[f32], n: usize, r: usize, c: usize, half: usize) -> f32 {
    let stride = n + 1;
    let mut sum = 0.0f32;
    let mut count = 0.0f32;
    if r >= half {
        sum += z[(r - half) * stride + c];
        count += 1.0;
    }
    if r + half <= n {
        sum += z[(r + half) * stride + c];
        count += 1.0;
    }
    if c >= half {
        sum += z[r * stride + c - half];
        count += 1.0;
    }
    if c + half <= n {
        sum += z[r * stride + c + half];
        count += 1.0;
    }
    sum / count
}

/// Maps the relief linearly to 0..2000 m.
fn stretch_to_metres(heights: &mut [f32]) {
    let (lo, hi) = heights
        .iter()
        .fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
    let scale = 2000.0 / (hi - lo).max(f32::EPSILON);
    for v in heights {
        *v = (*v - lo) * scale;
    }
}

/// The cell size at which `share` of sampled orthogonal steps have `|dh|/cell > limit`.
fn cell_size_for(heights: &[f32], w: usize, h: usize, share: f64, limit: f64, seed: u64) -> f64 {
    let mut rng = SplitMix64::new(seed ^ 0xce11);
    let samples = 200_000.min(w * h);
    let mut dh: Vec<f32> = Vec::with_capacity(samples);
    for _ in 0..samples {
        #[allow(clippy::cast_possible_truncation)]
        let (c, r) = (rng.below(w as u64) as usize, rng.below(h as u64) as usize);
        let here = heights[r * w + c];
        if c + 1 < w {
            dh.push((heights[r * w + c + 1] - here).abs());
        }
        if r + 1 < h {
            dh.push((heights[(r + 1) * w + c] - here).abs());
        }
    }
    if dh.is_empty() {
        return 1.0;
    }
    dh.sort_unstable_by(f32::total_cmp);
    #[allow(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        clippy::cast_precision_loss
    )]
    let idx = (((1.0 - share) * dh.len() as f64) as usize).min(dh.len() - 1);
    let cell = f64::from(dh[idx]) / limit;
    if cell.is_finite() && cell > 0.0 {
        cell
    } else {
        1.0
    }
}

/// The `q` quantile of a random sample of the finite values.
fn quantile_sample(values: &[f32], q: f64, seed: u64) -> f32 {
    let mut rng = SplitMix64::new(seed);
    let mut sample: Vec<f32> = (0..100_000.min(values.len()))
        .map(|_| {
            #[allow(clippy::cast_possible_truncation)]
            let i = rng.below(values.len() as u64) as usize;
            values[i]
        })
        .collect();
    sample.sort_unstable_by(f32::total_cmp);
    #[allow(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        clippy::cast_precision_loss
    )]
    let idx = ((q * sample.len() as f64) as usize).min(sample.len().saturating_sub(1));
    sample.get(idx).copied().unwrap_or(f32::NEG_INFINITY)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fractal_is_reproducible_and_tuned() {
        let spec = FractalSpec::square(200, 7);
        let a = fractal(&spec).unwrap();
        let b = fractal(&spec).unwrap();
        assert_eq!(a.width(), 200);
        assert!(a
            .data()
            .iter()
            .zip(b.data())
            .all(|(x, y)| x.to_bits() == y.to_bits()));
        let other = fractal(&FractalSpec::square(200, 8)).unwrap();
        assert_ne!(a.data(), other.data());
        // Lakes cover about 2 % of the cells.
        let lakes = a.data().iter().filter(|v| v.is_nan()).count();
        assert!(
            (1..=3 * 200 * 200 / 100).contains(&lakes),
            "{lakes} lake cells"
        );
        // About 3 % of orthogonal moves between dry cells are steeper than 0.85.
        let cell = a.geotransform.pixel_x;
        let (mut steep, mut total) = (0usize, 0usize);
        for r in 0..200 {
            for c in 0..199 {
                let (p, q) = (a.data()[r * 200 + c], a.data()[r * 200 + c + 1]);
                if p.is_finite() && q.is_finite() {
                    total += 1;
                    steep += usize::from(f64::from((p - q).abs()) / cell > 0.85);
                }
            }
        }
        #[allow(clippy::cast_precision_loss)]
        let share = steep as f64 / total as f64;
        assert!((0.005..0.08).contains(&share), "steep share {share}");
    }
}
