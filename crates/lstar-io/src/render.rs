//! Pictures of a planned path: PNG and SVG.
//!
//! The map is the terrain, hillshaded (light from the north-west) over a hypsometric tint
//! (green lowlands → tan → brown → white peaks), or, for obstacle grids such as Moving AI maps
//! (every valid cell the same height), light free cells and dark blocked ones. Nodata is dark
//! slate. Cells the search expanded are tinted blue; cells the slope rule shuts out are tinted
//! magenta. The path is a thick gold line with a dark casing, with labelled start and goal
//! markers.
//!
//! Around the map: a title box (the title, then cost with its unit, length, ascent, descent and
//! the algorithm), and a side panel with the elevation colour bar, a legend entry for every
//! colour used, a north arrow (when the raster is georeferenced, hence north-up) and a scale
//! bar in metres or km (by latitude for geographic rasters).
//!
//! The picture's long side is [`RenderOptions::size`] pixels (1,200 by default): small rasters
//! are enlarged (bilinear for terrain, crisp cells for obstacle grids), large ones averaged
//! down. The SVG has the same layout, its map embedded as a PNG and everything else as vector
//! elements. The pieces are public in [`annotate`] (on the [`paint::Painter`] surfaces) for
//! other pictures.

pub mod annotate;
pub mod paint;
pub mod surface;
mod terrain;

use std::fmt::Write as _;
use std::path::Path;

use lstar_terrain::{GeoTransform, PathMetrics, Raster};

use crate::util::write_file;
use crate::IoError;
use annotate::{Distance, LegendItem, Swatch};
use paint::{Canvas, NullPainter, Painter, Rect, Rgb, SvgPainter, INK};
pub use terrain::elevation_ramp;

/// The figures of a found path, for the title box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathSummary<'a> {
    /// Total cost.
    pub cost: f64,
    /// The cost's unit: `cost` (abstract), `s`, `J` or `kJ`.
    pub cost_unit: &'a str,
    /// Planar length, in map metres (or cells).
    pub length: f64,
    /// Total climb, metres.
    pub ascent: f64,
    /// Total descent, metres.
    pub descent: f64,
    /// The algorithm's name.
    pub algorithm: &'a str,
}

impl<'a> PathSummary<'a> {
    /// The summary of a path's metrics.
    #[must_use]
    pub fn of(metrics: &PathMetrics, cost_unit: &'a str, algorithm: &'a str) -> Self {
        Self {
            cost: metrics.cost,
            cost_unit,
            length: metrics.planar_length,
            ascent: metrics.ascent,
            descent: metrics.descent,
            algorithm,
        }
    }
}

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
    /// The title (default "Least-cost path").
    pub title: Option<&'a str>,
    /// The path's figures, written under the title.
    pub summary: Option<PathSummary<'a>>,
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
            title: None,
            summary: None,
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
    /// The long side of the whole picture in pixels (clamped to 240–16,384). Default 1,200.
    pub size: u32,
    /// Background style.
    pub style: Style,
    /// Vertical exaggeration of the hillshade. Default 1.
    pub z_factor: f64,
    /// Write the PNG with a 256-colour palette (a third of the bytes, for documents and the
    /// web) rather than full RGB. Default false.
    pub palette: bool,
}

/// The default [`RenderOptions::size`].
pub const DEFAULT_SIZE: u32 = 1200;

