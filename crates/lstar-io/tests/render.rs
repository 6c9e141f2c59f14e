//! The PNG/SVG renderers: picture size, and that title, legend, scale bar, north arrow and
//! labels are really drawn where the layout puts them, for a small obstacle grid, a large
//! generated terrain and a geographic raster.
//!
//! Set `LSTAR_IO_RENDER_DIR` to keep the rendered pictures for a look.

#[path = "../../../testing/external.rs"]
mod external;

use std::path::Path;

use lstar_io::render::paint::Rect;
use lstar_io::render::{
    regions, render_image, Image, PathSummary, Regions, RenderInput, RenderOptions, Style,
};
use lstar_io::{
    read_raster, render_png, render_svg, Crs, GeoTransform, IoError, IoErrorKind, Raster,
    ReadOptions,
};

/// The panel and title background.
const PAPER: [u8; 3] = [250, 250, 247];

fn keep(name: &str, bytes: &[u8]) {
    if let Some(dir) = std::env::var_os("LSTAR_IO_RENDER_DIR") {
        std::fs::write(Path::new(&dir).join(name), bytes).unwrap();
    }
}

/// Decodes PNG bytes with the `png` crate: (width, height, RGB).
fn decode(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
    let mut reader = png::Decoder::new(std::io::Cursor::new(bytes))
        .read_info()
        .unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

#[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
fn pixels_in(img: &(u32, u32, Vec<u8>), r: Rect) -> Vec<[u8; 3]> {
    let (w, h, rgb) = img;
    let (x0, y0) = (r.x.max(0.0) as u32, r.y.max(0.0) as u32);
    let (x1, y1) = ((r.right() as u32).min(*w), (r.bottom() as u32).min(*h));
    let mut out = Vec::new();
    for y in y0..y1 {
        for x in x0..x1 {
            let i = ((y * w + x) * 3) as usize;
            out.push([rgb[i], rgb[i + 1], rgb[i + 2]]);
        }
    }
    out
}

/// Pixels of `r` that differ from the paper background.
fn inked(img: &(u32, u32, Vec<u8>), r: Rect) -> usize {
    pixels_in(img, r).iter().filter(|p| **p != PAPER).count()
}

/// Near-black pixels (text, outlines) in `r`.
fn dark(img: &(u32, u32, Vec<u8>), r: Rect) -> usize {
    pixels_in(img, r)
        .iter()
        .filter(|p| p.iter().all(|&c| c < 90))
        .count()
}

fn inside(inner: Rect, outer: Rect) -> bool {
    inner.x >= outer.x - 0.5
        && inner.y >= outer.y - 0.5
        && inner.right() <= outer.right() + 0.5
        && inner.bottom() <= outer.bottom() + 0.5
}

fn disjoint(a: Rect, b: Rect) -> bool {
    a.right() <= b.x || b.right() <= a.x || a.bottom() <= b.y || b.bottom() <= a.y
}

/// Checks a picture against its layout: size, long side, the map's aspect ratio, pieces inside
/// the picture and off the map, and each piece drawn (not blank, with dark text or outlines).
#[allow(clippy::cast_precision_loss)]
fn check_picture(input: &RenderInput<'_>, opts: &RenderOptions, name: &str) -> (Regions, Image) {
    let png = render_png(input, opts).unwrap();
    keep(name, &png);
    let img = decode(&png);
    let reg = regions(input, opts).unwrap();
    assert_eq!((img.0 as usize, img.1 as usize), (reg.width, reg.height));
    let long = img.0.max(img.1);
    assert!(
        long.abs_diff(opts.size) <= 1,
        "{name}: long side {long} for size {}",
        opts.size
    );
    let (w, h) = (input.raster.width() as f32, input.raster.height() as f32);
    assert!(
        (reg.map.w / reg.map.h - w / h).abs() <= 2.0 / reg.map.h.min(reg.map.w),
        "{name}: map {:?} for {w} x {h} cells",
        reg.map
    );
    let whole = Rect::new(0.0, 0.0, img.0 as f32, img.1 as f32);
    let mut pieces = vec![
        ("title", reg.title),
        ("legend", reg.legend),
        ("scale bar", reg.scale_bar),
    ];
    pieces.extend(reg.north_arrow.map(|r| ("north arrow", r)));
    for (piece, r) in &pieces {
        assert!(r.w > 10.0 && r.h > 10.0, "{name}: {piece} {r:?}");
        assert!(
            inside(*r, whole),
            "{name}: {piece} {r:?} outside the picture"
        );
        assert!(
            disjoint(*r, reg.map),
            "{name}: {piece} {r:?} covers the map {:?}",
            reg.map
        );
        let area = (r.w * r.h) as usize;
        let ink = inked(&img, *r);
        assert!(
            ink * 20 > area,
            "{name}: {piece} is blank ({ink} of {area} pixels drawn)"
        );
        assert!(
            dark(&img, *r) > 20,
            "{name}: {piece} has no dark text or outline"
        );
    }
    let image = render_image(input, opts).unwrap();
    assert_eq!(
        image.rgb, img.2,
        "{name}: render_png is render_image encoded"
    );
    (reg, image)
}

fn summary() -> PathSummary<'static> {
    PathSummary {
        cost: 1234.5,
        cost_unit: "s",
        length: 4321.0,
        ascent: 120.0,
        descent: 80.0,
        algorithm: "lstar",
    }
}

