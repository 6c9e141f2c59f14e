//! The pieces that explain a map: title box, legend, colour bar, scale bar, north arrow and
//! labels. Each draws on any [`Painter`] (PNG canvas or SVG) and returns the rectangle it used,
//! so pieces stack in a panel.
//!
//! ```
//! use lstar_io::render::annotate::{colour_bar, legend, scale_bar, Distance, LegendItem, Swatch};
//! use lstar_io::render::paint::{Canvas, Rect, WHITE};
//! let mut c = Canvas::new(300, 200, WHITE);
//! let water = LegendItem::new(Swatch::Fill([0.0, 90.0, 200.0]), "water");
//! let used = legend(&mut c, (10.0, 10.0), 14.0, 280.0, &[water]);
//! assert!(used.h > 14.0);
//! let bar = scale_bar(&mut c, 10.0, used.bottom() + 10.0, 14.0, 30.0, 200.0, Distance::Metres);
//! assert!(bar.w <= 200.0);
//! // A cost surface's colour bar, in seconds.
//! let ramp = |t: f32| [255.0 * t, 80.0, 255.0 * (1.0 - t)];
//! let area = Rect::new(220.0, 10.0, 18.0, 150.0);
//! let used = colour_bar(&mut c, area, 14.0, "Time", &ramp, (0.0, 3600.0), "s");
//! assert!(used.w > area.w);
//! ```

use super::paint::{mix, Anchor, Painter, Rect, Rgb, TextStyle, INK, WHITE};

/// The unit of lengths on the map.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Distance {
    /// Metres, written as m or km.
    Metres,
    /// Grid cells (an ungeoreferenced raster).
    Cells,
}

impl Distance {
    /// `value` written with its unit: `850 m`, `12.3 km`, `42 cells`.
    ///
    /// ```
    /// use lstar_io::render::annotate::Distance;
    /// assert_eq!(Distance::Metres.format(850.0), "850 m");
    /// assert_eq!(Distance::Metres.format(12_345.0), "12.3 km");
    /// assert_eq!(Distance::Metres.format(5_000.0), "5 km");
    /// assert_eq!(Distance::Cells.format(42.4), "42.4 cells");
    /// assert_eq!(Distance::Cells.format(1.0), "1 cell");
    /// ```
    #[must_use]
    pub fn format(self, value: f64) -> String {
        match self {
            Self::Metres if value.abs() >= 10_000.0 => format!("{} km", trim(value / 1e3, 1)),
            Self::Metres if value.abs() >= 1_000.0 => format!("{} km", trim(value / 1e3, 2)),
            Self::Metres if value.abs() >= 1.0 => format!("{value:.0} m"),
            Self::Metres => format!("{} m", trim(value, 2)),
            Self::Cells if (value - 1.0).abs() < 1e-9 => "1 cell".to_owned(),
            Self::Cells => format!("{} cells", trim(value, 1)),
        }
    }
}

/// `v` with at most `digits` decimals, without trailing zeros.
fn trim(v: f64, digits: usize) -> String {
    let s = format!("{v:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s
    }
}

/// The largest 1, 2 or 5 × 10ⁿ not above `x` (for `x` > 0).
///
/// ```
/// use lstar_io::render::annotate::nice_floor;
/// assert_eq!(nice_floor(730.0), 500.0);
/// assert_eq!(nice_floor(0.031), 0.02);
/// ```
#[must_use]
pub fn nice_floor(x: f64) -> f64 {
    let p = 10f64.powf(x.log10().floor());
    let m = x / p;
    let k = if m >= 5.0 {
        5.0
    } else if m >= 2.0 {
        2.0
    } else {
        1.0
    };
    k * p
}

