//! The map background: one colour per cell (hillshaded hypsometric tint, or free/blocked for
//! obstacle grids, with the search's tints), resampled to the picture's scale: bilinear when
//! enlarging terrain, nearest (crisp cells) when enlarging obstacle grids, an area average when
//! shrinking.

use super::paint::{mix, Canvas, Rgb};
use super::{RenderInput, RenderOptions, Style};
use crate::util::f64_of;

pub(super) const FREE: Rgb = [242.0, 239.0, 230.0];
pub(super) const BLOCKED: Rgb = [52.0, 54.0, 62.0];
pub(super) const NODATA: Rgb = [44.0, 48.0, 58.0];
pub(super) const EXPANDED: Rgb = [40.0, 140.0, 235.0];
pub(super) const UNREACHABLE: Rgb = [190.0, 40.0, 150.0];
/// The expanded tint over a free cell, for the legend.
pub(super) const EXPANDED_SWATCH: Rgb = [151.0, 194.0, 232.0];
/// The shut-out tint over a free cell, for the legend.
pub(super) const UNREACHABLE_SWATCH: Rgb = [213.0, 130.0, 186.0];

/// The elevation colour ramp, `t` = 0 lowest to 1 highest: green lowlands, tan, brown, white
/// peaks.
#[must_use]
pub fn elevation_ramp(t: f32) -> Rgb {
    const STOPS: [(f32, Rgb); 6] = [
        (0.0, [70.0, 120.0, 80.0]),
        (0.2, [120.0, 160.0, 95.0]),
        (0.45, [205.0, 195.0, 135.0]),
        (0.7, [170.0, 125.0, 85.0]),
        (0.88, [150.0, 130.0, 120.0]),
        (1.0, [250.0, 250.0, 250.0]),
    ];
    let t = t.clamp(0.0, 1.0);
    for w in STOPS.windows(2) {
        let ((t0, c0), (t1, c1)) = (w[0], w[1]);
        if t <= t1 {
            return mix(c0, c1, (t - t0) / (t1 - t0));
        }
    }
    STOPS[STOPS.len() - 1].1
}

/// The cell colours and what the legend must explain.
pub(super) struct Cells {
    pub colours: Vec<Rgb>,
    /// Drawn as free/blocked cells rather than terrain.
    pub obstacles: bool,
    /// Lowest and highest finite value.
    pub range: Option<(f32, f32)>,
    pub has_nodata: bool,
    /// How many cells are tinted as expanded.
    pub expanded: usize,
    /// How many cells are tinted as shut out.
    pub unreachable: usize,
}

fn flag(mask: Option<&[bool]>, i: usize) -> bool {
    mask.and_then(|m| m.get(i)).copied().unwrap_or(false)
}

/// Cell size in the units of z (metres for geographic rasters, by the central latitude; dx kept
/// above 1 % of dy near the poles).
pub(super) fn cell_metres(input: &RenderInput<'_>) -> (f64, f64) {
    let r = input.raster;
    let (dx, dy) = r.metric_cell_size(f64_of(r.height()) / 2.0);
    (dx.max(0.01 * dy), dy)
}

/// Hillshade (Horn's method, light from azimuth 315°, altitude 45°) of cell (`col`, `row`), in
/// 0–1; nodata neighbours count as the centre's height.
#[allow(
    clippy::cast_possible_wrap,
    clippy::cast_sign_loss,
    clippy::many_single_char_names
)]
pub(super) fn shade(
    z: &[f32],
    w: usize,
    h: usize,
    (col, row): (usize, usize),
    (dx, dy): (f32, f32),
) -> f32 {
    let v = z[row * w + col];
    let n = |a: isize, b: isize| {
        let c = (col as isize + a).clamp(0, w as isize - 1) as usize;
        let r = (row as isize + b).clamp(0, h as isize - 1) as usize;
        let u = z[r * w + c];
        if u.is_finite() {
            u
        } else {
            v
        }
    };
    let dzdx = ((n(1, -1) + 2.0 * n(1, 0) + n(1, 1)) - (n(-1, -1) + 2.0 * n(-1, 0) + n(-1, 1)))
        / (8.0 * dx);
    let dzdy = ((n(-1, 1) + 2.0 * n(0, 1) + n(1, 1)) - (n(-1, -1) + 2.0 * n(0, -1) + n(1, -1)))
        / (8.0 * dy);
    let (az, alt) = (315f32.to_radians(), 45f32.to_radians());
    let slope = dzdx.hypot(dzdy).atan();
    let aspect = dzdy.atan2(-dzdx);
    (alt.sin() * slope.cos()
        + alt.cos() * slope.sin() * (az - std::f32::consts::FRAC_PI_2 - aspect).cos())
    .clamp(0.0, 1.0)
}