fn grid4() -> Raster<f32> {
    let mut data = vec![0.0f32; 16];
    data[5] = f32::NAN;
    data[6] = f32::NAN;
    Raster::new(4, 4, data).unwrap()
}

#[test]
fn small_grid_is_enlarged_with_crisp_cells_and_marked_path() {
    let raster = grid4();
    let path = [(0, 0), (1, 0), (2, 0), (3, 1), (3, 2), (3, 3)];
    let expanded: Vec<bool> = (0..16).map(|i| i % 3 == 0).collect();
    let input = RenderInput {
        path: &path,
        expanded: Some(&expanded),
        summary: Some(summary()),
        ..RenderInput::new(&raster)
    };
    let opts = RenderOptions::default();
    let (reg, img) = check_picture(&input, &opts, "grid4.png");
    // An ungeoreferenced grid has no north.
    assert!(reg.north_arrow.is_none());
    let px = |x: f32, y: f32| {
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let i = ((y as u32 * img.width + x as u32) * 3) as usize;
        [img.rgb[i], img.rgb[i + 1], img.rgb[i + 2]]
    };
    let cell = reg.map.w / 4.0;
    let centre = |c: f32, r: f32| (reg.map.x + (c + 0.5) * cell, reg.map.y + (r + 0.5) * cell);
    // The start cell's centre is the green start marker, the goal's the red one.
    let (sx, sy) = centre(0.0, 0.0);
    let s = px(sx, sy);
    assert!(s[1] > 150 && s[0] < 80, "start marker {s:?}");
    let (gx, gy) = centre(3.0, 3.0);
    let g = px(gx, gy);
    assert!(g[0] > 180 && g[1] < 80, "goal marker {g:?}");
    // Blocked cell (1, 1), off the path and not expanded: dark, and uniform inside (crisp
    // cells, no blur).
    let (bx, by) = centre(1.0, 1.0);
    let (b, b2) = (
        px(bx - cell * 0.3, by),
        px(bx + cell * 0.3, by + cell * 0.3),
    );
    assert!(b.iter().all(|&c| c < 90), "blocked cell {b:?}");
    assert_eq!(b, b2);
    let svg = render_svg(&input, &opts).unwrap();
    keep("grid4.svg", svg.as_bytes());
    check_svg(&svg, &["title", "legend", "scale-bar", "path", "markers"]);
    assert!(svg.contains(">Start<") && svg.contains(">Goal<") && svg.contains("cells<"));
    assert!(
        svg.contains("cost 1234 s (0 h 21 min)"),
        "cost with its unit"
    );
}

