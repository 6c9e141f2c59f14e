//! Drawing surfaces: the [`Painter`] trait, implemented by a raster [`Canvas`] (anti-aliased
//! shapes, text set with `ab_glyph` in the bundled DejaVu Sans) and by [`SvgPainter`] (the same
//! shapes as SVG elements), so every annotation is drawn once for both formats.

use std::fmt::Write as _;

use ab_glyph::{Font, FontRef, PxScale, ScaleFont};

/// A colour, RGB in 0–255.
pub type Rgb = [f32; 3];

/// White.
pub const WHITE: Rgb = [255.0, 255.0, 255.0];
/// Near-black, for text and outlines.
pub const INK: Rgb = [25.0, 25.0, 30.0];

static REGULAR: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");
static BOLD: &[u8] = include_bytes!("../../assets/DejaVuSans-Bold.ttf");

fn font(bold: bool) -> FontRef<'static> {
    // The bundled files are valid TrueType fonts; a failure here is a build defect.
    FontRef::try_from_slice(if bold { BOLD } else { REGULAR }).expect("bundled DejaVu font")
}

/// Linear mix of two colours, `t` in 0–1.
#[must_use]
pub fn mix(a: Rgb, b: Rgb, t: f32) -> Rgb {
    [
        a[0] + (b[0] - a[0]) * t,
        a[1] + (b[1] - a[1]) * t,
        a[2] + (b[2] - a[2]) * t,
    ]
}

/// An axis-aligned rectangle in pixels.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Rect {
    /// Left edge.
    pub x: f32,
    /// Top edge.
    pub y: f32,
    /// Width.
    pub w: f32,
    /// Height.
    pub h: f32,
}

impl Rect {
    /// A rectangle from its top-left corner and size.
    #[must_use]
    pub fn new(x: f32, y: f32, w: f32, h: f32) -> Self {
        Self { x, y, w, h }
    }

    /// The bottom edge.
    #[must_use]
    pub fn bottom(&self) -> f32 {
        self.y + self.h
    }

    /// The right edge.
    #[must_use]
    pub fn right(&self) -> f32 {
        self.x + self.w
    }
}

/// Where a text's `x` lies along it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Anchor {
    /// `x` is the left end.
    #[default]
    Start,
    /// `x` is the middle.
    Middle,
    /// `x` is the right end.
    End,
}

/// How a text looks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TextStyle {
    /// Font size in pixels (the em).
    pub size: f32,
    /// Fill colour.
    pub colour: Rgb,
    /// Bold face.
    pub bold: bool,
    /// A surrounding outline that keeps the text readable over terrain.
    pub halo: Option<Rgb>,
    /// Horizontal alignment.
    pub anchor: Anchor,
}

impl TextStyle {
    /// Regular dark text of `size` pixels, left-aligned, no halo.
    #[must_use]
    pub fn new(size: f32) -> Self {
        Self {
            size,
            colour: INK,
            bold: false,
            halo: None,
            anchor: Anchor::Start,
        }
    }

    /// The same in bold.
    #[must_use]
    pub fn bold(self) -> Self {
        Self { bold: true, ..self }
    }

    /// The same with another alignment.
    #[must_use]
    pub fn anchored(self, anchor: Anchor) -> Self {
        Self { anchor, ..self }
    }

    /// The same with a white halo.
    #[must_use]
    pub fn haloed(self) -> Self {
        Self {
            halo: Some(WHITE),
            ..self
        }
    }
}

/// The advance width of `text` set in the bundled font, in pixels (kerning included).
///
/// ```
/// use lstar_io::render::paint::text_width;
/// assert!(text_width("Goal", 16.0, false) > text_width("Go", 16.0, false));
/// assert!(text_width("x", 32.0, false) > 1.9 * text_width("x", 16.0, false));
/// ```
#[must_use]
pub fn text_width(text: &str, size: f32, bold: bool) -> f32 {
    let f = font(bold);
    let sf = f.as_scaled(PxScale::from(size));
    let mut w = 0.0;
    let mut prev = None;
    for ch in text.chars() {
        let id = sf.glyph_id(ch);
        if let Some(p) = prev {
            w += sf.kern(p, id);
        }
        w += sf.h_advance(id);
        prev = Some(id);
    }
    w
}

