//! Pictures of an accumulated-cost surface: the cost coloured (a perceptual ramp, dark purple
//! near the sources to yellow far away) over the hillshade, unreachable cells left as bare
//! hillshade, isochrones as cased white lines, the sources as labelled markers, and around the
//! map a title box, a colour bar with the cost unit, a legend, a north arrow (north-up rasters)
//! and a scale bar.

use lstar_terrain::{GeoTransform, Raster};

use super::annotate::{self, Distance, LegendItem, Swatch};
use super::paint::{mix, Canvas, NullPainter, Painter, Rect, Rgb, INK, WHITE};
use super::{frame, terrain, Image, Layout, RenderInput, PAPER};
use crate::IoError;

/// The colour of source markers.
pub const SOURCE: Rgb = [230.0, 45.0, 45.0];
/// The colour of a second end (corridor B).
pub const TARGET: Rgb = [30.0, 190.0, 80.0];
const ISOCHRONE: Rgb = WHITE;

/// A labelled point on the map.
#[derive(Clone, Debug, PartialEq)]
pub struct SurfacePoint {
    /// Column and row.
    pub cell: (usize, usize),
    /// The label written beside it (may be empty).
    pub label: String,
    /// Marker colour.
    pub colour: Rgb,
}

/// What to draw.
#[derive(Clone, Copy, Debug)]
pub struct SurfaceInput<'a> {
    /// The terrain, for the hillshade (NaN = nodata).
    pub dem: &'a Raster<f32>,
    /// One cost per cell, row-major; `+∞` or NaN where not reached.
    pub cost: &'a [f64],
    /// The cost's unit (`cost`, `s`, `J`, `kJ`).
    pub unit: &'a str,
    /// Isochrone levels, increasing; `None` for five round levels up to the largest cost.
    pub levels: Option<&'a [f64]>,
    /// Sources and other points to mark.
    pub points: &'a [SurfacePoint],
    /// The title.
    pub title: &'a str,
    /// The colour bar's caption (`Accumulated cost`, `Extra cost`).
    pub caption: &'a str,
    /// Lines written under the title.
    pub lines: &'a [String],
}

/// Where the pieces of the picture lie, in pixels.
#[derive(Clone, Debug, PartialEq)]
pub struct SurfaceRegions {
    /// The map.
    pub map: Rect,
    /// The colour bar with its labels.
    pub colour_bar: Rect,
    /// The scale bar with its labels.
    pub scale_bar: Rect,
    /// The isochrone levels drawn.
    pub levels: Vec<f64>,
}

/// The perceptual ramp (viridis' stops), `t` = 0 to 1; its lightness rises throughout.
#[must_use]
pub fn cost_ramp(t: f32) -> Rgb {
    const STOPS: [Rgb; 5] = [
        [68.0, 1.0, 84.0],
        [59.0, 82.0, 139.0],
        [33.0, 145.0, 140.0],
        [94.0, 201.0, 98.0],
        [253.0, 231.0, 37.0],
    ];
    let x = t.clamp(0.0, 1.0) * 4.0;
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let k = (x.floor() as usize).min(3);
    #[allow(clippy::cast_precision_loss)]
    mix(STOPS[k], STOPS[k + 1], x - k as f32)
}

/// Five round levels below `max` (fewer if `max` is 0).
fn default_levels(max: f64) -> Vec<f64> {
    if !(max.is_finite() && max > 0.0) {
        return Vec::new();
    }
    let step = annotate::nice_floor(max / 5.0);
    (1..=5u8)
        .map(|k| f64::from(k) * step)
        .filter(|&l| l < max)
        .collect()
}

fn max_cost(cost: &[f64]) -> f64 {
    cost.iter()
        .copied()
        .filter(|c| c.is_finite())
        .fold(0.0, f64::max)
}

/// The colour of every cell: ramp × hillshade where reached, grey hillshade elsewhere.
#[allow(clippy::cast_possible_truncation)]
fn cell_colours(input: &SurfaceInput<'_>, max: f64) -> terrain::Cells {
    let dem = input.dem;
    let (w, h) = (dem.width(), dem.height());
    let (dx, dy) = terrain::cell_metres(&RenderInput::new(dem));
    let d = (dx as f32, dy as f32);
    let z = dem.data();
    let mut has_nodata = false;
    let colours = (0..w * h)
        .map(|i| {
            if !z[i].is_finite() {
                has_nodata = true;
                return terrain::NODATA;
            }
            let k = terrain::shade(z, w, h, (i % w, i / w), d);
            let c = input.cost[i];
            if c.is_finite() {
                let t = (c / max.max(f64::MIN_POSITIVE)) as f32;
                cost_ramp(t).map(|v| (v * (0.55 + 0.6 * k)).min(255.0))
            } else {
                [95.0 + 140.0 * k; 3]
            }
        })
        .collect();
    terrain::Cells {
        colours,
        obstacles: false,
        range: None,
        has_nodata,
        expanded: 0,
        unreachable: 0,
    }
}

