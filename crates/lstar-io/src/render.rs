//! Pictures of a planned path: PNG and SVG.
//!
//! The background is the terrain, hillshaded (light from the north-west) over a hypsometric tint
//! (green lowlands → tan → brown → white peaks), or, for obstacle grids such as Moving AI maps
//! (every valid cell the same height), light free cells and dark blocked ones. Nodata is dark
//! slate. Cells the search expanded are tinted blue; cells the slope rule makes unreachable are
//! tinted magenta. The path is a thick gold line with a dark casing, a green start disc and a red
//! goal disc.
//!
//! Rasters larger than [`RenderOptions::max_side`] are downsampled by an integer box filter;
//! small ones are upscaled by an integer factor (with faint cell borders) up to about
//! [`RenderOptions::min_side`] pixels, so a 4 × 4 grid is readable.

use std::fmt::Write as _;
use std::path::Path;

use lstar_terrain::Raster;

use crate::error::NO_PATH;
use crate::util::{f64_of, write_file};
use crate::IoError;

/// What to draw.
#[derive(Clone, Copy, Debug)]
pub struct RenderInput<'a> {
    /// The terrain (NaN = nodata / obstacle).
    pub raster: &'a Raster<f32>,
    /// The path cells (col, row), start first; may be empty.
    pub path: &'a [(usize, usize)],
    /// Cells the search expanded, one flag per raster cell (row-major).
    pub expanded: Option<&'a [bool]>,
    /// Cells unreachable under the slope rule, one flag per raster cell.
    pub unreachable: Option<&'a [bool]>,
}

impl<'a> RenderInput<'a> {
    /// Just the terrain.
    #[must_use]
    pub fn new(raster: &'a Raster<f32>) -> Self {
        Self {
            raster,
            path: &[],
            expanded: None,
            unreachable: None,
        }
    }
}

/// How the background is coloured.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Style {
    /// Obstacle map if every finite cell has the same value, else terrain.
    #[default]
    Auto,
    /// Hillshaded elevation.
    Terrain,
    /// Free (light) and blocked (dark) cells.
    Obstacles,
}

/// Picture size and style.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderOptions {
    /// Largest side in pixels; bigger rasters are box-filtered down. Default 2048.
    pub max_side: u32,
    /// Small rasters are upscaled by an integer factor towards this side. Default 512.
    pub min_side: u32,
    /// Background style.
    pub style: Style,
    /// Vertical exaggeration of the hillshade. Default 1.
    pub z_factor: f64,
}

impl Default for RenderOptions {
    fn default() -> Self {
        Self {
            max_side: 2048,
            min_side: 512,
            style: Style::Auto,
            z_factor: 1.0,
        }
    }
}

/// An RGB picture.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Row-major RGB bytes.
    pub rgb: Vec<u8>,
}

type Rgb = [f32; 3];

const FREE: Rgb = [242.0, 239.0, 230.0];
const BLOCKED: Rgb = [52.0, 54.0, 62.0];
const NODATA: Rgb = [44.0, 48.0, 58.0];
const EXPANDED: Rgb = [40.0, 140.0, 235.0];
const UNREACHABLE: Rgb = [190.0, 40.0, 150.0];
const CASING: Rgb = [25.0, 22.0, 20.0];
const PATH: Rgb = [255.0, 204.0, 0.0];
const START: Rgb = [30.0, 190.0, 80.0];
const GOAL: Rgb = [230.0, 45.0, 45.0];
const WHITE: Rgb = [255.0, 255.0, 255.0];

fn mix(a: Rgb, b: Rgb, t: f32) -> Rgb {
    [
        a[0] + (b[0] - a[0]) * t,
        a[1] + (b[1] - a[1]) * t,
        a[2] + (b[2] - a[2]) * t,
    ]
}