impl Default for RenderOptions {
    fn default() -> Self {
        Self {
            size: DEFAULT_SIZE,
            style: Style::Auto,
            z_factor: 1.0,
            palette: false,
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

const PAPER: Rgb = [250.0, 250.0, 247.0];
const PATH: Rgb = [255.0, 204.0, 0.0];
const START: Rgb = [30.0, 190.0, 80.0];
const GOAL: Rgb = [230.0, 45.0, 45.0];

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

/// Where everything goes.
pub(crate) struct Layout {
    pub(crate) em: f32,
    pub(crate) width: usize,
    pub(crate) height: usize,
    /// The map, at whole pixels.
    pub(crate) map: Rect,
    /// Pixels per cell.
    pub(crate) scale: f32,
    /// Top-left of the side panel.
    pub(crate) panel: (f32, f32),
    pub(crate) panel_w: f32,
    /// The space around the map and the panel.
    pub(crate) margin: f32,
}

/// The picture's frame for a raster of `cells` (width, height) at `size` pixels on the long
/// side: the map scaled into the room the title box (its height given by `title_h(size, em)`)
/// and the side panel leave. Width and height are left for the caller, who knows the panel.
#[allow(clippy::cast_precision_loss)]
pub(crate) fn frame(
    size: u32,
    cells: (usize, usize),
    title_h: impl FnOnce(f32, f32) -> f32,
) -> Layout {
    let size = size.clamp(240, 16_384) as f32;
    let em = (size / 68.0).clamp(10.0, 22.0);
    let margin = (em * 0.9).round();
    let panel_w = (em * 15.0).round();
    let title_h = title_h(size, em).ceil();
    let (w, h) = (cells.0 as f32, cells.1 as f32);
    let avail_w = (size - panel_w - 3.0 * margin).max(16.0);
    let avail_h = (size - title_h - 2.0 * margin).max(16.0);
    let scale = (avail_w / w).min(avail_h / h);
    let map = Rect::new(
        margin,
        title_h + margin,
        (w * scale).round().max(1.0),
        (h * scale).round().max(1.0),
    );
    Layout {
        em,
        width: 0,
        height: 0,
        map,
        scale,
        panel: (map.right() + margin, map.y),
        panel_w,
        margin,
    }
}

/// What the map shows, for the title and the legend.
struct Content<'a> {
    input: &'a RenderInput<'a>,
    cells: terrain::Cells,
    distance: Distance,
    north_up: bool,
    /// Metres (or cells) per cell, x.
    cell_size: f64,
}

fn content<'a>(input: &'a RenderInput<'a>, opts: &RenderOptions) -> Content<'a> {
    let r = input.raster;
    let georeferenced = !r.crs.is_unknown() || r.geotransform != GeoTransform::default();
    let distance = if georeferenced {
        Distance::Metres
    } else {
        Distance::Cells
    };
    let cell_size = match distance {
        Distance::Metres => terrain::cell_metres(input).0,
        Distance::Cells => 1.0,
    };
    Content {
        input,
        cells: terrain::cell_colours(input, opts),
        distance,
        north_up: georeferenced && r.geotransform.pixel_y < 0.0,
        cell_size,
    }
}

/// Cost written with its unit; seconds also as hours and minutes.
fn cost_text(cost: f64, unit: &str) -> String {
    let digits = if cost.abs() >= 100.0 { 0 } else { 2 };
    match unit {
        "cost" => format!("cost {cost:.digits$} (cost units)"),
        "s" if cost >= 60.0 => {
            #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
            let m = (cost / 60.0).round() as u64;
            format!("cost {cost:.0} s ({} h {:02} min)", m / 60, m % 60)
        }
        u => format!("cost {cost:.digits$} {u}"),
    }
}

fn title_lines(c: &Content<'_>) -> Vec<String> {
    let r = c.input.raster;
    let size = format!("{} × {} cells", r.width(), r.height());
    let Some(s) = c.input.summary else {
        return vec![if c.input.path.is_empty() {
            format!("no path · {size}")
        } else {
            size
        }];
    };
    let mut line = format!(
        "algorithm {} · {} · length {}",
        s.algorithm,
        cost_text(s.cost, s.cost_unit),
        c.distance.format(s.length)
    );
    if !c.cells.obstacles {
        let _ = write!(
            line,
            " · ascent {:.0} m · descent {:.0} m",
            s.ascent, s.descent
        );
    }
    vec![line, size]
}

fn title<'a>(c: &Content<'a>) -> &'a str {
    c.input.title.unwrap_or("Least-cost path")
}

/// `n` with spaces between thousands: `27 818`.
fn thousands(n: usize) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (i, ch) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i) % 3 == 0 {
            out.push(' ');
        }
        out.push(ch);
    }
    out
}

fn cells_text(what: &str, n: usize) -> String {
    let unit = if n == 1 { "cell" } else { "cells" };
    format!("{what} ({} {unit})", thousands(n))
}

/// The legend entries for the colours the picture uses.
fn legend_items(c: &Content<'_>) -> Vec<(Swatch, String)> {
    let mut items = Vec::new();
    let mut add = |s: Swatch, label: &str| items.push((s, label.to_owned()));
    if c.cells.obstacles {
        add(Swatch::Fill(terrain::FREE), "free cell");
        if c.cells.has_nodata {
            add(Swatch::Fill(terrain::BLOCKED), "blocked cell");
        }
    } else if c.cells.has_nodata {
        add(Swatch::Fill(terrain::NODATA), "no data");
    }
    if c.cells.expanded > 0 {
        let tint = terrain::EXPANDED_SWATCH;
        add(
            Swatch::Fill(tint),
            &cells_text("expanded by search", c.cells.expanded),
        );
    }
    if c.cells.unreachable > 0 {
        let tint = terrain::UNREACHABLE_SWATCH;
        add(
            Swatch::Fill(tint),
            &cells_text("shut out by slope", c.cells.unreachable),
        );
    }
    if c.input.path.len() > 1 {
        add(Swatch::Line(PATH), "least-cost path");
    }
    if !c.input.path.is_empty() {
        add(Swatch::Marker(START), "start");
        add(Swatch::Marker(GOAL), "goal");
    }
    items
}