/// A scale bar at (`x`, `y`) (top-left), at most `max_px` long, for a map of `units_per_px`
/// metres (or cells) per pixel: four alternating black and white blocks, `0` and the length
/// written under its ends. Returns the rectangle used.
#[allow(clippy::cast_possible_truncation)]
pub fn scale_bar(
    p: &mut dyn Painter,
    x: f32,
    y: f32,
    em: f32,
    units_per_px: f64,
    max_px: f32,
    unit: Distance,
) -> Rect {
    let length = nice_floor(units_per_px * f64::from(max_px).max(1.0));
    let px = (length / units_per_px) as f32;
    let bar_h = (em * 0.45).max(4.0);
    let label = unit.format(length);
    let style = TextStyle::new(em * 0.85);
    let label_w = super::paint::text_width(&label, style.size, false);
    // The end label is centred on the bar's end, so leave half of it to the right.
    let px = px.min(max_px - label_w / 2.0).max(em);
    let title = TextStyle::new(em * 0.85).bold();
    p.text(x, y + em * 0.85, "Scale", &title);
    let top = y + em * 1.25;
    for k in 0..4u8 {
        let seg = Rect::new(x + px * f32::from(k) / 4.0, top, px / 4.0, bar_h);
        p.fill_rect(seg, if k % 2 == 0 { INK } else { WHITE }, 1.0);
    }
    p.stroke_rect(Rect::new(x, top, px, bar_h), INK, 1.0);
    let base = top + bar_h + em * 1.0;
    p.text(x, base, "0", &style.anchored(Anchor::Middle));
    p.text(x + px, base, &label, &style.anchored(Anchor::Middle));
    Rect::new(
        x - em * 0.3,
        y,
        px + label_w / 2.0 + em * 0.3,
        base + em * 0.3 - y,
    )
}

/// A vertical colour bar of `ramp` (t = 0 is `lo`, 1 is `hi`) in `bar`, with a caption above,
/// and the low, middle and high values and `unit` written to its right. Returns the rectangle
/// used.
#[allow(clippy::cast_possible_truncation, clippy::too_many_arguments)]
pub fn colour_bar(
    p: &mut dyn Painter,
    bar: Rect,
    em: f32,
    caption: &str,
    ramp: &dyn Fn(f32) -> Rgb,
    (lo, hi): (f64, f64),
    unit: &str,
) -> Rect {
    let cap = TextStyle::new(em * 0.85).bold();
    p.text(bar.x, bar.y + em * 0.85, caption, &cap);
    let body = Rect::new(bar.x, bar.y + em * 1.3, bar.w, bar.h - em * 1.3);
    p.gradient(body, ramp);
    p.stroke_rect(body, INK, 1.0);
    let style = TextStyle::new(em * 0.8);
    let digits = usize::from((hi - lo).abs() < 20.0);
    for (t, v) in [(1.0, hi), (0.5, f64::midpoint(lo, hi)), (0.0, lo)] {
        let yy = body.y + body.h * (1.0 - t);
        p.fill_rect(Rect::new(body.right(), yy - 0.5, em * 0.3, 1.0), INK, 1.0);
        let text = format!("{v:.digits$} {unit}");
        p.text(body.right() + em * 0.45, yy + em * 0.3, &text, &style);
    }
    let text_w = super::paint::text_width(&format!("{hi:.0} {unit}"), style.size, false);
    Rect::new(bar.x, bar.y, bar.w + em * 0.5 + text_w, bar.h + em * 0.4)
}

/// How a legend entry shows its colour.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Swatch {
    /// A filled square.
    Fill(Rgb),
    /// A thick line with a dark casing.
    Line(Rgb),
    /// A marker disc in a white ring.
    Marker(Rgb),
}

/// One legend entry.
#[derive(Clone, Debug, PartialEq)]
pub struct LegendItem<'a> {
    /// The colour sample.
    pub swatch: Swatch,
    /// What it means.
    pub label: &'a str,
}

impl<'a> LegendItem<'a> {
    /// An entry.
    #[must_use]
    pub fn new(swatch: Swatch, label: &'a str) -> Self {
        Self { swatch, label }
    }
}