fn anchor_shift(text: &str, style: &TextStyle) -> f32 {
    match style.anchor {
        Anchor::Start => 0.0,
        Anchor::Middle => text_width(text, style.size, style.bold) / 2.0,
        Anchor::End => text_width(text, style.size, style.bold),
    }
}

/// Something shapes and text can be drawn on.
pub trait Painter {
    /// Fills a rectangle, `opacity` in 0–1.
    fn fill_rect(&mut self, r: Rect, colour: Rgb, opacity: f32);
    /// Outlines a rectangle with a line `width` pixels wide, drawn inside it.
    fn stroke_rect(&mut self, r: Rect, colour: Rgb, width: f32);
    /// Fills a polygon.
    fn polygon(&mut self, pts: &[(f32, f32)], colour: Rgb);
    /// Draws a polyline with round joins and caps.
    fn polyline(&mut self, pts: &[(f32, f32)], colour: Rgb, width: f32);
    /// Fills a disc.
    fn disc(&mut self, centre: (f32, f32), radius: f32, colour: Rgb);
    /// Fills a rectangle with `ramp(t)`, `t` = 0 at the bottom edge and 1 at the top.
    fn gradient(&mut self, r: Rect, ramp: &dyn Fn(f32) -> Rgb);
    /// Writes `text` with its baseline at `baseline`.
    fn text(&mut self, x: f32, baseline: f32, text: &str, style: &TextStyle);
    /// Starts a named piece of the picture (an SVG `<g class=…>`; nothing on a raster).
    fn group(&mut self, _class: &str) {}
    /// Ends the piece started last.
    fn end_group(&mut self) {}
}

/// A painter that draws nothing: runs a layout to learn its size.
#[derive(Clone, Copy, Debug, Default)]
pub struct NullPainter;

impl Painter for NullPainter {
    fn fill_rect(&mut self, _: Rect, _: Rgb, _: f32) {}
    fn stroke_rect(&mut self, _: Rect, _: Rgb, _: f32) {}
    fn polygon(&mut self, _: &[(f32, f32)], _: Rgb) {}
    fn polyline(&mut self, _: &[(f32, f32)], _: Rgb, _: f32) {}
    fn disc(&mut self, _: (f32, f32), _: f32, _: Rgb) {}
    fn gradient(&mut self, _: Rect, _: &dyn Fn(f32) -> Rgb) {}
    fn text(&mut self, _: f32, _: f32, _: &str, _: &TextStyle) {}
}

/// An RGB raster to draw on, row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct Canvas {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// The pixels, row-major.
    pub px: Vec<Rgb>,
}

/// Pixel index range `[lo, hi)` covered by `[a, b]`, clipped to `0..n`.
#[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
fn span(a: f32, b: f32, n: usize) -> (usize, usize) {
    let lo = a.floor().max(0.0) as usize;
    let hi = (b.ceil().max(0.0) as usize).min(n);
    (lo.min(hi), hi)
}

impl Canvas {
    /// A canvas filled with `colour`.
    ///
    /// ```
    /// use lstar_io::render::paint::{Canvas, Painter, Rect, TextStyle, WHITE};
    /// let mut c = Canvas::new(120, 40, WHITE);
    /// c.text(4.0, 28.0, "lstar", &TextStyle::new(20.0));
    /// assert!(c.px.iter().any(|p| p[0] < 128.0));
    /// ```
    #[must_use]
    pub fn new(width: usize, height: usize, colour: Rgb) -> Self {
        Self {
            width,
            height,
            px: vec![colour; width * height],
        }
    }

    fn put(&mut self, x: usize, y: usize, colour: Rgb, alpha: f32) {
        if x < self.width && y < self.height && alpha > 0.0 {
            let p = &mut self.px[y * self.width + x];
            *p = mix(*p, colour, alpha.min(1.0));
        }
    }

    /// Blends `colour` through a coverage mask of `w × h` placed at (`x0`, `y0`).
    fn blend_mask(&mut self, x0: usize, y0: usize, w: usize, cov: &[f32], colour: Rgb) {
        for (i, &a) in cov.iter().enumerate() {
            self.put(x0 + i % w, y0 + i / w, colour, a);
        }
    }