/// Parses the SVG as XML and checks the named groups are there and hold elements.
fn check_svg<'a>(svg: &'a str, groups: &[&str]) -> roxmltree::Document<'a> {
    let doc = roxmltree::Document::parse(svg).expect("the SVG is well-formed XML");
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg");
    for class in groups {
        let g = root
            .descendants()
            .find(|n| n.has_tag_name("g") && n.attribute("class") == Some(class))
            .unwrap_or_else(|| panic!("no <g class=\"{class}\">"));
        assert!(g.children().any(|c| c.is_element()), "{class} is empty");
    }
    assert!(root.descendants().any(|n| n.has_tag_name("image")));
    doc
}

#[test]
fn text_is_really_rendered() {
    let raster = grid4();
    let path = [(0, 0), (1, 0), (2, 0), (3, 1)];
    let mut input = RenderInput {
        path: &path,
        title: Some("Route over the pass"),
        ..RenderInput::new(&raster)
    };
    let opts = RenderOptions {
        size: 600,
        ..RenderOptions::default()
    };
    let a = render_image(&input, &opts).unwrap();
    let reg = regions(&input, &opts).unwrap();
    input.title = Some("Another title, longer");
    let b = render_image(&input, &opts).unwrap();
    assert_eq!((a.width, a.height), (b.width, b.height));
    let row_bytes = a.width as usize * 3;
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let (title_top, title_bottom) = (reg.title.y as usize, reg.title.bottom() as usize);
    let differ: Vec<usize> = (0..a.height as usize)
        .filter(|&y| {
            a.rgb[y * row_bytes..(y + 1) * row_bytes] != b.rgb[y * row_bytes..(y + 1) * row_bytes]
        })
        .collect();
    assert!(!differ.is_empty(), "the title string changes the picture");
    assert!(
        differ.iter().all(|&y| y >= title_top && y < title_bottom),
        "only the title box changes: rows {:?}..{:?} vs box {title_top}..{title_bottom}",
        differ.first(),
        differ.last()
    );
}

/// A generated 3000 × 2000 terrain of 30 m cells with a ridge, in a projected CRS.
fn ridge() -> Raster<f32> {
    let (w, h) = (3000usize, 2000usize);
    #[allow(clippy::cast_precision_loss)]
    let data: Vec<f32> = (0..w * h)
        .map(|i| {
            let (x, y) = ((i % w) as f32, (i / w) as f32);
            400.0 * ((x / 300.0).sin() * (y / 200.0).cos()) + 0.2 * y
        })
        .collect();
    let gt = GeoTransform {
        origin_x: 600_000.0,
        origin_y: 5_200_000.0,
        pixel_x: 30.0,
        pixel_y: -30.0,
    };
    Raster::new(w, h, data)
        .unwrap()
        .with_geotransform(gt)
        .unwrap()
        .with_crs(Crs::epsg(32632, false))
}

#[test]
fn large_terrain_is_averaged_down_with_every_piece() {
    let raster = ridge();
    let path: Vec<(usize, usize)> = (0..2900)
        .step_by(10)
        .map(|x| (x + 50, 500 + (x / 10) % 200))
        .collect();
    let unreachable: Vec<bool> = raster.data().iter().map(|&z| z > 350.0).collect();
    let input = RenderInput {
        path: &path,
        unreachable: Some(&unreachable),
        summary: Some(summary()),
        ..RenderInput::new(&raster)
    };
    let opts = RenderOptions {
        style: Style::Terrain,
        ..RenderOptions::default()
    };
    let (reg, _) = check_picture(&input, &opts, "ridge.png");
    assert!(
        reg.north_arrow.is_some(),
        "a projected north-up raster gets a north arrow"
    );
    let svg = render_svg(&input, &opts).unwrap();
    let doc = check_svg(
        &svg,
        &[
            "title",
            "legend",
            "scale-bar",
            "north-arrow",
            "path",
            "markers",
        ],
    );
    let texts: Vec<&str> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text())
        .collect();
    // The legend counts the shut-out cells, thousands apart.
    let n = unreachable.iter().filter(|&&u| u).count().to_string();
    let groups: Vec<String> = n
        .as_bytes()
        .rchunks(3)
        .rev()
        .map(|g| String::from_utf8(g.to_vec()).unwrap())
        .collect();
    let shut_out = format!("shut out by slope ({} cells)", groups.join(" "));
    for want in [
        "Elevation",
        &shut_out,
        "least-cost path",
        "start",
        "goal",
        "N",
    ] {
        assert!(
            texts.contains(&want),
            "SVG text {want:?} missing from {texts:?}"
        );
    }
    assert!(
        !texts.iter().any(|t| t.starts_with("expanded")),
        "no legend entry for an unused colour"
    );
}