/// Everything the overlay needs besides the layout.
struct Scene<'a> {
    input: &'a SurfaceInput<'a>,
    max: f64,
    levels: Vec<f64>,
    distance: Distance,
    cell_size: f64,
    north_up: bool,
    has_nodata: bool,
    /// Some terrain cell has no cost.
    unreached: bool,
}

fn scene<'a>(input: &'a SurfaceInput<'a>, max: f64) -> Scene<'a> {
    let r = input.dem;
    let georeferenced = !r.crs.is_unknown() || r.geotransform != GeoTransform::default();
    let (distance, cell_size) = if georeferenced {
        (
            Distance::Metres,
            terrain::cell_metres(&RenderInput::new(r)).0,
        )
    } else {
        (Distance::Cells, 1.0)
    };
    Scene {
        input,
        max,
        levels: input
            .levels
            .map_or_else(|| default_levels(max), <[f64]>::to_vec),
        distance,
        cell_size,
        north_up: georeferenced && r.geotransform.pixel_y < 0.0,
        has_nodata: r.data().iter().any(|v| !v.is_finite()),
        unreached: r
            .data()
            .iter()
            .zip(input.cost)
            .any(|(z, c)| z.is_finite() && !c.is_finite()),
    }
}

/// Draws the side panel; returns (colour bar, scale bar, bottom).
fn draw_panel(p: &mut dyn Painter, s: &Scene<'_>, l: &Layout) -> (Rect, Rect, f32) {
    let (x, mut y) = l.panel;
    let em = l.em;
    let bar = Rect::new(x, y, em * 1.3, em * 10.0);
    let caption = s.input.caption;
    let used = annotate::colour_bar(p, bar, em, caption, &cost_ramp, (0.0, s.max), s.input.unit);
    // Ticks for the isochrone levels across the bar.
    let body = Rect::new(bar.x, bar.y + em * 1.3, bar.w, bar.h - em * 1.3);
    for &level in s.levels.iter().filter(|&&v| v <= s.max && s.max > 0.0) {
        #[allow(clippy::cast_possible_truncation)]
        let yy = body.y + body.h * (1.0 - (level / s.max) as f32);
        p.fill_rect(Rect::new(body.x, yy - 1.0, body.w, 2.0), WHITE, 1.0);
    }
    y = used.bottom() + em * 0.6;
    let mut items = Vec::new();
    if !s.levels.is_empty() {
        items.push(LegendItem::new(Swatch::Line(ISOCHRONE), "isochrone"));
    }
    let mut seen: Vec<&str> = Vec::new();
    for pt in s.input.points {
        let name = if pt.colour == SOURCE {
            "source"
        } else {
            "target"
        };
        if !seen.contains(&name) {
            seen.push(name);
            items.push(LegendItem::new(Swatch::Marker(pt.colour), name));
        }
    }
    if s.unreached {
        items.push(LegendItem::new(Swatch::Fill([200.0; 3]), "not reached"));
    }
    if s.has_nodata {
        items.push(LegendItem::new(Swatch::Fill(terrain::NODATA), "no data"));
    }
    y = annotate::legend(p, (x, y), em, l.panel_w, &items).bottom() + em * 0.8;
    if s.north_up {
        let h = em * 3.2;
        annotate::north_arrow(p, x + em * 0.8, y, h);
        y += h + em * 0.8;
    }
    let per_px = s.cell_size / f64::from(l.scale);
    let sb = annotate::scale_bar(p, x, y, em, per_px, l.panel_w - em, s.distance);
    (used, sb, sb.bottom())
}

fn title_box(p: &mut dyn Painter, s: &Scene<'_>, width: f32, em: f32) -> Rect {
    let bound = Rect::new(0.0, 0.0, width, 0.0);
    annotate::title_box(p, bound, em, s.input.title, s.input.lines)
}

#[allow(
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    clippy::cast_precision_loss
)]
fn layout(s: &Scene<'_>, size: u32) -> Layout {
    let dem = s.input.dem;
    let mut l = frame(size, (dem.width(), dem.height()), |size, em| {
        title_box(&mut NullPainter, s, size, em).h
    });
    let bottom = draw_panel(&mut NullPainter, s, &l).2;
    l.width = (l.panel.0 + l.panel_w + l.margin) as usize;
    l.height = (l.map.bottom().max(bottom) + l.margin).ceil() as usize;
    l
}

/// The isochrone lines in picture pixels.
#[allow(clippy::cast_possible_truncation)]
fn isochrone_lines(s: &Scene<'_>, l: &Layout) -> Result<Vec<Vec<(f32, f32)>>, IoError> {
    if s.levels.is_empty() {
        return Ok(Vec::new());
    }
    let (w, h) = (s.input.dem.width(), s.input.dem.height());
    let values = crate::isochrones::contour_field(s.input.cost, s.levels[s.levels.len() - 1]);
    let negated: Vec<f64> = s.levels.iter().map(|v| -v).collect();
    let lines = contour::ContourBuilder::new(w, h, true)
        .lines(&values, &negated)
        .map_err(|e| IoError::invalid(format!("contouring failed: {e:?}")))?;
    let px = |c: &geo_types::Coord<f64>| {
        (
            l.map.x + (c.x as f32 + 0.5) * l.scale,
            l.map.y + (c.y as f32 + 0.5) * l.scale,
        )
    };
    Ok(lines
        .iter()
        .flat_map(|line| line.geometry().0.iter())
        .map(|ls| ls.0.iter().map(px).collect())
        .collect())
}