/// Draws the side panel at (`x`, `y`); returns its bottom edge.
fn draw_panel(
    p: &mut dyn Painter,
    c: &Content<'_>,
    (x, y): (f32, f32),
    em: f32,
    w: f32,
    scale: f32,
) -> f32 {
    let mut bottom = y;
    p.group("legend");
    if let (false, Some((lo, hi))) = (c.cells.obstacles, c.cells.range) {
        let bar = Rect::new(x, bottom, em * 1.3, em * 9.0);
        let used = annotate::colour_bar(
            p,
            bar,
            em,
            "Elevation",
            &elevation_ramp,
            (f64::from(lo), f64::from(hi)),
            "m",
        );
        bottom = used.bottom() + em * 0.6;
    }
    let owned = legend_items(c);
    let items: Vec<LegendItem<'_>> = owned.iter().map(|(s, l)| LegendItem::new(*s, l)).collect();
    if !items.is_empty() {
        bottom = annotate::legend(p, (x, bottom), em, w, &items).bottom() + em * 0.8;
    }
    p.end_group();
    if c.north_up {
        p.group("north-arrow");
        let h = em * 3.2;
        annotate::north_arrow(p, x + em * 0.8, bottom, h);
        bottom += h + em * 0.8;
        p.end_group();
    }
    p.group("scale-bar");
    let per_px = c.cell_size / f64::from(scale);
    bottom = annotate::scale_bar(p, x, bottom, em, per_px, w - em, c.distance).bottom();
    p.end_group();
    bottom
}

#[allow(
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    clippy::cast_precision_loss
)]
fn layout(c: &Content<'_>, opts: &RenderOptions) -> Layout {
    let raster = &c.input.raster;
    let mut l = frame(opts.size, (raster.width(), raster.height()), |size, em| {
        annotate::title_box(
            &mut NullPainter,
            Rect::new(0.0, 0.0, size, 0.0),
            em,
            title(c),
            &title_lines(c),
        )
        .h
    });
    let panel_h = draw_panel(&mut NullPainter, c, l.panel, l.em, l.panel_w, l.scale) - l.map.y;
    let width = l.panel.0 + l.panel_w + l.margin;
    l.width = width as usize;
    l.height = (l.map.y + l.map.h.max(panel_h) + l.margin).ceil() as usize;
    l
}

/// Everything but the map's background: path, markers, labels, title box and panel.
#[allow(clippy::cast_precision_loss)]
fn draw_overlay(p: &mut dyn Painter, c: &Content<'_>, l: &Layout) {
    p.stroke_rect(
        Rect::new(l.map.x - 1.0, l.map.y - 1.0, l.map.w + 2.0, l.map.h + 2.0),
        INK,
        1.0,
    );
    let pts: Vec<(f32, f32)> = c
        .input
        .path
        .iter()
        .map(|&(col, row)| {
            (
                l.map.x + (col as f32 + 0.5) * l.scale,
                l.map.y + (row as f32 + 0.5) * l.scale,
            )
        })
        .collect();
    let width = (l.map.w.max(l.map.h) / 230.0).clamp(2.5, l.em * 0.45);
    if pts.len() > 1 {
        p.group("path");
        annotate::cased_line(p, &pts, width, PATH);
        p.end_group();
    }
    if let (Some(&s), Some(&g)) = (pts.first(), pts.last()) {
        p.group("markers");
        let r = (l.em * 0.6).max(width * 1.6);
        let avoid = annotate::densify(&pts, l.em * 0.25);
        for (at, colour, label) in [(s, START, "Start"), (g, GOAL, "Goal")] {
            annotate::marker(p, at, r, colour);
            annotate::point_label(p, at, r + l.em * 0.4, l.em, label, (l.map, &avoid));
        }
        p.end_group();
    }
    p.group("title");
    annotate::title_box(
        p,
        Rect::new(0.0, 0.0, l.width as f32, 0.0),
        l.em,
        title(c),
        &title_lines(c),
    );
    p.end_group();
    draw_panel(p, c, l.panel, l.em, l.panel_w, l.scale);
}