/// A bad input is refused, not drawn: a path cell outside the raster, a mask of the wrong length.
#[test]
fn bad_render_input_is_refused() {
    let raster = ridge();
    let opts = RenderOptions::default();
    let bad = RenderInput {
        path: &[(raster.width(), 0)],
        ..RenderInput::new(&raster)
    };
    assert!(matches!(
        render_image(&bad, &opts),
        Err(IoError {
            kind: IoErrorKind::InvalidInput { .. },
            ..
        })
    ));
    let short = [true; 3];
    let bad = RenderInput {
        expanded: Some(&short),
        ..RenderInput::new(&raster)
    };
    assert!(matches!(
        regions(&bad, &opts),
        Err(IoError {
            kind: IoErrorKind::InvalidInput { .. },
            ..
        })
    ));
}

/// A 300 × 200 geographic raster of 3″ cells whose top edge is at `lat`.
fn geographic(lat: f64) -> Raster<f32> {
    let (w, h) = (300usize, 200usize);
    #[allow(clippy::cast_precision_loss)]
    let data: Vec<f32> = (0..w * h)
        .map(|i| 1000.0 + 200.0 * ((i % w) as f32 / 40.0).sin() + (i / w) as f32)
        .collect();
    let d = 3.0 / 3600.0;
    let gt = GeoTransform {
        origin_x: 8.0,
        origin_y: lat,
        pixel_x: d,
        pixel_y: -d,
    };
    Raster::new(w, h, data)
        .unwrap()
        .with_geotransform(gt)
        .unwrap()
        .with_crs(Crs::wgs84())
}

/// Metres per pixel the SVG's scale bar says: its label over its outline's width.
fn scale_bar_metres_per_px(svg: &str) -> f64 {
    let doc = roxmltree::Document::parse(svg).unwrap();
    let g = doc
        .descendants()
        .find(|n| n.attribute("class") == Some("scale-bar"))
        .unwrap();
    let outline = g
        .descendants()
        .find(|n| n.has_tag_name("rect") && n.attribute("fill") == Some("none"))
        .unwrap();
    let width: f64 = outline.attribute("width").unwrap().parse().unwrap();
    let stroke: f64 = outline.attribute("stroke-width").unwrap().parse().unwrap();
    let label = g
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text())
        .find(|t| t.ends_with(" m") || t.ends_with(" km"))
        .unwrap();
    let (number, unit) = label.split_once(' ').unwrap();
    let metres = number.parse::<f64>().unwrap() * if unit == "km" { 1000.0 } else { 1.0 };
    metres / (width + stroke)
}

#[test]
fn geographic_raster_scale_bar_is_in_metres_by_latitude() {
    let opts = RenderOptions::default();
    let mut per_px = Vec::new();
    for lat in [0.0, 60.0] {
        let raster = geographic(lat);
        let path: Vec<(usize, usize)> = (0..150).map(|i| (20 + i, 30 + i / 2)).collect();
        let input = RenderInput {
            path: &path,
            summary: Some(summary()),
            ..RenderInput::new(&raster)
        };
        let (reg, _) = check_picture(&input, &opts, &format!("geographic{lat}.png"));
        assert!(reg.north_arrow.is_some());
        let svg = render_svg(&input, &opts).unwrap();
        check_svg(&svg, &["scale-bar", "north-arrow", "legend", "title"]);
        keep(&format!("geographic{lat}.svg"), svg.as_bytes());
        // Expected: 3″ of longitude at the raster's middle latitude, over the pixels per cell.
        let mid = (lat - 100.0 * 3.0 / 3600.0).to_radians();
        let cell_m = 3.0 / 3600.0 * 111_320.0 * mid.cos();
        let expected = cell_m / (f64::from(reg.map.w) / 300.0);
        let said = scale_bar_metres_per_px(&svg);
        assert!(
            (said / expected - 1.0).abs() < 0.01,
            "lat {lat}: the bar says {said} m/px, the map is {expected} m/px"
        );
        per_px.push(said);
    }
    // At 60° a degree of longitude is half as long.
    assert!((per_px[1] / per_px[0] - 0.5).abs() < 0.01, "{per_px:?}");
}

