//! Isochrones against the cost raster they come from, on random surfaces with unreached cells:
//! every vertex of a line lies between two neighbouring cell centres whose costs bracket its
//! level, and every cell centre lies in the band its cost belongs to (even–odd rule), and in no
//! other.

use lstar_io::isochrones::{check_levels, isochrones, Isochrones};
use lstar_io::{GeoTransform, Raster};
use proptest::prelude::*;
use serde_json::Value;

fn surface(seed: u64, w: usize, h: usize) -> Vec<f64> {
    let mut s = seed;
    let mut unit = move || {
        s = s
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        #[allow(clippy::cast_precision_loss)]
        let u = (s >> 11) as f64 / (1u64 << 53) as f64;
        u
    };
    #[allow(clippy::cast_precision_loss)]
    let (cx, cy) = (unit() * w as f64, unit() * h as f64);
    (0..w * h)
        .map(|i| {
            #[allow(clippy::cast_precision_loss)]
            let (x, y) = ((i % w) as f64, (i / w) as f64);
            if unit() < 0.05 {
                f64::INFINITY
            } else {
                (x - cx).hypot(y - cy) * (1.0 + 0.3 * unit())
            }
        })
        .collect()
}

fn raster(w: usize, h: usize) -> Raster<f32> {
    let gt = GeoTransform {
        origin_x: 500.0,
        origin_y: 9000.0,
        pixel_x: 30.0,
        pixel_y: -30.0,
    };
    Raster::new(w, h, vec![0.0f32; w * h])
        .unwrap()
        .with_geotransform(gt)
        .unwrap()
}

/// Map coordinates to fractional (col, row) of cell centres.
fn to_cell(x: f64, y: f64) -> (f64, f64) {
    ((x - 500.0) / 30.0 - 0.5, (y - 9000.0) / -30.0 - 0.5)
}

fn points(v: &Value) -> Vec<(f64, f64)> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|p| (p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
        .collect()
}

/// Even–odd point-in-polygon over every ring of a MultiPolygon.
fn inside(multi: &Value, (px, py): (f64, f64)) -> bool {
    let mut odd = false;
    for polygon in multi.as_array().unwrap() {
        for ring in polygon.as_array().unwrap() {
            let pts = points(ring);
            for k in 0..pts.len() {
                let (a, b) = (pts[k], pts[(k + 1) % pts.len()]);
                if (a.1 > py) != (b.1 > py) && px < a.0 + (py - a.1) * (b.0 - a.0) / (b.1 - a.1) {
                    odd = !odd;
                }
            }
        }
    }
    odd
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(100))]

    #[test]
    fn line_vertices_lie_between_bracketing_cells(seed in any::<u64>(), w in 3usize..30, h in 3usize..30) {
        let cost = surface(seed, w, h);
        let levels = [2.0, 5.5, 9.0];
        let out = isochrones(&raster(w, h), &cost, &levels, Isochrones::Lines).unwrap();
        let features = out["features"].as_array().unwrap();
        prop_assert_eq!(features.len(), levels.len());
        let at = |c: i64, r: i64| -> f64 {
            if c < 0 || r < 0 || c >= w as i64 || r >= h as i64 { f64::INFINITY } else { cost[r as usize * w + c as usize] }
        };
        for (f, &level) in features.iter().zip(&levels) {
            prop_assert_eq!(f["properties"]["level"].as_f64(), Some(level));
            for line in f["geometry"]["coordinates"].as_array().unwrap() {
                for (x, y) in points(line) {
                    let (c, r) = to_cell(x, y);
                    // The two centres the vertex sits between (it lies on a grid line of centres).
                    let (c0, r0) = (c.floor() as i64, r.floor() as i64);
                    let pair = if (c - c.round()).abs() < 1e-9 {
                        (at(c.round() as i64, r0), at(c.round() as i64, r0 + 1))
                    } else {
                        (at(c0, r.round() as i64), at(c0 + 1, r.round() as i64))
                    };
                    let (lo, hi) = (pair.0.min(pair.1), pair.0.max(pair.1));
                    prop_assert!(lo <= level + 1e-9 && level <= hi + 1e-9 || hi.is_infinite(),
                        "vertex ({}, {}) of level {} between {} and {}", c, r, level, lo, hi);
                }
            }
        }
    }

    #[test]
    fn cell_centres_fall_in_their_band(seed in any::<u64>(), w in 3usize..30, h in 3usize..30) {
        let cost = surface(seed, w, h);
        let levels = [3.0, 6.0, 12.0];
        let out = isochrones(&raster(w, h), &cost, &levels, Isochrones::Bands).unwrap();
        let bands = out["features"].as_array().unwrap();
        let mut placed = 0usize;
        for band in bands {
            let (lo, hi) = (band["properties"]["min"].as_f64().unwrap(), band["properties"]["max"].as_f64().unwrap());
            prop_assert!(lo < hi);
            for (i, &c) in cost.iter().enumerate() {
                if !c.is_finite() { continue; }
                let centre = (500.0 + 30.0 * ((i % w) as f64 + 0.5), 9000.0 - 30.0 * ((i / w) as f64 + 0.5));
                let margin = 1e-6;
                if c > lo + margin && c < hi - margin {
                    prop_assert!(inside(&band["geometry"]["coordinates"], centre), "cell {} (cost {}) not in band {}..{}", i, c, lo, hi);
                    placed += 1;
                } else if c < lo - margin || c > hi + margin {
                    prop_assert!(!inside(&band["geometry"]["coordinates"], centre), "cell {} (cost {}) in band {}..{}", i, c, lo, hi);
                }
            }
        }
        // Every reached cell below the top level was found in some band.
        let expected = cost.iter().filter(|&&c| c < 12.0 - 1e-6 && [3.0, 6.0].iter().all(|l| (c - l).abs() > 1e-6)).count();
        prop_assert_eq!(placed, expected);
    }
}

#[test]
fn bad_levels_are_named() {
    let err = |l: &[f64]| check_levels(l).unwrap_err().to_string();
    assert!(err(&[]).contains("no isochrone level"));
    assert!(err(&[1.0, 1.0]).contains("level 2 = 1 follows 1"));
    assert!(err(&[3.0, 2.0]).contains("must increase"));
    assert!(err(&[0.0]).contains("level 1 = 0 is not a finite number > 0"));
    assert!(err(&[1.0, f64::NAN]).contains("level 2 = NaN"));
    let r = raster(3, 3);
    assert!(isochrones(&r, &[0.0; 8], &[1.0], Isochrones::Lines)
        .unwrap_err()
        .to_string()
        .contains("8 cost values for a 3 x 3 raster"));
}
