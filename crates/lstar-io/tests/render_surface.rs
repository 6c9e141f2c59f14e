//! The cost-surface picture: decoded back, its size, its colour bar and scale bar drawn, the
//! map's colour following the cost along the ramp, isochrones drawn, bad input refused.

use lstar_io::render::paint::Rect;
use lstar_io::render::surface::{
    cost_ramp, render_surface, surface_png, SurfaceInput, SurfacePoint, SOURCE,
};
use lstar_terrain::Raster;

const W: usize = 60;
const H: usize = 40;
const SRC: (usize, usize) = (10, 20);

/// A flat DEM (even hillshade) and the Euclidean distance from `SRC` as the cost; the right
/// quarter is not reached.
fn scene() -> (Raster<f32>, Vec<f64>) {
    let dem = Raster::new(W, H, vec![100f32; W * H]).unwrap();
    #[allow(clippy::cast_precision_loss)]
    let cost = (0..W * H)
        .map(|i| {
            let (c, r) = ((i % W) as f64, (i / W) as f64);
            if c >= 45.0 {
                f64::INFINITY
            } else {
                (c - SRC.0 as f64).hypot(r - SRC.1 as f64)
            }
        })
        .collect();
    (dem, cost)
}

fn input<'a>(
    dem: &'a Raster<f32>,
    cost: &'a [f64],
    levels: Option<&'a [f64]>,
    points: &'a [SurfacePoint],
) -> SurfaceInput<'a> {
    SurfaceInput {
        dem,
        cost,
        unit: "s",
        levels,
        points,
        title: "Accumulated cost",
        caption: "Accumulated cost",
        lines: &[],
    }
}

fn decode(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

fn pixel(rgb: &[u8], width: u32, (x, y): (usize, usize)) -> [u8; 3] {
    let i = (y * width as usize + x) * 3;
    [rgb[i], rgb[i + 1], rgb[i + 2]]
}

/// Distinct colours inside `r`.
#[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
fn colours_in(rgb: &[u8], width: u32, r: Rect) -> usize {
    let mut seen = std::collections::HashSet::new();
    for y in r.y as usize..(r.y + r.h) as usize {
        for x in r.x as usize..(r.x + r.w) as usize {
            seen.insert(pixel(rgb, width, (x, y)));
        }
    }
    seen.len()
}

fn luminance(p: [u8; 3]) -> f64 {
    0.2126 * f64::from(p[0]) + 0.7152 * f64::from(p[1]) + 0.0722 * f64::from(p[2])
}

#[test]
fn the_png_decodes_to_the_requested_size_with_bars_drawn() {
    let (dem, cost) = scene();
    let points = [SurfacePoint {
        cell: SRC,
        label: "S1".into(),
        colour: SOURCE,
    }];
    let bytes = surface_png(&input(&dem, &cost, None, &points), 800).unwrap();
    let (w, h, rgb) = decode(&bytes);
    assert!(w.max(h) <= 800 && w.max(h) >= 700, "{w} x {h}");
    let (_, regions) = render_surface(&input(&dem, &cost, None, &points), 800).unwrap();
    assert!(
        colours_in(&rgb, w, regions.colour_bar) > 20,
        "gradient drawn"
    );
    assert!(
        colours_in(&rgb, w, regions.scale_bar) >= 2,
        "scale bar drawn"
    );
    // The default levels are five round numbers below the largest cost (√(34² + 20²) ≈ 39.4).
    assert_eq!(regions.levels, [5.0, 10.0, 15.0, 20.0, 25.0]);
}

#[test]
#[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
fn colour_follows_the_cost_along_the_ramp() {
    let (dem, cost) = scene();
    let (image, regions) = render_surface(&input(&dem, &cost, Some(&[]), &[]), 900).unwrap();
    let m = regions.map;
    let scale = f64::from(m.w) / W as f64;
    let at = |c: usize| {
        let x = (f64::from(m.x) + (c as f64 + 0.5) * scale) as usize;
        let y = (f64::from(m.y) + (SRC.1 as f64 + 0.5) * scale) as usize;
        pixel(&image.rgb, image.width, (x, y))
    };
    // Along the source's row, eastwards: the ramp's lightness rises with the cost.
    let lum: Vec<f64> = (SRC.0..44).map(|c| luminance(at(c))).collect();
    for pair in lum.windows(2) {
        assert!(pair[1] >= pair[0] - 1.0, "{lum:?}");
    }
    assert!(lum[lum.len() - 1] > lum[0] + 60.0, "{lum:?}");
    // The source's cell has the ramp's start colour (on flat ground, shade × ramp).
    let start = cost_ramp(0.0);
    let near = at(SRC.0);
    assert!(
        near[2] > near[1],
        "purple near the source: {near:?} vs {start:?}"
    );
    // Not reached: grey hillshade, channels equal.
    let far = at(55);
    assert_eq!(far[0], far[1]);
    assert_eq!(far[1], far[2]);
}

#[test]
fn isochrones_are_drawn_as_white_lines() {
    let (dem, cost) = scene();
    let (plain, _) = render_surface(&input(&dem, &cost, Some(&[]), &[]), 600).unwrap();
    let (lined, r) = render_surface(&input(&dem, &cost, Some(&[10.0, 20.0]), &[]), 600).unwrap();
    assert_eq!(r.levels, [10.0, 20.0]);
    // The lines are light: pixels that differ are lighter than the plain picture's.
    let lighter = plain
        .rgb
        .chunks_exact(3)
        .zip(lined.rgb.chunks_exact(3))
        .filter(|(a, b)| luminance([b[0], b[1], b[2]]) > luminance([a[0], a[1], a[2]]) + 30.0)
        .count();
    assert!(lighter > 100, "{lighter} lighter pixels");
}

#[test]
fn bad_input_is_refused() {
    let (dem, cost) = scene();
    let short = &cost[1..];
    assert!(render_surface(&input(&dem, short, None, &[]), 600).is_err());
    let outside = [SurfacePoint {
        cell: (W, 0),
        label: String::new(),
        colour: SOURCE,
    }];
    let err = render_surface(&input(&dem, &cost, None, &outside), 600).unwrap_err();
    assert!(err.to_string().contains("outside"), "{err}");
    assert!(render_surface(&input(&dem, &cost, Some(&[5.0, 2.0]), &[]), 600).is_err());
}