#[test]
fn png_size_sets_the_long_side() {
    let raster = geographic(45.0);
    let input = RenderInput::new(&raster);
    for size in [400u32, 800, 2000] {
        let opts = RenderOptions {
            size,
            ..RenderOptions::default()
        };
        let (_, img) = check_picture(&input, &opts, &format!("size{size}.png"));
        assert_eq!(img.width.max(img.height), size);
    }
}

#[test]
fn render_real_dems_when_available() {
    for name in ["N44W072.hgt", "jacksboro_fault_dem.asc", "aletsch_200m.tif"] {
        let Some(p) = external::lstar_data(&format!("dem/{name}")) else {
            return;
        };
        let r = read_raster(&p, &ReadOptions::default()).unwrap();
        let (w, h) = (r.width(), r.height());
        let path: Vec<(usize, usize)> = (0..w.min(h) * 3 / 4)
            .map(|i| (w / 8 + i, h / 8 + i * 2 / 3))
            .collect();
        let expanded: Vec<bool> = (0..w * h)
            .map(|i| {
                let (c, rr) = (i % w, i / w);
                c.abs_diff(w / 3) + rr.abs_diff(h / 3) < w / 5
            })
            .collect();
        let input = RenderInput {
            path: &path,
            expanded: Some(&expanded),
            summary: Some(summary()),
            ..RenderInput::new(&r)
        };
        let (reg, _) = check_picture(&input, &RenderOptions::default(), &format!("{name}.png"));
        assert!(reg.north_arrow.is_some(), "{name} is north-up");
    }
}

#[test]
fn palette_png_is_smaller_and_close_to_the_rgb_picture() {
    let raster = geographic(46.0);
    let path: Vec<(usize, usize)> = (0..150).map(|i| (20 + i, 30 + i / 2)).collect();
    let input = RenderInput {
        path: &path,
        ..RenderInput::new(&raster)
    };
    let opts = RenderOptions::default();
    let rgb = render_png(&input, &opts).unwrap();
    let small = render_png(
        &input,
        &RenderOptions {
            palette: true,
            ..opts
        },
    )
    .unwrap();
    keep("palette.png", &small);
    assert!(
        small.len() * 2 < rgb.len(),
        "{} vs {} bytes",
        small.len(),
        rgb.len()
    );
    let mut reader = png::Decoder::new(std::io::Cursor::new(&small[..]))
        .read_info()
        .unwrap();
    let palette = reader.info().palette.as_ref().unwrap().to_vec();
    let mut idx = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut idx).unwrap();
    assert_eq!(info.color_type, png::ColorType::Indexed);
    let exact = render_image(&input, &opts).unwrap();
    assert_eq!((info.width, info.height), (exact.width, exact.height));
    let mut err = 0u64;
    for (i, &k) in idx[..info.buffer_size()].iter().enumerate() {
        let got = &palette[usize::from(k) * 3..usize::from(k) * 3 + 3];
        let want = &exact.rgb[i * 3..i * 3 + 3];
        err += got
            .iter()
            .zip(want)
            .map(|(a, b)| u64::from(a.abs_diff(*b)))
            .sum::<u64>();
    }
    let mean = err as f64 / exact.rgb.len() as f64;
    assert!(mean < 4.0, "mean error {mean} per channel");
    // The goal marker's red is kept exact.
    assert!(palette.chunks(3).any(|c| c == [230, 45, 45]));
}