fn map_background(c: &Content<'_>, l: &Layout) -> Canvas {
    let r = c.input.raster;
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let size = (l.map.w as usize, l.map.h as usize);
    terrain::resample(&c.cells, (r.width(), r.height()), size, l.scale)
}

/// Where the pieces of the picture lie, in pixels.
#[derive(Clone, Debug, PartialEq)]
pub struct Regions {
    /// Picture width.
    pub width: usize,
    /// Picture height.
    pub height: usize,
    /// The map (the raster's cells).
    pub map: Rect,
    /// The title box.
    pub title: Rect,
    /// The legend (colour bar and entries).
    pub legend: Rect,
    /// The scale bar with its labels.
    pub scale_bar: Rect,
    /// The north arrow, when the raster is north-up.
    pub north_arrow: Option<Rect>,
}

/// The layout [`render_image`] and [`render_svg`] use for this input.
///
/// # Errors
/// As [`render_image`].
#[allow(clippy::cast_precision_loss)]
pub fn regions(input: &RenderInput<'_>, opts: &RenderOptions) -> Result<Regions, IoError> {
    check(input)?;
    let c = content(input, opts);
    let l = layout(&c, opts);
    let mut b = paint::BoundsPainter::default();
    draw_overlay(&mut b, &c, &l);
    let get = |name: &str| b.get(name).unwrap_or_default();
    Ok(Regions {
        width: l.width,
        height: l.height,
        map: l.map,
        title: get("title"),
        legend: get("legend"),
        scale_bar: get("scale-bar"),
        north_arrow: b.get("north-arrow"),
    })
}

/// Renders the picture.
///
/// # Errors
/// [`IoErrorKind::InvalidInput`](crate::IoErrorKind::InvalidInput) if a mask has the wrong length
/// or a path cell is outside the raster.
#[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
pub fn render_image(input: &RenderInput<'_>, opts: &RenderOptions) -> Result<Image, IoError> {
    check(input)?;
    let c = content(input, opts);
    let l = layout(&c, opts);
    let mut canvas = Canvas::new(l.width, l.height, PAPER);
    let bg = map_background(&c, &l);
    let (x0, y0) = (l.map.x as usize, l.map.y as usize);
    for (i, row) in bg.px.chunks(bg.width).enumerate() {
        let at = (y0 + i) * l.width + x0;
        canvas.px[at..at + bg.width].copy_from_slice(row);
    }
    draw_overlay(&mut canvas, &c, &l);
    Ok(canvas.to_image())
}

impl Canvas {
    /// The canvas as an 8-bit RGB image, ready for [`encode_png`].
    ///
    /// ```
    /// use lstar_io::render::{encode_png, paint::{Canvas, WHITE}};
    /// let image = Canvas::new(8, 4, WHITE).to_image();
    /// assert_eq!((image.width, image.height, image.rgb[0]), (8, 4, 255));
    /// assert_eq!(&encode_png(&image).unwrap()[1..4], b"PNG");
    /// ```
    #[must_use]
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    pub fn to_image(&self) -> Image {
        let rgb = self
            .px
            .iter()
            .flat_map(|p| p.map(|v| v.round().clamp(0.0, 255.0) as u8))
            .collect();
        Image {
            width: self.width as u32,
            height: self.height as u32,
            rgb,
        }
    }
}

/// Encodes an image as RGB PNG (adaptive filters).
///
/// # Errors
/// [`IoErrorKind::Png`](crate::IoErrorKind::Png) if encoding fails.
pub fn encode_png(image: &Image) -> Result<Vec<u8>, IoError> {
    encode(image, &image.rgb, None)
}

/// Encodes an image as an indexed PNG of 256 colours: the picture's key colours (path,
/// markers, ink, paper, legend swatches) kept exact, the rest chosen by `NeuQuant`.
///
/// # Errors
/// [`IoErrorKind::Png`](crate::IoErrorKind::Png) if encoding fails.
#[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
pub fn encode_png_palette(image: &Image) -> Result<Vec<u8>, IoError> {
    let keys: Vec<[u8; 3]> = key_colours()
        .iter()
        .map(|c| c.map(|v| v.round().clamp(0.0, 255.0) as u8))
        .collect();
    let rgba: Vec<u8> = image
        .rgb
        .chunks_exact(3)
        .flat_map(|p| [p[0], p[1], p[2], 255])
        .collect();
    let quant = color_quant::NeuQuant::new(10, 256 - keys.len(), &rgba);
    // At most 256 entries, so every index fits a byte.
    let indices: Vec<u8> = rgba
        .chunks_exact(4)
        .map(|p| {
            keys.iter()
                .position(|k| k[..] == p[..3])
                .map_or_else(|| quant.index_of(p), |k| 256 - keys.len() + k) as u8
        })
        .collect();
    let mut palette = quant.color_map_rgb();
    palette.resize((256 - keys.len()) * 3, 0);
    palette.extend(keys.iter().flatten());
    encode(image, &indices, Some(palette))
}

