//! The PNG/SVG renderers (the path files are tested in `export.rs`).
//!
//! Set `LSTAR_IO_RENDER_DIR` to keep the rendered pictures for a look.

use std::path::{Path, PathBuf};

use lstar_io::render::{render_image, RenderInput, RenderOptions, Style};
use lstar_io::{read_raster, render_png, render_svg, GeoTransform, IoError, Raster, ReadOptions};

fn keep(name: &str, bytes: &[u8]) {
    if let Some(dir) = std::env::var_os("LSTAR_IO_RENDER_DIR") {
        std::fs::write(Path::new(&dir).join(name), bytes).unwrap();
    }
}

#[test]
fn render_small_grid_is_upscaled_and_marks_path() {
    let raster = Raster::new(4, 4, vec![0.0f32; 16]).unwrap();
    let mut data = raster.into_data();
    data[5] = f32::NAN;
    data[6] = f32::NAN;
    let raster = Raster::new(4, 4, data).unwrap();
    let path = [(0, 0), (1, 0), (2, 0), (3, 1), (3, 2), (3, 3)];
    let expanded: Vec<bool> = (0..16).map(|i| i % 3 == 0).collect();
    let input = RenderInput {
        raster: &raster,
        path: &path,
        expanded: Some(&expanded),
        unreachable: None,
    };
    let img = render_image(&input, &RenderOptions::default()).unwrap();
    assert_eq!((img.width, img.height), (512, 512));
    // The start cell centre is the green start marker; a blocked cell far from the path is dark.
    let px = |x: u32, y: u32| {
        let i = ((y * img.width + x) * 3) as usize;
        [img.rgb[i], img.rgb[i + 1], img.rgb[i + 2]]
    };
    let s = px(64, 64);
    assert!(s[1] > 150 && s[0] < 80, "start marker {s:?}");
    let b = px(150, 150);
    assert!(b.iter().all(|&c| c < 90), "blocked cell {b:?}");
    keep(
        "grid4.png",
        &render_png(&input, &RenderOptions::default()).unwrap(),
    );
    let svg = render_svg(&input, &RenderOptions::default()).unwrap();
    assert!(
        svg.contains("<polyline")
            && svg.contains("data:image/png;base64,")
            && svg.contains("expanded")
    );
    keep("grid4.svg", svg.as_bytes());
}

#[test]
fn render_terrain_downsamples_and_checks_inputs() {
    // A generated 3000 x 1000 ridge: downsampled to at most 2048 px wide.
    let (w, h) = (3000usize, 1000usize);
    let data: Vec<f32> = (0..w * h)
        .map(|i| {
            let (x, y) = ((i % w) as f32, (i / w) as f32);
            400.0 * ((x / 300.0).sin() * (y / 200.0).cos()) + 0.2 * y
        })
        .collect();
    let raster = Raster::new(w, h, data)
        .unwrap()
        .with_geotransform(GeoTransform::unit(30.0))
        .unwrap();
    let path: Vec<(usize, usize)> = (0..2900)
        .step_by(10)
        .map(|x| (x + 50, 500 + (x / 10) % 200))
        .collect();
    let unreachable: Vec<bool> = raster.data().iter().map(|&z| z > 350.0).collect();
    let input = RenderInput {
        raster: &raster,
        path: &path,
        expanded: None,
        unreachable: Some(&unreachable),
    };
    let img = render_image(
        &input,
        &RenderOptions {
            style: Style::Terrain,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(
        img.width <= 2048 && img.height <= 2048 && img.width >= 1000,
        "{} x {}",
        img.width,
        img.height
    );
    keep(
        "ridge.png",
        &render_png(&input, &RenderOptions::default()).unwrap(),
    );
    let bad = RenderInput {
        raster: &raster,
        path: &[(w, 0)],
        expanded: None,
        unreachable: None,
    };
    assert!(matches!(
        render_image(&bad, &RenderOptions::default()),
        Err(IoError::InvalidInput { .. })
    ));
    let short = [true; 3];
    let bad = RenderInput {
        raster: &raster,
        path: &[],
        expanded: Some(&short),
        unreachable: None,
    };
    assert!(matches!(
        render_image(&bad, &RenderOptions::default()),
        Err(IoError::InvalidInput { .. })
    ));
}

#[test]
fn render_real_dems_when_available() {
    let Some(data) = std::env::var_os("LSTAR_DATA").map(PathBuf::from) else {
        println!("SKIP: LSTAR_DATA is not set");
        return;
    };
    for name in ["N44W072.hgt", "jacksboro_fault_dem.asc", "aletsch_200m.tif"] {
        let p = data.join("dem").join(name);
        if !p.exists() {
            continue;
        }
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
            raster: &r,
            path: &path,
            expanded: Some(&expanded),
            unreachable: None,
        };
        let png = render_png(&input, &RenderOptions::default()).unwrap();
        keep(&format!("{name}.png"), &png);
    }
}