/// Draws a marker: a disc of `colour` in a white ring with a dark edge, `r` the outer radius.
pub fn marker(p: &mut dyn Painter, centre: (f32, f32), r: f32, colour: Rgb) {
    p.disc(centre, r + 1.5, INK);
    p.disc(centre, r, WHITE);
    p.disc(centre, r * 0.66, colour);
}

/// A path sample: `colour` over a dark casing, as the map draws routes.
pub fn cased_line(p: &mut dyn Painter, pts: &[(f32, f32)], width: f32, colour: Rgb) {
    p.polyline(pts, INK, width + (width * 1.2).max(2.4));
    p.polyline(pts, colour, width);
}

/// A list of swatches with labels at (`x`, `y`), at most `max_w` wide (longer labels are set
/// smaller). Returns the rectangle used.
#[allow(clippy::cast_precision_loss)]
pub fn legend(
    p: &mut dyn Painter,
    (x, y): (f32, f32),
    em: f32,
    max_w: f32,
    items: &[LegendItem<'_>],
) -> Rect {
    let style = TextStyle::new(em * 0.85);
    let row = em * 1.55;
    let sw = em * 1.6;
    let mut width: f32 = 0.0;
    for (i, item) in items.iter().enumerate() {
        let top = y + row * i as f32;
        let mid = top + row / 2.0;
        match item.swatch {
            Swatch::Fill(c) => {
                let r = Rect::new(x, mid - em * 0.5, sw, em);
                p.fill_rect(r, c, 1.0);
                p.stroke_rect(r, mix(c, INK, 0.6), 1.0);
            }
            Swatch::Line(c) => {
                cased_line(p, &[(x + 2.0, mid), (x + sw - 2.0, mid)], em * 0.3, c);
            }
            Swatch::Marker(c) => marker(p, (x + sw / 2.0, mid), em * 0.48, c),
        }
        let room = max_w - sw - em * 0.5;
        let natural = super::paint::text_width(item.label, style.size, false);
        let size = if natural > room {
            (style.size * room / natural).max(style.size * 0.6)
        } else {
            style.size
        };
        p.text(
            x + sw + em * 0.5,
            mid + em * 0.3,
            item.label,
            &TextStyle { size, ..style },
        );
        width = width.max(natural * size / style.size);
    }
    Rect::new(x, y, sw + em * 0.5 + width, row * items.len() as f32)
}

/// A north arrow whose tip is at (`cx`, `top`), `height` pixels tall, with an N above it.
/// Returns the rectangle used.
pub fn north_arrow(p: &mut dyn Painter, cx: f32, top: f32, height: f32) -> Rect {
    let n = TextStyle::new(height * 0.38)
        .bold()
        .anchored(Anchor::Middle);
    p.text(cx, top + height * 0.36, "N", &n);
    let tip = top + height * 0.45;
    let (half, foot, notch) = (height * 0.22, top + height, top + height * 0.82);
    p.polygon(&[(cx, tip), (cx + half, foot), (cx, notch)], INK);
    p.polygon(&[(cx, tip), (cx, notch), (cx - half, foot)], WHITE);
    p.polyline(
        &[
            (cx, tip),
            (cx - half, foot),
            (cx, notch),
            (cx + half, foot),
            (cx, tip),
        ],
        INK,
        1.2,
    );
    Rect::new(cx - half, top, 2.0 * half, height)
}

/// A box with a bold `title` line and smaller `lines` under it, inside `bound`'s width; text
/// that would not fit is set smaller. Returns the rectangle used.
#[allow(clippy::cast_precision_loss)]
pub fn title_box(p: &mut dyn Painter, bound: Rect, em: f32, title: &str, lines: &[String]) -> Rect {
    let pad = em * 0.6;
    let inner = bound.w - 2.0 * pad;
    let fit = |text: &str, size: f32, bold: bool| {
        let w = super::paint::text_width(text, size, bold);
        if w > inner {
            (size * inner / w).max(size * 0.55)
        } else {
            size
        }
    };
    let h = pad * 2.0 + em * 1.35 + em * 1.3 * lines.len() as f32;
    let r = Rect::new(bound.x, bound.y, bound.w, h);
    p.fill_rect(r, WHITE, 1.0);
    p.fill_rect(
        Rect::new(r.x, r.bottom() - 2.0, r.w, 2.0),
        mix(WHITE, INK, 0.35),
        1.0,
    );
    let size = fit(title, em * 1.25, true);
    let mut base = r.y + pad + em * 1.1;
    p.text(r.x + pad, base, title, &TextStyle::new(size).bold());
    for line in lines {
        base += em * 1.3;
        let size = fit(line, em * 0.95, false);
        p.text(r.x + pad, base, line, &TextStyle::new(size));
    }
    r
}

/// Points every `step` pixels along a polyline (its vertices included), for
/// [`point_label`]'s `avoid`.
#[allow(
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    clippy::cast_precision_loss
)]
#[must_use]
pub fn densify(pts: &[(f32, f32)], step: f32) -> Vec<(f32, f32)> {
    let mut out: Vec<(f32, f32)> = pts.first().copied().into_iter().collect();
    for s in pts.windows(2) {
        let (a, b) = (s[0], s[1]);
        let n = ((b.0 - a.0).hypot(b.1 - a.1) / step.max(0.5))
            .ceil()
            .max(1.0) as usize;
        out.extend((1..=n).map(|k| {
            let t = k as f32 / n as f32;
            (a.0 + (b.0 - a.0) * t, a.1 + (b.1 - a.1) * t)
        }));
    }
    out
}