fn ramp(t: f32) -> Rgb {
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

/// Colour of every cell, before scaling.
#[allow(clippy::cast_possible_truncation, clippy::cast_possible_wrap)]
fn cell_colours(input: &RenderInput<'_>, opts: &RenderOptions) -> Vec<Rgb> {
    let r = input.raster;
    let (w, h) = (r.width(), r.height());
    let z = r.data();
    let (mut lo, mut hi) = (f32::INFINITY, f32::NEG_INFINITY);
    for &v in z {
        if v.is_finite() {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    let obstacles = match opts.style {
        Style::Obstacles => true,
        Style::Terrain => false,
        Style::Auto => hi.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater),
    };
    // Cell size in the units of z (metres for geographic rasters, by the central latitude;
    // kept above 1 % of dy near the poles).
    let (dx, dy) = r.metric_cell_size(f64_of(h) / 2.0);
    let dx = dx.max(0.01 * dy);
    let (dx, dy) = (
        (dx / opts.z_factor.max(1e-9)) as f32,
        (dy / opts.z_factor.max(1e-9)) as f32,
    );
    let span = (hi - lo).max(f32::EPSILON);
    // Light from azimuth 315°, altitude 45°.
    let (az, alt) = (315f32.to_radians(), 45f32.to_radians());
    let at = |c: isize, rr: isize, centre: f32| -> f32 {
        let c = c.clamp(0, w as isize - 1) as usize;
        let rr = rr.clamp(0, h as isize - 1) as usize;
        let v = z[rr * w + c];
        if v.is_finite() {
            v
        } else {
            centre
        }
    };
    let mut out = Vec::with_capacity(w * h);
    for row in 0..h {
        for col in 0..w {
            let i = row * w + col;
            let v = z[i];
            let mut colour = if !v.is_finite() {
                if obstacles {
                    BLOCKED
                } else {
                    NODATA
                }
            } else if obstacles {
                FREE
            } else {
                let (c, rr) = (col as isize, row as isize);
                // Horn's method.
                let n = |a: isize, b: isize| at(c + a, rr + b, v);
                let dzdx = ((n(1, -1) + 2.0 * n(1, 0) + n(1, 1))
                    - (n(-1, -1) + 2.0 * n(-1, 0) + n(-1, 1)))
                    / (8.0 * dx);
                let dzdy = ((n(-1, 1) + 2.0 * n(0, 1) + n(1, 1))
                    - (n(-1, -1) + 2.0 * n(0, -1) + n(1, -1)))
                    / (8.0 * dy);
                let slope = dzdx.hypot(dzdy).atan();
                let aspect = dzdy.atan2(-dzdx);
                let shade = (alt.sin() * slope.cos()
                    + alt.cos() * slope.sin() * (az - std::f32::consts::FRAC_PI_2 - aspect).cos())
                .clamp(0.0, 1.0);
                let base = ramp((v - lo) / span);
                let k = 0.35 + 0.85 * shade;
                [
                    (base[0] * k).min(255.0),
                    (base[1] * k).min(255.0),
                    (base[2] * k).min(255.0),
                ]
            };
            if input
                .unreachable
                .and_then(|u| u.get(i))
                .copied()
                .unwrap_or(false)
            {
                colour = mix(colour, UNREACHABLE, 0.55);
            }
            if input
                .expanded
                .and_then(|e| e.get(i))
                .copied()
                .unwrap_or(false)
            {
                colour = mix(colour, EXPANDED, if obstacles { 0.45 } else { 0.4 });
            }
            out.push(colour);
        }
    }
    out
}

/// Output size and cells-to-pixels scale.
fn layout(w: usize, h: usize, opts: &RenderOptions) -> (usize, usize, usize, usize) {
    let side = w.max(h);
    let max_side = (opts.max_side.max(16)) as usize;
    if side > max_side {
        let k = side.div_ceil(max_side);
        (w.div_ceil(k), h.div_ceil(k), 1, k)
    } else {
        let u = (opts.min_side as usize / side).clamp(1, 128);
        (w * u, h * u, u, 1)
    }
}

fn check(input: &RenderInput<'_>) -> Result<(), IoError> {
    let r = input.raster;
    for (name, mask) in [
        ("expanded", input.expanded),
        ("unreachable", input.unreachable),
    ] {
        if let Some(m) = mask {
            if m.len() != r.len() {
                return Err(IoError::invalid(format!(
                    "{name} mask has {} flags for {} cells",
                    m.len(),
                    r.len()
                )));
            }
        }
    }
    if let Some(&(c, rr)) = input
        .path
        .iter()
        .find(|&&(c, rr)| c >= r.width() || rr >= r.height())
    {
        return Err(IoError::invalid(format!(
            "path cell ({c}, {rr}) is outside the {} x {} raster",
            r.width(),
            r.height()
        )));
    }
    Ok(())
}

struct Canvas {
    w: usize,
    h: usize,
    px: Vec<Rgb>,
}

impl Canvas {
    /// Blends `colour` where coverage > 0.
    fn blend(&mut self, coverage: &[f32], colour: Rgb) {
        for (p, &a) in self.px.iter_mut().zip(coverage) {
            if a > 0.0 {
                *p = mix(*p, colour, a.min(1.0));
            }
        }
    }

    /// Coverage of a round-capped polyline of radius `rad`.
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    fn stroke(&self, pts: &[(f32, f32)], rad: f32) -> Vec<f32> {
        let mut cov = vec![0f32; self.w * self.h];
        let segs: Vec<((f32, f32), (f32, f32))> = if pts.len() == 1 {
            vec![(pts[0], pts[0])]
        } else {
            pts.windows(2).map(|s| (s[0], s[1])).collect()
        };
        for (a, b) in segs {
            let x0 = (a.0.min(b.0) - rad - 1.0).max(0.0) as usize;
            let x1 = ((a.0.max(b.0) + rad + 1.0).max(0.0) as usize).min(self.w.saturating_sub(1));
            let y0 = (a.1.min(b.1) - rad - 1.0).max(0.0) as usize;
            let y1 = ((a.1.max(b.1) + rad + 1.0).max(0.0) as usize).min(self.h.saturating_sub(1));
            let (vx, vy) = (b.0 - a.0, b.1 - a.1);
            let len2 = vx * vx + vy * vy;
            for y in y0..=y1 {
                for x in x0..=x1 {
                    let (px, py) = (x as f32 + 0.5, y as f32 + 0.5);
                    let t = if len2 > 0.0 {
                        (((px - a.0) * vx + (py - a.1) * vy) / len2).clamp(0.0, 1.0)
                    } else {
                        0.0
                    };
                    let d = (px - a.0 - t * vx).hypot(py - a.1 - t * vy);
                    let c = (rad + 0.5 - d).clamp(0.0, 1.0);
                    let slot = &mut cov[y * self.w + x];
                    if c > *slot {
                        *slot = c;
                    }
                }
            }
        }
        cov
    }

    fn disc(&mut self, centre: (f32, f32), rad: f32, colour: Rgb) {
        let cov = self.stroke(&[centre], rad);
        self.blend(&cov, colour);
    }
}

/// Geometry shared by the PNG and SVG renderers.
struct Frame {
    width: usize,
    height: usize,
    /// Pixels per cell.
    scale: f32,
    /// Path radius, casing radius, marker radius.
    radii: (f32, f32, f32),
}

#[allow(clippy::cast_precision_loss)]
fn frame(input: &RenderInput<'_>, opts: &RenderOptions) -> Frame {
    let (w, h) = (input.raster.width(), input.raster.height());
    let (ow, oh, up, down) = layout(w, h, opts);
    let scale = up as f32 / down as f32;
    let big = ow.max(oh) as f32;
    let mut rad = (big / 320.0).max(1.6).max(scale * 0.07);
    if scale >= 3.0 {
        rad = rad.min(scale * 0.2).max(1.6);
    }
    let casing = rad + (rad * 0.6).max(1.2);
    let marker = (casing * 2.0).max(4.0).min(big / 12.0).max(casing + 1.0);
    Frame {
        width: ow,
        height: oh,
        scale,
        radii: (rad, casing, marker),
    }
}

#[allow(clippy::cast_precision_loss)]
fn path_points(input: &RenderInput<'_>, f: &Frame) -> Vec<(f32, f32)> {
    input
        .path
        .iter()
        .map(|&(c, r)| ((c as f32 + 0.5) * f.scale, (r as f32 + 0.5) * f.scale))
        .collect()
}

/// The background (terrain, tints) at output size, without the path.
#[allow(clippy::cast_precision_loss)]
fn background(input: &RenderInput<'_>, opts: &RenderOptions) -> Canvas {
    let (w, h) = (input.raster.width(), input.raster.height());
    let (ow, oh, up, down) = layout(w, h, opts);
    let cells = cell_colours(input, opts);
    let mut px = vec![[0f32; 3]; ow * oh];
    if down > 1 {
        let mut count = vec![0u32; ow * oh];
        for row in 0..h {
            let orow = row / down;
            for col in 0..w {
                let o = orow * ow + col / down;
                let c = cells[row * w + col];
                let p = &mut px[o];
                p[0] += c[0];
                p[1] += c[1];
                p[2] += c[2];
                count[o] += 1;
            }
        }
        for (p, &n) in px.iter_mut().zip(&count) {
            let n = n.max(1) as f32;
            *p = [p[0] / n, p[1] / n, p[2] / n];
        }
    } else {
        let grid = up >= 8;
        for y in 0..oh {
            for x in 0..ow {
                let mut c = cells[(y / up) * w + x / up];
                if grid && (x % up == 0 || y % up == 0) {
                    c = mix(c, [0.0, 0.0, 0.0], 0.12);
                }
                px[y * ow + x] = c;
            }
        }
    }
    Canvas { w: ow, h: oh, px }
}

fn draw_path(canvas: &mut Canvas, pts: &[(f32, f32)], f: &Frame) {
    let (rad, casing, marker) = f.radii;
    if pts.len() > 1 {
        let cov = canvas.stroke(pts, casing);
        canvas.blend(&cov, CASING);
        let cov = canvas.stroke(pts, rad);
        canvas.blend(&cov, PATH);
    }
    if let (Some(&s), Some(&g)) = (pts.first(), pts.last()) {
        for (p, colour) in [(s, START), (g, GOAL)] {
            canvas.disc(p, marker + 1.5, CASING);
            canvas.disc(p, marker, WHITE);
            canvas.disc(p, marker * 0.68, colour);
        }
    }
}

/// Renders the picture.
///
/// # Errors
/// [`IoError::InvalidInput`] if a mask has the wrong length or a path cell is outside the raster.
#[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
pub fn render_image(input: &RenderInput<'_>, opts: &RenderOptions) -> Result<Image, IoError> {
    check(input)?;
    let f = frame(input, opts);
    let mut canvas = background(input, opts);
    draw_path(&mut canvas, &path_points(input, &f), &f);
    Ok(to_image(&canvas))
}

#[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
fn to_image(c: &Canvas) -> Image {
    let rgb =
        c.px.iter()
            .flat_map(|p| p.map(|v| v.round().clamp(0.0, 255.0) as u8))
            .collect();
    Image {
        width: c.w as u32,
        height: c.h as u32,
        rgb,
    }
}

/// Encodes an image as PNG.
///
/// # Errors
/// [`IoError::Png`] if encoding fails.
pub fn encode_png(image: &Image) -> Result<Vec<u8>, IoError> {
    let png_err = |e: png::EncodingError| IoError::Png {
        path: NO_PATH.into(),
        message: e.to_string(),
    };
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, image.width, image.height);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_compression(png::Compression::Balanced);
        let mut writer = enc.write_header().map_err(png_err)?;
        writer.write_image_data(&image.rgb).map_err(png_err)?;
    }
    Ok(out)
}