    /// Coverage of pixels in the box [x0, x1) × [y0, y1) by a shape given as a per-point test,
    /// sampled 4 × 4 per pixel.
    #[allow(clippy::cast_precision_loss)]
    fn fill_shape(&mut self, bbox: Rect, colour: Rgb, inside: impl Fn(f32, f32) -> bool) {
        let (x0, x1) = span(bbox.x, bbox.right(), self.width);
        let (y0, y1) = span(bbox.y, bbox.bottom(), self.height);
        for y in y0..y1 {
            for x in x0..x1 {
                let mut hits = 0u32;
                for k in 0..16u8 {
                    let sx = x as f32 + (f32::from(k % 4) + 0.5) / 4.0;
                    let sy = y as f32 + (f32::from(k / 4) + 0.5) / 4.0;
                    hits += u32::from(inside(sx, sy));
                }
                self.put(x, y, colour, hits as f32 / 16.0);
            }
        }
    }

    /// Coverage (anti-aliased) of the glyphs of `text`, as a mask over `bbox` pixels.
    #[allow(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        clippy::cast_possible_wrap
    )]
    fn text_mask(&self, x: f32, baseline: f32, text: &str, style: &TextStyle, pad: usize) -> Mask {
        let f = font(style.bold);
        let scale = PxScale::from(style.size);
        let sf = f.as_scaled(scale);
        let width = text_width(text, style.size, style.bold);
        let left = x - anchor_shift(text, style);
        let (mx0, mx1) = span(
            left - 2.0 - pad as f32,
            left + width + 2.0 + pad as f32,
            self.width,
        );
        let (my0, my1) = span(
            baseline - sf.ascent() - 2.0 - pad as f32,
            baseline - sf.descent() + 2.0 + pad as f32,
            self.height,
        );
        let (mw, mh) = (mx1 - mx0, my1 - my0);
        let mut cov = vec![0f32; mw * mh];
        let mut caret = left;
        let mut prev = None;
        for ch in text.chars() {
            let id = sf.glyph_id(ch);
            if let Some(p) = prev {
                caret += sf.kern(p, id);
            }
            let glyph = id.with_scale_and_position(scale, ab_glyph::point(caret, baseline));
            caret += sf.h_advance(id);
            prev = Some(id);
            let Some(outline) = f.outline_glyph(glyph) else {
                continue;
            };
            let b = outline.px_bounds();
            outline.draw(|gx, gy, c| {
                let px = b.min.x as i64 + i64::from(gx) - mx0 as i64;
                let py = b.min.y as i64 + i64::from(gy) - my0 as i64;
                if let (Ok(px), Ok(py)) = (usize::try_from(px), usize::try_from(py)) {
                    if px < mw && py < mh {
                        let slot = &mut cov[py * mw + px];
                        *slot = (*slot + c).min(1.0);
                    }
                }
            });
        }
        Mask {
            x0: mx0,
            y0: my0,
            w: mw,
            cov,
        }
    }
}

struct Mask {
    x0: usize,
    y0: usize,
    w: usize,
    cov: Vec<f32>,
}

impl Mask {
    /// The mask grown by `r` pixels (a max filter over a disc), for text halos.
    #[allow(clippy::cast_possible_wrap, clippy::cast_sign_loss)]
    fn dilate(&self, r: usize) -> Vec<f32> {
        let h = self.cov.len() / self.w.max(1);
        let mut out = vec![0f32; self.cov.len()];
        let r = r as isize;
        for y in 0..h as isize {
            for x in 0..self.w as isize {
                let mut m = 0f32;
                for dy in -r..=r {
                    for dx in -r..=r {
                        let (sx, sy) = (x + dx, y + dy);
                        if dx * dx + dy * dy <= r * r + r
                            && (0..self.w as isize).contains(&sx)
                            && (0..h as isize).contains(&sy)
                        {
                            m = m.max(self.cov[(sy * self.w as isize + sx) as usize]);
                        }
                    }
                }
                out[(y * self.w as isize + x) as usize] = m;
            }
        }
        out
    }
}