/// A label next to a point of the map, with a white halo, on whichever side (right, left,
/// above, below; moved inside `bounds`) covers the fewest of the `avoid` points (the path, see
/// [`densify`]) and of the point's own marker.
#[allow(clippy::cast_precision_loss)]
pub fn point_label(
    p: &mut dyn Painter,
    at: (f32, f32),
    gap: f32,
    em: f32,
    text: &str,
    (bounds, avoid): (Rect, &[(f32, f32)]),
) {
    let style = TextStyle::new(em).bold().haloed();
    let w = super::paint::text_width(text, style.size, true);
    let h = em * 1.1;
    // (box left, box top) of each candidate, in order of preference.
    let candidates = [
        (at.0 + gap, at.1 - h / 2.0),
        (at.0 - gap - w, at.1 - h / 2.0),
        (at.0 - w / 2.0, at.1 - gap - h),
        (at.0 - w / 2.0, at.1 + gap),
    ];
    // Kept inside the bounds; then scored by the path points and marker edge they cover.
    let clamp = |(x, y): (f32, f32)| {
        (
            x.min(bounds.right() - w).max(bounds.x),
            y.min(bounds.bottom() - h).max(bounds.y),
        )
    };
    let ring: Vec<(f32, f32)> = (0..12u8)
        .map(|k| {
            let a = f32::from(k) * std::f32::consts::PI / 6.0;
            (at.0 + gap * 0.8 * a.cos(), at.1 + gap * 0.8 * a.sin())
        })
        .collect();
    let score = |&(x, y): &(f32, f32)| {
        let margin = em * 0.3;
        avoid
            .iter()
            .chain(&ring)
            .filter(|q| {
                q.0 > x - margin && q.0 < x + w + margin && q.1 > y - margin && q.1 < y + h + margin
            })
            .count()
    };
    let best = candidates
        .iter()
        .map(|&c| clamp(c))
        .enumerate()
        .min_by_key(|(i, c)| (score(c), *i))
        .map_or(candidates[0], |(_, c)| c);
    p.text(best.0, best.1 + h * 0.78, text, &style);
}