/// Renders the picture as PNG bytes.
///
/// # Errors
/// As [`render_image`] and [`encode_png`].
pub fn render_png(input: &RenderInput<'_>, opts: &RenderOptions) -> Result<Vec<u8>, IoError> {
    encode_png(&render_image(input, opts)?)
}

/// Renders the picture to a PNG file.
///
/// # Errors
/// As [`render_png`], and [`IoError::Io`] if the file cannot be written.
pub fn write_png(
    file: &Path,
    input: &RenderInput<'_>,
    opts: &RenderOptions,
) -> Result<(), IoError> {
    let bytes = render_png(input, opts).map_err(|e| e.with_path(file))?;
    write_file(file, &bytes)
}

fn base64(data: &[u8]) -> String {
    const T: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(data.len().div_ceil(3) * 4);
    for chunk in data.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for (i, shift) in [18u32, 12, 6, 0].iter().enumerate() {
            if i <= chunk.len() {
                out.push(char::from(T[((n >> shift) & 63) as usize]));
            } else {
                out.push('=');
            }
        }
    }
    out
}

fn hex(c: Rgb) -> String {
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let b = c.map(|v| v.round().clamp(0.0, 255.0) as u8);
    format!("#{:02x}{:02x}{:02x}", b[0], b[1], b[2])
}