#[allow(clippy::cast_precision_loss)]
fn draw_overlay(p: &mut Canvas, s: &Scene<'_>, l: &Layout) -> Result<(Rect, Rect), IoError> {
    let m = l.map;
    p.stroke_rect(
        Rect::new(m.x - 1.0, m.y - 1.0, m.w + 2.0, m.h + 2.0),
        INK,
        1.0,
    );
    let width = (m.w.max(m.h) / 500.0).clamp(1.2, l.em * 0.2);
    for line in isochrone_lines(s, l)? {
        annotate::cased_line(p, &line, width, ISOCHRONE);
    }
    let r = l.em * 0.55;
    let centres: Vec<(f32, f32)> = s
        .input
        .points
        .iter()
        .map(|pt| {
            (
                m.x + (pt.cell.0 as f32 + 0.5) * l.scale,
                m.y + (pt.cell.1 as f32 + 0.5) * l.scale,
            )
        })
        .collect();
    for (pt, &at) in s.input.points.iter().zip(&centres) {
        annotate::marker(p, at, r, pt.colour);
    }
    for (pt, &at) in s.input.points.iter().zip(&centres) {
        if !pt.label.is_empty() {
            annotate::point_label(p, at, r + l.em * 0.4, l.em, &pt.label, (m, &centres));
        }
    }
    title_box(p, s, l.width as f32, l.em);
    let (bar, sb, _) = draw_panel(p, s, l);
    Ok((bar, sb))
}

/// Renders the picture of a cost surface.
///
/// # Errors
/// [`IoErrorKind::InvalidInput`](crate::IoErrorKind::InvalidInput) if the cost has the wrong
/// length, a point is outside the raster or the levels are not increasing.
///
/// ```
/// use lstar_io::render::surface::{render_surface, SurfaceInput};
/// use lstar_terrain::Raster;
/// let dem = Raster::new(20, 10, vec![0f32; 200]).unwrap();
/// let cost: Vec<f64> = (0..200).map(|i| f64::from(i % 20)).collect();
/// let input = SurfaceInput { dem: &dem, cost: &cost, unit: "cost", levels: None,
///     points: &[], title: "Cost", caption: "Cost", lines: &[] };
/// let (image, regions) = render_surface(&input, 400).unwrap();
/// assert!(image.width <= 400 && regions.levels == [2.0, 4.0, 6.0, 8.0, 10.0]);
/// ```
#[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
pub fn render_surface(
    input: &SurfaceInput<'_>,
    size: u32,
) -> Result<(Image, SurfaceRegions), IoError> {
    check(input)?;
    let max = max_cost(input.cost);
    let s = scene(input, max);
    let l = layout(&s, size);
    let cells = cell_colours(input, max);
    let dims = (input.dem.width(), input.dem.height());
    let bg = terrain::resample(&cells, dims, (l.map.w as usize, l.map.h as usize), l.scale);
    let mut canvas = Canvas::new(l.width, l.height, PAPER);
    let (x0, y0) = (l.map.x as usize, l.map.y as usize);
    for (i, row) in bg.px.chunks(bg.width).enumerate() {
        let at = (y0 + i) * l.width + x0;
        canvas.px[at..at + bg.width].copy_from_slice(row);
    }
    let (colour_bar, scale_bar) = draw_overlay(&mut canvas, &s, &l)?;
    let regions = SurfaceRegions {
        map: l.map,
        colour_bar,
        scale_bar,
        levels: s.levels,
    };
    Ok((canvas.to_image(), regions))
}

fn check(input: &SurfaceInput<'_>) -> Result<(), IoError> {
    let (w, h) = (input.dem.width(), input.dem.height());
    if input.cost.len() != w * h {
        return Err(IoError::invalid(format!(
            "{} cost values for a {w} x {h} raster",
            input.cost.len()
        )));
    }
    if let Some(pt) = input.points.iter().find(|p| p.cell.0 >= w || p.cell.1 >= h) {
        return Err(IoError::invalid(format!(
            "point ({}, {}) is outside the {w} x {h} raster",
            pt.cell.0, pt.cell.1
        )));
    }
    if let Some(levels) = input.levels.filter(|l| !l.is_empty()) {
        crate::isochrones::check_levels(levels)?;
    }
    Ok(())
}

/// Renders the picture of a cost surface as PNG bytes.
///
/// # Errors
/// As [`render_surface`], and [`IoErrorKind::Png`](crate::IoErrorKind::Png) if encoding fails.
pub fn surface_png(input: &SurfaceInput<'_>, size: u32) -> Result<Vec<u8>, IoError> {
    super::encode_png(&render_surface(input, size)?.0)
}
