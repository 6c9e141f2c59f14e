//! GDAL as the reference: every raster in `$LSTAR_DATA/dem`, and GeoTIFF variants made here with
//! `gdal_translate` (types, compressions, predictors, tiling, byte order, BigTIFF, PixelIsPoint,
//! geographic and projected CRSs), must match GDAL's dimensions, geotransform, nodata, CRS and
//! every cell. Skips with a message when GDAL (or `LSTAR_DATA`) is absent, and fails then under
//! `CI=true` (`testing/external.rs`).

mod gdal_support;

use std::path::{Path, PathBuf};
use std::process::Command;

use gdal_support::{band_f64, external, gdal_or_skip, gdalinfo, run};
use lstar_io::{read_raster, ReadOptions};
use serde_json::Value;

struct Reference {
    width: usize,
    height: usize,
    geotransform: Option<[f64; 6]>,
    nodata: Option<f64>,
    integer: bool,
    epsg: Option<u32>,
    geographic: bool,
    values: Vec<f32>,
}

fn reference(path: &Path, scratch: &Path) -> Reference {
    let info = gdalinfo(path, false);
    let size = info["size"].as_array().unwrap();
    let (width, height) = (
        size[0].as_u64().unwrap() as usize,
        size[1].as_u64().unwrap() as usize,
    );
    let geotransform = info["geoTransform"].as_array().map(|g| {
        let v: Vec<f64> = g.iter().map(|x| x.as_f64().unwrap()).collect();
        [v[0], v[1], v[2], v[3], v[4], v[5]]
    });
    let band = &info["bands"][0];
    let nodata = match &band["noDataValue"] {
        Value::Number(n) => n.as_f64(),
        Value::String(s) => s.parse().ok(),
        _ => None,
    };
    let ty = band["type"].as_str().unwrap();
    let integer = ty.contains("Int") || ty == "Byte";
    let (epsg, geographic) = match info["coordinateSystem"]["wkt"].as_str() {
        Some(wkt) if !wkt.is_empty() => {
            let crs = lstar_io::asc::crs_from_wkt(wkt);
            (crs.epsg, crs.geographic)
        }
        _ => (None, false),
    };
    // Exact: GDAL rounds to Float32 as `as` does.
    #[allow(clippy::cast_possible_truncation)]
    let values: Vec<f32> = band_f64(path, scratch)
        .into_iter()
        .map(|v| v as f32)
        .collect();
    assert_eq!(values.len(), width * height);
    Reference {
        width,
        height,
        geotransform,
        nodata,
        integer,
        epsg,
        geographic,
        values,
    }
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

/// Compares our reader with GDAL on one file; `check_crs` where GDAL knows the CRS from the file.
fn compare(path: &Path, scratch: &Path, check_crs: bool) {
    let want = reference(path, scratch);
    let got = read_raster(path, &ReadOptions::default())
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let name = path.display();
    assert_eq!(
        (got.width(), got.height()),
        (want.width, want.height),
        "{name}: size"
    );
    if let Some(g) = want.geotransform {
        let mine = got.geotransform.to_gdal();
        for k in 0..6 {
            assert!(
                close(mine[k], g[k]),
                "{name}: geotransform {mine:?} vs GDAL {g:?}"
            );
        }
    }
    match (got.nodata, want.nodata) {
        (Some(a), Some(b)) => assert!(
            a == b || (a as f32) == (b as f32) || (a.is_nan() && b.is_nan()),
            "{name}: nodata {a} vs GDAL {b}"
        ),
        (a, b) => assert_eq!(a, b, "{name}: nodata"),
    }
    if check_crs {
        assert_eq!(got.crs.epsg, want.epsg, "{name}: EPSG");
        assert_eq!(got.crs.geographic, want.geographic, "{name}: geographic");
    }
    let nd32 = want.nodata.map(|v| v as f32);
    let mut nodata_cells = 0usize;
    for (i, (&mine, &theirs)) in got.data().iter().zip(&want.values).enumerate() {
        let (col, row) = (i % want.width, i / want.width);
        if theirs.is_nan() || nd32 == Some(theirs) || !theirs.is_finite() {
            assert!(
                mine.is_nan(),
                "{name}: cell ({col}, {row}) is nodata in GDAL ({theirs}), we read {mine}"
            );
            nodata_cells += 1;
        } else if want.integer {
            assert_eq!(mine, theirs, "{name}: cell ({col}, {row})");
        } else {
            assert!(
                mine == theirs || (mine - theirs).abs() <= f32::EPSILON * theirs.abs(),
                "{name}: cell ({col}, {row}): {mine} vs GDAL {theirs}"
            );
        }
    }
    println!(
        "{name}: {} x {}, {nodata_cells} nodata cells, matches GDAL",
        want.width, want.height
    );
}

#[test]
fn shipped_dems_match_gdal() {
    if !gdal_or_skip() {
        return;
    }
    let Some(data) = external::lstar_data("dem").and_then(|d| d.parent().map(Path::to_path_buf))
    else {
        return;
    };
    let scratch = tempfile::tempdir().unwrap();
    let mut n = 0;
    let mut entries: Vec<_> = std::fs::read_dir(data.join("dem"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for path in entries {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("")
            .to_ascii_lowercase();
        match ext.as_str() {
            "tif" | "tiff" | "hgt" => compare(&path, scratch.path(), true),
            // GDAL has no CRS for a .asc without .prj (we guess geographic, see lstar_io::asc).
            "asc" => compare(&path, scratch.path(), path.with_extension("prj").exists()),
            _ => continue,
        }
        n += 1;
    }
    assert!(n >= 4, "expected the shipped DEMs in {}", data.display());
}

#[test]
fn committed_fixtures_match_gdal() {
    if !gdal_or_skip() {
        return;
    }
    let scratch = tempfile::tempdir().unwrap();
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures");
    for name in [
        "tiny.asc",
        "tiny_int16_lzw_tiled.tif",
        "tiny_f32_deflate.tif",
        "lzw_edge_tile_int32.tif",
    ] {
        compare(&dir.join(name), scratch.path(), true);
    }
}

fn translate(src: &Path, dst: &Path, args: &[&str]) {
    run(Command::new("gdal_translate")
        .arg("-q")
        .args(args)
        .arg(src)
        .arg(dst));
}

#[test]
fn geotiff_variants_match_gdal() {
    if !gdal_or_skip() {
        return;
    }
    let scratch = tempfile::tempdir().unwrap();
    let tmp = scratch.path();
    let mut n = 0;
    for (si, (src, win)) in variant_sources().iter().enumerate() {
        for ty in ["Int16", "UInt16", "Int32", "Float32", "Float64"] {
            // The full matrix on the first source; one combination per type on the others.
            let comps: &[&str] = if si == 0 {
                &["NONE", "LZW", "DEFLATE", "PACKBITS"]
            } else {
                &["LZW"]
            };
            let tilings: &[bool] = if si == 0 { &[false, true] } else { &[true] };
            for &comp in comps {
                for &tiled in tilings {
                    let dst = tmp.join(format!("v{si}_{ty}_{comp}_{tiled}.tif"));
                    let args = variant_options(win, ty, comp, tiled);
                    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
                    translate(src, &dst, &refs);
                    compare(&dst, tmp, true);
                    n += 1;
                }
            }
        }
        n += check_extra_variants(&format!("v{si}"), src, win, tmp);
    }
    println!("{n} GeoTIFF variants match GDAL");
}

/// The sources of the variants with their `-srcwin` crops: the shipped DEMs if present, then
/// the committed fixture.
fn variant_sources() -> Vec<(PathBuf, Vec<&'static str>)> {
    let mut sources = Vec::new();
    if let Some(data) = external::data_root() {
        for (name, win) in [
            ("aletsch_200m.tif", "-srcwin 100 80 70 45"),
            ("topotoolbox_bigtujunga_30m.tif", "-srcwin 0 0 150 70"),
            ("lidar_dem_1m.tif", "-srcwin 120 100 40 140"),
        ] {
            let p = data.join("dem").join(name);
            if p.exists() {
                sources.push((p, win.split(' ').collect()));
            }
        }
    } else {
        println!("LSTAR_DATA not set: variants of the committed fixture only");
    }
    sources.push((
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/tiny.asc"),
        Vec::new(),
    ));
    sources
}

/// The `gdal_translate` options of one variant: sample type, compression (with the predictor
/// GDAL would pick: 3 for tiled floats, else 2, for LZW and DEFLATE), and strips or tiles.
fn variant_options(win: &[&str], ty: &str, comp: &str, tiled: bool) -> Vec<String> {
    let float = ty.starts_with("Float");
    let predictor = match (comp, float, tiled) {
        ("LZW" | "DEFLATE", true, true) => Some("3"),
        ("LZW" | "DEFLATE", _, _) => Some("2"),
        _ => None,
    };
    let mut args: Vec<String> = win.iter().map(|s| (*s).to_owned()).collect();
    args.extend([
        "-ot".into(),
        ty.into(),
        "-co".into(),
        format!("COMPRESS={comp}"),
    ]);
    if let Some(p) = predictor {
        args.extend(["-co".into(), format!("PREDICTOR={p}")]);
    }
    let layout = if tiled {
        "-co TILED=YES -co BLOCKXSIZE=32 -co BLOCKYSIZE=16"
    } else {
        "-co TILED=NO -co BLOCKYSIZE=7"
    };
    args.extend(layout.split(' ').map(String::from));
    args
}

/// Byte order, BigTIFF, PixelIsPoint, and CRSs, each from `src`: checked against GDAL, and the
/// CRS and nodata read back. Returns how many variants were checked.
fn check_extra_variants(prefix: &str, src: &Path, win: &[&str], tmp: &Path) -> usize {
    let extra = [
        (
            "bigendian",
            "-co ENDIANNESS=BIG -co COMPRESS=LZW -co PREDICTOR=2",
        ),
        ("bigendian_raw", "-ot Float32 -co ENDIANNESS=BIG"),
        (
            "bigtiff",
            "-co BIGTIFF=YES -co TILED=YES -co COMPRESS=DEFLATE",
        ),
        ("point", "-mo AREA_OR_POINT=Point"),
        ("geographic", "-a_srs EPSG:4326 -a_ullr 7.5 46.7 8.2 46.3"),
        ("projected", "-a_srs EPSG:32632 -a_nodata -5"),
    ];
    for (tag, args) in extra {
        let dst = tmp.join(format!("{prefix}_{tag}.tif"));
        let mut all: Vec<&str> = win.to_vec();
        all.extend(args.split(' '));
        translate(src, &dst, &all);
        compare(&dst, tmp, true);
        let r = read_raster(&dst, &ReadOptions::default()).unwrap();
        match tag {
            "geographic" => assert_eq!((r.crs.epsg, r.crs.geographic), (Some(4326), true)),
            "projected" => {
                assert_eq!((r.crs.epsg, r.crs.geographic), (Some(32632), false));
                assert_eq!(r.nodata, Some(-5.0));
            }
            _ => {}
        }
    }
    extra.len()
}