/// Renders an SVG: the background embedded as a base64 PNG `<image>`, the path as a vector
/// `<polyline>` (dark casing under a gold line), start and goal as circles, and a legend.
///
/// # Errors
/// As [`render_image`].
pub fn render_svg(input: &RenderInput<'_>, opts: &RenderOptions) -> Result<String, IoError> {
    check(input)?;
    let f = frame(input, opts);
    let bg = encode_png(&to_image(&background(input, opts)))?;
    let (w, h) = (f.width, f.height);
    let (rad, casing, marker) = f.radii;
    let mut s = String::new();
    let _ = writeln!(s, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" width="{w}" height="{h}" viewBox="0 0 {w} {h}">"#
    );
    let _ = writeln!(
        s,
        "  <title>lstar path ({} x {} cells)</title>",
        input.raster.width(),
        input.raster.height()
    );
    let _ = writeln!(
        s,
        r#"  <image x="0" y="0" width="{w}" height="{h}" style="image-rendering:pixelated" href="data:image/png;base64,{}" xlink:href="data:image/png;base64,{0}"/>"#,
        base64(&bg)
    );
    let pts = path_points(input, &f);
    if pts.len() > 1 {
        let list: Vec<String> = pts.iter().map(|(x, y)| format!("{x:.2},{y:.2}")).collect();
        let list = list.join(" ");
        for (colour, width) in [(CASING, casing * 2.0), (PATH, rad * 2.0)] {
            let _ = writeln!(
                s,
                r#"  <polyline points="{list}" fill="none" stroke="{}" stroke-width="{width:.2}" stroke-linejoin="round" stroke-linecap="round"/>"#,
                hex(colour)
            );
        }
    }
    if let (Some(&a), Some(&b)) = (pts.first(), pts.last()) {
        for ((x, y), colour, label) in [(a, START, "start"), (b, GOAL, "goal")] {
            let _ = writeln!(
                s,
                r#"  <circle cx="{x:.2}" cy="{y:.2}" r="{:.2}" fill="{}" stroke="white" stroke-width="{:.2}"><title>{label}</title></circle>"#,
                marker * 0.84,
                hex(colour),
                marker * 0.32
            );
        }
    }
    // Legend.
    let mut items: Vec<(Rgb, &str)> = Vec::new();
    if !pts.is_empty() {
        items.extend([(PATH, "path"), (START, "start"), (GOAL, "goal")]);
    }
    if input.expanded.is_some() {
        items.push((EXPANDED, "expanded"));
    }
    if input.unreachable.is_some() {
        items.push((UNREACHABLE, "unreachable (slope)"));
    }
    if !items.is_empty() && w >= 160 && h >= 100 {
        #[allow(clippy::cast_precision_loss)]
        let fs = (w.min(h) as f32 / 40.0).clamp(10.0, 16.0);
        let box_h = fs * 1.5 * items.len() as f32 + fs * 0.6;
        let _ = writeln!(
            s,
            r##"  <g font-family="sans-serif" font-size="{fs:.1}"><rect x="{:.1}" y="{:.1}" width="{:.1}" height="{box_h:.1}" rx="4" fill="white" fill-opacity="0.82" stroke="#333333" stroke-width="0.5"/>"##,
            fs * 0.5,
            fs * 0.5,
            fs * 11.0
        );
        for (i, (colour, label)) in items.iter().enumerate() {
            #[allow(clippy::cast_precision_loss)]
            let y = fs * (1.0 + 1.5 * i as f32) + fs * 0.3;
            let _ = writeln!(
                s,
                r##"    <rect x="{:.1}" y="{:.1}" width="{fs:.1}" height="{:.1}" fill="{}" stroke="#222222" stroke-width="0.5"/><text x="{:.1}" y="{:.1}">{label}</text>"##,
                fs,
                y,
                fs * 0.9,
                hex(*colour),
                fs * 2.4,
                y + fs * 0.8
            );
        }
        let _ = writeln!(s, "  </g>");
    }
    s.push_str("</svg>\n");
    Ok(s)
}

/// Renders an SVG file.
///
/// # Errors
/// As [`render_svg`], and [`IoError::Io`] if the file cannot be written.
pub fn write_svg(
    file: &Path,
    input: &RenderInput<'_>,
    opts: &RenderOptions,
) -> Result<(), IoError> {
    let text = render_svg(input, opts).map_err(|e| e.with_path(file))?;
    write_file(file, text.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::base64;

    #[test]
    fn base64_matches_rfc4648() {
        assert_eq!(base64(b""), "");
        assert_eq!(base64(b"f"), "Zg==");
        assert_eq!(base64(b"fo"), "Zm8=");
        assert_eq!(base64(b"foo"), "Zm9v");
        assert_eq!(base64(b"foobar"), "Zm9vYmFy");
    }
}