/// The flat colours of the annotations, kept exact by [`encode_png_palette`].
fn key_colours() -> [Rgb; 11] {
    [
        PATH,
        START,
        GOAL,
        INK,
        paint::WHITE,
        PAPER,
        terrain::FREE,
        terrain::BLOCKED,
        terrain::NODATA,
        terrain::EXPANDED_SWATCH,
        terrain::UNREACHABLE_SWATCH,
    ]
}

fn encode(image: &Image, data: &[u8], palette: Option<Vec<u8>>) -> Result<Vec<u8>, IoError> {
    let png_err = |e: png::EncodingError| IoError::png(e);
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, image.width, image.height);
        let indexed = palette.is_some();
        if let Some(p) = palette {
            enc.set_color(png::ColorType::Indexed);
            enc.set_palette(p);
        } else {
            enc.set_color(png::ColorType::Rgb);
        }
        enc.set_depth(png::BitDepth::Eight);
        // High compression gains under 1 % on RGB terrain for twice the time; on the small
        // palette files it is worth it.
        enc.set_compression(if indexed {
            png::Compression::High
        } else {
            png::Compression::Balanced
        });
        enc.set_filter(png::Filter::Adaptive);
        let mut writer = enc.write_header().map_err(png_err)?;
        writer.write_image_data(data).map_err(png_err)?;
    }
    Ok(out)
}

/// Renders the picture as PNG bytes.
///
/// # Errors
/// As [`render_image`] and [`encode_png`] (or [`encode_png_palette`] with
/// [`RenderOptions::palette`]).
pub fn render_png(input: &RenderInput<'_>, opts: &RenderOptions) -> Result<Vec<u8>, IoError> {
    let image = render_image(input, opts)?;
    if opts.palette {
        encode_png_palette(&image)
    } else {
        encode_png(&image)
    }
}

/// Renders the picture to a PNG file.
///
/// # Errors
/// As [`render_png`], and [`IoErrorKind::Io`](crate::IoErrorKind::Io) if the file cannot be
/// written.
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

/// Renders an SVG with the PNG's layout: the map's background embedded as a base64 PNG
/// `<image>`, the path, markers, labels, title box, legend, north arrow and scale bar as vector
/// elements in groups named by their `class` (`path`, `markers`, `title`, `legend`,
/// `north-arrow`, `scale-bar`).
///
/// # Errors
/// As [`render_image`].
pub fn render_svg(input: &RenderInput<'_>, opts: &RenderOptions) -> Result<String, IoError> {
    check(input)?;
    let c = content(input, opts);
    let l = layout(&c, opts);
    let bg = encode_png(&map_background(&c, &l).to_image())?;
    let (w, h) = (l.width, l.height);
    let mut s = String::new();
    let _ = writeln!(s, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" width="{w}" height="{h}" viewBox="0 0 {w} {h}">"#
    );
    let _ = writeln!(
        s,
        "  <title>{} ({} x {} cells)</title>",
        paint::xml_escape(title(&c)),
        input.raster.width(),
        input.raster.height()
    );
    let _ = writeln!(
        s,
        r#"  <rect width="{w}" height="{h}" fill="{}"/>"#,
        paint::hex(PAPER)
    );
    let _ = writeln!(
        s,
        r#"  <image x="{}" y="{}" width="{}" height="{}" preserveAspectRatio="none" href="data:image/png;base64,{}" xlink:href="data:image/png;base64,{4}"/>"#,
        l.map.x,
        l.map.y,
        l.map.w,
        l.map.h,
        base64(&bg)
    );
    let mut svg = SvgPainter::default();
    draw_overlay(&mut svg, &c, &l);
    s.push_str(&svg.body);
    s.push_str("</svg>\n");
    Ok(s)
}

/// Renders an SVG file.
///
/// # Errors
/// As [`render_svg`], and [`IoErrorKind::Io`](crate::IoErrorKind::Io) if the file cannot be
/// written.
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