/// Colour of every cell, before scaling.
#[allow(clippy::cast_possible_truncation)]
pub(super) fn cell_colours(input: &RenderInput<'_>, opts: &RenderOptions) -> Cells {
    let r = input.raster;
    let (w, h) = (r.width(), r.height());
    let z = r.data();
    let (mut lo, mut hi) = (f32::INFINITY, f32::NEG_INFINITY);
    for &v in z.iter().filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    let obstacles = match opts.style {
        Style::Obstacles => true,
        Style::Terrain => false,
        Style::Auto => hi.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater),
    };
    let (dx, dy) = cell_metres(input);
    let zf = opts.z_factor.max(1e-9);
    let d = ((dx / zf) as f32, (dy / zf) as f32);
    let span = (hi - lo).max(f32::EPSILON);
    let mut cells = Cells {
        colours: Vec::with_capacity(w * h),
        obstacles,
        range: (lo <= hi).then_some((lo, hi)),
        has_nodata: false,
        expanded: 0,
        unreachable: 0,
    };
    for (i, &v) in z.iter().enumerate() {
        let mut colour = match (v.is_finite(), obstacles) {
            (false, true) => BLOCKED,
            (false, false) => NODATA,
            (true, true) => FREE,
            (true, false) => {
                let k = 0.35 + 0.85 * shade(z, w, h, (i % w, i / w), d);
                elevation_ramp((v - lo) / span).map(|c| (c * k).min(255.0))
            }
        };
        cells.has_nodata |= !v.is_finite();
        if flag(input.unreachable, i) {
            colour = mix(colour, UNREACHABLE, 0.55);
            cells.unreachable += 1;
        }
        if flag(input.expanded, i) {
            colour = mix(colour, EXPANDED, if obstacles { 0.45 } else { 0.4 });
            cells.expanded += 1;
        }
        cells.colours.push(colour);
    }
    cells
}

/// The cells resampled to `ow × oh` pixels at `scale` pixels per cell.
#[allow(
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    clippy::cast_precision_loss
)]
pub(super) fn resample(
    cells: &Cells,
    (w, h): (usize, usize),
    (ow, oh): (usize, usize),
    scale: f32,
) -> Canvas {
    let c = &cells.colours;
    let mut out = Canvas::new(ow, oh, [0.0; 3]);
    if scale < 1.0 {
        // Area average: every cell adds to the pixel its centre falls in.
        let mut count = vec![0u32; ow * oh];
        for row in 0..h {
            let y = (((row as f32 + 0.5) * scale) as usize).min(oh - 1);
            for col in 0..w {
                let x = (((col as f32 + 0.5) * scale) as usize).min(ow - 1);
                let p = &mut out.px[y * ow + x];
                let v = c[row * w + col];
                *p = [p[0] + v[0], p[1] + v[1], p[2] + v[2]];
                count[y * ow + x] += 1;
            }
        }
        for (p, &n) in out.px.iter_mut().zip(&count) {
            let n = n.max(1) as f32;
            *p = p.map(|v| v / n);
        }
        return out;
    }
    let grid = cells.obstacles && scale >= 8.0;
    for y in 0..oh {
        let v = ((y as f32 + 0.5) / scale - 0.5).clamp(0.0, (h - 1) as f32);
        for x in 0..ow {
            let u = ((x as f32 + 0.5) / scale - 0.5).clamp(0.0, (w - 1) as f32);
            out.px[y * ow + x] = if cells.obstacles {
                let (col, row) = ((x as f32 / scale) as usize, (y as f32 / scale) as usize);
                let mut p = c[row.min(h - 1) * w + col.min(w - 1)];
                let edge = |k: usize| ((k as f32 / scale).fract() * scale) < 1.0;
                if grid && (edge(x) || edge(y)) {
                    p = mix(p, [0.0; 3], 0.12);
                }
                p
            } else {
                bilinear(c, w, h, u, v)
            };
        }
    }
    out
}

#[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
fn bilinear(c: &[Rgb], w: usize, h: usize, u: f32, v: f32) -> Rgb {
    let (c0, r0) = (u as usize, v as usize);
    let (c1, r1) = ((c0 + 1).min(w - 1), (r0 + 1).min(h - 1));
    let (fu, fv) = (u - c0 as f32, v - r0 as f32);
    let top = mix(c[r0 * w + c0], c[r0 * w + c1], fu);
    let bottom = mix(c[r1 * w + c0], c[r1 * w + c1], fu);
    mix(top, bottom, fv)
}