/// Coverage of a round-capped segment of half-width `rad` at a pixel centre.
fn segment_coverage(p: (f32, f32), a: (f32, f32), b: (f32, f32), rad: f32) -> f32 {
    let (vx, vy) = (b.0 - a.0, b.1 - a.1);
    let len2 = vx * vx + vy * vy;
    let t = if len2 > 0.0 {
        (((p.0 - a.0) * vx + (p.1 - a.1) * vy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let d = (p.0 - a.0 - t * vx).hypot(p.1 - a.1 - t * vy);
    (rad + 0.5 - d).clamp(0.0, 1.0)
}

impl Painter for Canvas {
    #[allow(clippy::cast_precision_loss)]
    fn fill_rect(&mut self, r: Rect, colour: Rgb, opacity: f32) {
        let (x0, x1) = span(r.x, r.right(), self.width);
        let (y0, y1) = span(r.y, r.bottom(), self.height);
        for y in y0..y1 {
            // Partial coverage on fractional edges keeps thin bars crisp but exact.
            let cy = (r.bottom().min(y as f32 + 1.0) - r.y.max(y as f32)).clamp(0.0, 1.0);
            for x in x0..x1 {
                let cx = (r.right().min(x as f32 + 1.0) - r.x.max(x as f32)).clamp(0.0, 1.0);
                self.put(x, y, colour, opacity * cx * cy);
            }
        }
    }

    fn stroke_rect(&mut self, r: Rect, colour: Rgb, width: f32) {
        let w = width.min(r.w / 2.0).min(r.h / 2.0);
        self.fill_rect(Rect::new(r.x, r.y, r.w, w), colour, 1.0);
        self.fill_rect(Rect::new(r.x, r.bottom() - w, r.w, w), colour, 1.0);
        self.fill_rect(Rect::new(r.x, r.y + w, w, r.h - 2.0 * w), colour, 1.0);
        self.fill_rect(
            Rect::new(r.right() - w, r.y + w, w, r.h - 2.0 * w),
            colour,
            1.0,
        );
    }

    fn polygon(&mut self, pts: &[(f32, f32)], colour: Rgb) {
        if pts.len() < 3 {
            return;
        }
        let (mut x0, mut y0, mut x1, mut y1) = (f32::MAX, f32::MAX, f32::MIN, f32::MIN);
        for &(x, y) in pts {
            (x0, y0, x1, y1) = (x0.min(x), y0.min(y), x1.max(x), y1.max(y));
        }
        // Even-odd rule.
        let inside = |px: f32, py: f32| {
            let mut odd = false;
            let mut j = pts.len() - 1;
            for i in 0..pts.len() {
                let ((xi, yi), (xj, yj)) = (pts[i], pts[j]);
                if (yi > py) != (yj > py) && px < (xj - xi) * (py - yi) / (yj - yi) + xi {
                    odd = !odd;
                }
                j = i;
            }
            odd
        };
        self.fill_shape(Rect::new(x0, y0, x1 - x0, y1 - y0), colour, inside);
    }

    #[allow(clippy::cast_precision_loss)]
    fn polyline(&mut self, pts: &[(f32, f32)], colour: Rgb, width: f32) {
        let rad = width / 2.0;
        let segs: Vec<((f32, f32), (f32, f32))> = if pts.len() == 1 {
            vec![(pts[0], pts[0])]
        } else {
            pts.windows(2).map(|s| (s[0], s[1])).collect()
        };
        // One coverage buffer, so overlapping segments do not darken the joins.
        let mut cov = vec![0f32; self.width * self.height];
        for (a, b) in segs {
            let (x0, x1) = span(
                a.0.min(b.0) - rad - 1.0,
                a.0.max(b.0) + rad + 1.0,
                self.width,
            );
            let (y0, y1) = span(
                a.1.min(b.1) - rad - 1.0,
                a.1.max(b.1) + rad + 1.0,
                self.height,
            );
            for y in y0..y1 {
                for x in x0..x1 {
                    let c = segment_coverage((x as f32 + 0.5, y as f32 + 0.5), a, b, rad);
                    let slot = &mut cov[y * self.width + x];
                    *slot = slot.max(c);
                }
            }
        }
        self.blend_mask(0, 0, self.width, &cov, colour);
    }

    #[allow(clippy::cast_precision_loss)]
    fn disc(&mut self, centre: (f32, f32), radius: f32, colour: Rgb) {
        let (x0, x1) = span(centre.0 - radius - 1.0, centre.0 + radius + 1.0, self.width);
        let (y0, y1) = span(
            centre.1 - radius - 1.0,
            centre.1 + radius + 1.0,
            self.height,
        );
        for y in y0..y1 {
            for x in x0..x1 {
                let d = (x as f32 + 0.5 - centre.0).hypot(y as f32 + 0.5 - centre.1);
                self.put(x, y, colour, (radius + 0.5 - d).clamp(0.0, 1.0));
            }
        }
    }

    #[allow(clippy::cast_precision_loss)]
    fn gradient(&mut self, r: Rect, ramp: &dyn Fn(f32) -> Rgb) {
        let (y0, y1) = span(r.y, r.bottom(), self.height);
        for y in y0..y1 {
            let t = 1.0 - ((y as f32 + 0.5 - r.y) / r.h.max(1.0)).clamp(0.0, 1.0);
            self.fill_rect(Rect::new(r.x, y as f32, r.w, 1.0), ramp(t), 1.0);
        }
    }

    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    fn text(&mut self, x: f32, baseline: f32, text: &str, style: &TextStyle) {
        let pad = if style.halo.is_some() {
            (style.size / 7.0).round().max(2.0) as usize
        } else {
            0
        };
        let mask = self.text_mask(x, baseline, text, style, pad);
        if let Some(halo) = style.halo {
            let grown = mask.dilate(pad);
            self.blend_mask(mask.x0, mask.y0, mask.w, &grown, halo);
        }
        self.blend_mask(mask.x0, mask.y0, mask.w, &mask.cov, style.colour);
    }
}

/// Writes shapes as SVG elements into a string.
#[derive(Clone, Debug, Default)]
pub struct SvgPainter {
    /// The elements written so far, one per line.
    pub body: String,
    gradients: usize,
}

/// `#rrggbb` of a colour.
#[must_use]
pub fn hex(c: Rgb) -> String {
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let b = c.map(|v| v.round().clamp(0.0, 255.0) as u8);
    format!("#{:02x}{:02x}{:02x}", b[0], b[1], b[2])
}

/// `text` with the five XML special characters escaped.
#[must_use]
pub fn xml_escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for ch in text.chars() {
        match ch {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

fn points(pts: &[(f32, f32)]) -> String {
    let list: Vec<String> = pts.iter().map(|(x, y)| format!("{x:.2},{y:.2}")).collect();
    list.join(" ")
}

impl Painter for SvgPainter {
    fn group(&mut self, class: &str) {
        let _ = writeln!(self.body, r#"  <g class="{}">"#, xml_escape(class));
    }

    fn end_group(&mut self) {
        self.body.push_str("  </g>\n");
    }

    fn fill_rect(&mut self, r: Rect, colour: Rgb, opacity: f32) {
        let op = if opacity < 1.0 {
            format!(r#" fill-opacity="{opacity:.2}""#)
        } else {
            String::new()
        };
        let _ = writeln!(
            self.body,
            r#"    <rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="{}"{op}/>"#,
            r.x,
            r.y,
            r.w,
            r.h,
            hex(colour)
        );
    }

    fn stroke_rect(&mut self, r: Rect, colour: Rgb, width: f32) {
        let h = width / 2.0;
        let _ = writeln!(
            self.body,
            r#"    <rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="none" stroke="{}" stroke-width="{width:.2}"/>"#,
            r.x + h,
            r.y + h,
            r.w - width,
            r.h - width,
            hex(colour)
        );
    }

    fn polygon(&mut self, pts: &[(f32, f32)], colour: Rgb) {
        let _ = writeln!(
            self.body,
            r#"    <polygon points="{}" fill="{}"/>"#,
            points(pts),
            hex(colour)
        );
    }

    fn polyline(&mut self, pts: &[(f32, f32)], colour: Rgb, width: f32) {
        let _ = writeln!(
            self.body,
            r#"    <polyline points="{}" fill="none" stroke="{}" stroke-width="{width:.2}" stroke-linejoin="round" stroke-linecap="round"/>"#,
            points(pts),
            hex(colour)
        );
    }

    fn disc(&mut self, c: (f32, f32), radius: f32, colour: Rgb) {
        let _ = writeln!(
            self.body,
            r#"    <circle cx="{:.2}" cy="{:.2}" r="{radius:.2}" fill="{}"/>"#,
            c.0,
            c.1,
            hex(colour)
        );
    }

    #[allow(clippy::cast_precision_loss)]
    fn gradient(&mut self, r: Rect, ramp: &dyn Fn(f32) -> Rgb) {
        self.gradients += 1;
        let id = format!("lstar-ramp-{}", self.gradients);
        let _ = writeln!(
            self.body,
            r#"    <defs><linearGradient id="{id}" x1="0" y1="1" x2="0" y2="0">"#
        );
        for k in 0..=16 {
            let t = k as f32 / 16.0;
            let _ = writeln!(
                self.body,
                r#"      <stop offset="{t:.4}" stop-color="{}"/>"#,
                hex(ramp(t))
            );
        }
        let _ = writeln!(
            self.body,
            r#"    </linearGradient></defs>
    <rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="url(#{id})"/>"#,
            r.x, r.y, r.w, r.h
        );
    }

    fn text(&mut self, x: f32, baseline: f32, text: &str, style: &TextStyle) {
        let anchor = match style.anchor {
            Anchor::Start => "start",
            Anchor::Middle => "middle",
            Anchor::End => "end",
        };
        let weight = if style.bold {
            r#" font-weight="bold""#
        } else {
            ""
        };
        let halo = style.halo.map_or(String::new(), |h| {
            format!(
                r#" stroke="{}" stroke-width="{:.2}" stroke-linejoin="round" paint-order="stroke""#,
                hex(h),
                (style.size / 3.5).max(3.0)
            )
        });
        let _ = writeln!(
            self.body,
            r#"    <text x="{x:.2}" y="{baseline:.2}" font-family="DejaVu Sans, Verdana, sans-serif" font-size="{:.1}" text-anchor="{anchor}" fill="{}"{weight}{halo}>{}</text>"#,
            style.size,
            hex(style.colour),
            xml_escape(text)
        );
    }
}

/// A painter that draws nothing but records the bounding box of each named group, to tell
/// where the pieces of a picture lie.
#[derive(Clone, Debug, Default)]
pub struct BoundsPainter {
    /// Group name and the box of everything drawn in it, in drawing order.
    pub groups: Vec<(String, Rect)>,
    open: Option<usize>,
}

impl BoundsPainter {
    /// The box of the group named `class`, if anything was drawn in it.
    #[must_use]
    pub fn get(&self, class: &str) -> Option<Rect> {
        self.groups
            .iter()
            .find(|(n, r)| n == class && r.w >= 0.0)
            .map(|g| g.1)
    }

    fn add(&mut self, x0: f32, y0: f32, x1: f32, y1: f32) {
        let Some(i) = self.open else { return };
        let r = &mut self.groups[i].1;
        if r.w < 0.0 {
            *r = Rect::new(x0, y0, x1 - x0, y1 - y0);
        } else {
            let (rx1, ry1) = (r.right().max(x1), r.bottom().max(y1));
            r.x = r.x.min(x0);
            r.y = r.y.min(y0);
            r.w = rx1 - r.x;
            r.h = ry1 - r.y;
        }
    }

    fn add_points(&mut self, pts: &[(f32, f32)], pad: f32) {
        for &(x, y) in pts {
            self.add(x - pad, y - pad, x + pad, y + pad);
        }
    }
}

impl Painter for BoundsPainter {
    fn fill_rect(&mut self, r: Rect, _: Rgb, _: f32) {
        self.add(r.x, r.y, r.right(), r.bottom());
    }
    fn stroke_rect(&mut self, r: Rect, _: Rgb, _: f32) {
        self.add(r.x, r.y, r.right(), r.bottom());
    }
    fn polygon(&mut self, pts: &[(f32, f32)], _: Rgb) {
        self.add_points(pts, 0.0);
    }
    fn polyline(&mut self, pts: &[(f32, f32)], _: Rgb, width: f32) {
        self.add_points(pts, width / 2.0);
    }
    fn disc(&mut self, c: (f32, f32), radius: f32, _: Rgb) {
        self.add_points(&[c], radius);
    }
    fn gradient(&mut self, r: Rect, _: &dyn Fn(f32) -> Rgb) {
        self.add(r.x, r.y, r.right(), r.bottom());
    }
    fn text(&mut self, x: f32, baseline: f32, text: &str, style: &TextStyle) {
        let left = x - anchor_shift(text, style);
        let w = text_width(text, style.size, style.bold);
        self.add(
            left,
            baseline - style.size * 0.8,
            left + w,
            baseline + style.size * 0.25,
        );
    }
    fn group(&mut self, class: &str) {
        self.groups
            .push((class.to_owned(), Rect::new(0.0, 0.0, -1.0, -1.0)));
        self.open = Some(self.groups.len() - 1);
    }
    fn end_group(&mut self) {
        self.open = None;
    }
}
