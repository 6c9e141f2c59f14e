//! End-to-end tests of `lstar cost`, `lstar path` and `lstar corridor` on a small generated DEM
//! (40 × 30 cells of 30 m, with nodata holes): outputs checked against single-pair `plan` runs
//! and L* searches, read back by our reader and by GDAL; every bad input exits 2 and writes
//! nothing.

mod support;

#[path = "../../lstar-io/tests/gdal_support/mod.rs"]
mod gdal_support;

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command as Process;

use gdal_support::{band_f64 as gdal_band, gdal_or_skip, gdalinfo, ogrinfo_summary, summary_field};
use lstar_core::LStar;
use lstar_io::ReadOptions;
use lstar_terrain::{CostModel, Neighbourhood, Raster, TerrainSpace};
use serde_json::Value;
use support::{assert_exit, lstar, lstar_on};

const W: usize = 40;
const H: usize = 30;
/// Flags of a direction-dependent model: climbing weighs 2, descending 0.5.
const MODEL: [&str; 4] = ["--uphill-weight", "2", "--downhill-weight", "0.5"];

fn height(c: usize, r: usize) -> Option<f64> {
    #[allow(clippy::cast_precision_loss)]
    let (x, y) = (c as f64, r as f64);
    let hole = (c % 11 == 5 && r % 7 < 3) || (c, r) == (3, 3);
    (!hole).then(|| 40.0 * (x / 6.0).sin() * (y / 5.0).cos() + 2.0 * x)
}

/// Writes the DEM as ESRI ASCII (origin 500000, 4000000; 30 m cells).
fn dem(dir: &Path) -> PathBuf {
    let mut text = format!(
        "ncols {W}\nnrows {H}\nxllcorner 500000\nyllcorner 4000000\ncellsize 30\nNODATA_value -9999\n"
    );
    for r in 0..H {
        let row: Vec<String> = (0..W)
            .map(|c| height(c, r).map_or("-9999".into(), |z| format!("{z:.3}")))
            .collect();
        writeln!(text, "{}", row.join(" ")).unwrap();
    }
    let path = dir.join("dem.asc");
    std::fs::write(&path, text).unwrap();
    path
}

/// The same terrain and model as the command line, for reference searches.
fn space_of(raster: &Raster<f32>) -> TerrainSpace<'_> {
    let model = CostModel::slope_rule()
        .with_up_weight(2.0)
        .unwrap()
        .with_down_weight(0.5)
        .unwrap();
    TerrainSpace::new(raster, Neighbourhood::Eight, model).unwrap()
}

fn read(path: &Path) -> Raster<f32> {
    lstar_io::read_raster(path, &ReadOptions::default()).unwrap()
}

fn json(out: &[u8]) -> Value {
    serde_json::from_slice(out)
        .unwrap_or_else(|e| panic!("not JSON ({e}): {}", String::from_utf8_lossy(out)))
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(1.0)
}

/// `lstar path BACKLINKS --dem DEM`, to add more flags to.
fn walk_back(backlinks: impl AsRef<std::ffi::OsStr>, dem: &Path) -> assert_cmd::Command {
    let mut cmd = lstar_on("path", backlinks);
    cmd.arg("--dem").arg(dem);
    cmd
}

/// `lstar path` from `from` over the backlinks [`run_cost`] wrote in `dir`, under [`MODEL`],
/// writing `geojson`: its JSON report (asserting exit 0).
fn walk_to_geojson(dir: &Path, dem: &Path, from: &str, geojson: &Path) -> Value {
    let out = walk_back(dir.join("back.tif"), dem)
        .args(["--from", from])
        .args(MODEL)
        .arg("--geojson")
        .arg(geojson)
        .arg("--json")
        .output()
        .unwrap();
    assert_exit(&out, 0);
    json(&out.stdout)
}

/// A folder where [`run_cost`] has run, if GDAL is there to check its outputs (else the test
/// skips, or fails under `CI=true`).
fn costed_for_gdal() -> Option<tempfile::TempDir> {
    if !gdal_or_skip() {
        return None;
    }
    let dir = tempfile::tempdir().unwrap();
    run_cost(dir.path(), &[]);
    Some(dir)
}

const SOURCES: [(usize, usize); 3] = [(1, 1), (37, 2), (20, 27)];

/// Runs `cost` from the three sources with every raster output.
fn run_cost(dir: &Path, extra: &[&str]) -> Value {
    let dem = dem(dir);
    let out = lstar_on("cost", &dem)
        .args(["--from", "1,1", "--from", "37,2", "--from", "20,27"])
        .args(MODEL)
        .arg("--out")
        .arg(dir.join("cost.tif"))
        .arg("--backlinks")
        .arg(dir.join("back.tif"))
        .arg("--allocation")
        .arg(dir.join("alloc.tif"))
        .arg("--json")
        .args(extra)
        .output()
        .unwrap();
    assert_exit(&out, 0);
    json(&out.stdout)
}

#[test]
fn surface_and_allocation_equal_single_pair_searches() {
    let dir = tempfile::tempdir().unwrap();
    let report = run_cost(dir.path(), &[]);
    let raster = read(&dem(dir.path()));
    let space = space_of(&raster);
    let cost = read(&dir.path().join("cost.tif"));
    let alloc = read(&dir.path().join("alloc.tif"));
    assert_eq!((cost.width(), cost.height()), (W, H));
    assert_eq!(cost.geotransform, raster.geotransform);
    let search = LStar::default();
    let mut reached = 0u64;
    for r in 0..H {
        for c in 0..W {
            let Some(goal) = space.node(c, r) else {
                continue;
            };
            // Each source alone, by single-pair L* searches.
            let per: Vec<Option<f64>> = SOURCES
                .iter()
                .map(|&(sc, sr)| {
                    let start = space.node(sc, sr).unwrap();
                    space
                        .is_free(c, r)
                        .then(|| search.search(&space, start, goal).unwrap().cost())
                        .flatten()
                })
                .collect();
            let best = per.iter().flatten().copied().fold(f64::INFINITY, f64::min);
            let got = f64::from(*cost.get(c, r).unwrap());
            let a = *alloc.get(c, r).unwrap();
            if best.is_finite() {
                reached += 1;
                assert!(
                    rel(got, best) < 1e-6,
                    "({c}, {r}): surface {got}, best single pair {best}"
                );
                #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
                let s = a as usize;
                assert!((1..=3).contains(&s), "({c}, {r}) allocated to {a}");
                let own = per[s - 1].expect("the allocated source reaches the cell");
                assert!(
                    rel(own, best) < 1e-9,
                    "({c}, {r}): source {s} costs {own}, best {best}"
                );
            } else {
                assert!(got.is_nan(), "({c}, {r}) unreachable but {got}");
                // 0, the allocation's nodata value, reads back as NaN.
                assert!(a.is_nan(), "({c}, {r}) unreachable but allocated to {a}");
            }
        }
    }
    assert_eq!(report["reachable_cells"], reached);
    let per_source: u64 = report["per_source"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap())
        .sum();
    assert_eq!(per_source, reached);
    for phase in ["read_ms", "terrain_ms", "search_ms", "write_ms"] {
        assert!(report[phase].as_f64().unwrap() >= 0.0, "{phase}: {report}");
    }
    assert_eq!(report["outcome"], "exhausted");
}

#[test]
fn gdal_reads_the_same_values_and_georeferencing() {
    let Some(dir) = costed_for_gdal() else {
        return;
    };
    let cost_tif = dir.path().join("cost.tif");
    let info: Value = gdalinfo(&cost_tif, true);
    assert_eq!(info["size"], serde_json::json!([W, H]));
    assert_eq!(
        info["geoTransform"],
        serde_json::json!([500000.0, 30.0, 0.0, 4000900.0, 0.0, -30.0])
    );
    let band = &info["bands"][0];
    assert_eq!(band["type"], "Float64");
    assert_eq!(band["noDataValue"], -1.0);
    // Exact values: GDAL's band equals what the search computed (our reader gives f32).
    let values = gdal_band(&cost_tif, dir.path());
    let raster = read(&dem(dir.path()));
    let space = space_of(&raster);
    let s = space.node(1, 1).unwrap();
    for (c, r) in [(5, 5), (30, 20), (12, 28)] {
        let from_each: f64 = SOURCES
            .iter()
            .filter_map(|&(sc, sr)| {
                LStar::default()
                    .search(
                        &space,
                        space.node(sc, sr).unwrap(),
                        space.node(c, r).unwrap(),
                    )
                    .unwrap()
                    .cost()
            })
            .fold(f64::INFINITY, f64::min);
        assert!(rel(values[r * W + c], from_each) < 1e-9, "({c}, {r})");
    }
    assert_eq!(values[s as usize], 0.0);
    let max = values.iter().copied().fold(f64::MIN, f64::max);
    let stat_max: f64 = band["metadata"][""]["STATISTICS_MAXIMUM"]
        .as_str()
        .unwrap()
        .parse()
        .unwrap();
    assert!(
        rel(stat_max, max) < 1e-9,
        "GDAL's maximum {stat_max}, ours {max}"
    );
    // Backlinks: u8 with 0 at the sources; allocation: u32.
    let links = gdalinfo(&dir.path().join("back.tif"), false);
    assert_eq!(links["bands"][0]["type"], "Byte");
    assert_eq!(links["bands"][0]["noDataValue"], 255.0);
    let alloc = gdalinfo(&dir.path().join("alloc.tif"), false);
    assert_eq!(alloc["bands"][0]["type"], "UInt32");
    assert_eq!(alloc["bands"][0]["noDataValue"], 0.0);
}

#[test]
fn path_from_backlinks_costs_the_surface_value() {
    let dir = tempfile::tempdir().unwrap();
    run_cost(dir.path(), &["--cost-type", "f32"]);
    let dem = dem(dir.path());
    let cost = read(&dir.path().join("cost.tif"));
    for (c, r) in [(10, 10), (35, 25), (0, 29)] {
        let geojson = dir.path().join(format!("p{c}_{r}.geojson"));
        let report = walk_to_geojson(dir.path(), &dem, &format!("{c},{r}"), &geojson);
        let surface = f64::from(*cost.get(c, r).unwrap());
        let walked = report["cost"].as_f64().unwrap();
        assert!(
            rel(walked, surface) < 1e-6,
            "({c}, {r}): path {walked}, surface {surface}"
        );
        let source = report["source"].as_array().unwrap();
        let source = (
            source[0].as_u64().unwrap() as usize,
            source[1].as_u64().unwrap() as usize,
        );
        assert!(SOURCES.contains(&source));
        // The GeoJSON carries plan's properties.
        let feature = json(&std::fs::read(&geojson).unwrap());
        assert_eq!(feature["geometry"]["type"], "LineString");
        for key in [
            "cost",
            "planar_length",
            "surface_length",
            "ascent",
            "descent",
            "max_slope",
            "cells",
            "cumulative_cost",
        ] {
            assert!(!feature["properties"][key].is_null(), "property {key}");
        }
        assert!(rel(feature["properties"]["cost"].as_f64().unwrap(), walked) < 1e-12);
        assert_eq!(feature["properties"]["cost_unit"], "cost");
        // And `plan` between the same cells finds the same cost.
        let plan = lstar_on("plan", &dem)
            .args([
                "--from",
                &format!("{},{}", source.0, source.1),
                "--to",
                &format!("{c},{r}"),
            ])
            .args(MODEL)
            .arg("--json")
            .output()
            .unwrap();
        assert!(rel(json(&plan.stdout)["cost"].as_f64().unwrap(), walked) < 1e-9);
    }
}

#[test]
fn path_walks_many_cells_from_one_search() {
    let dir = tempfile::tempdir().unwrap();
    run_cost(dir.path(), &[]);
    let dem = dem(dir.path());
    std::fs::write(dir.path().join("points.csv"), "col,row\n30,20\n0,29\n").unwrap();
    // The centre of cell (35, 25) in map coordinates (origin 500000, 4000900; 30 m cells).
    let (x, y) = (500_000.0 + 35.5 * 30.0, 4_000_900.0 - 25.5 * 30.0);
    let many = dir.path().join("many.geojson");
    let out = walk_back(dir.path().join("back.tif"), &dem)
        .args(["--from", "10,10", "--from-xy", &format!("{x},{y}")])
        .arg("--points")
        .arg(dir.path().join("points.csv"))
        .args(MODEL)
        .arg("--geojson")
        .arg(&many)
        .arg("--json")
        .output()
        .unwrap();
    assert_exit(&out, 0);
    let report = json(&out.stdout);
    let paths = report["paths"].as_array().unwrap();
    let collection = json(&std::fs::read(&many).unwrap());
    assert_eq!(collection["type"], "FeatureCollection");
    let features = collection["features"].as_array().unwrap();
    let cells = [(10, 10), (35, 25), (30, 20), (0, 29)];
    assert_eq!((paths.len(), features.len()), (cells.len(), cells.len()));
    for (i, (c, r)) in cells.into_iter().enumerate() {
        // Each path is the one a walk from that cell alone gives.
        let single = dir.path().join(format!("one{i}.geojson"));
        let alone = walk_to_geojson(dir.path(), &dem, &format!("{c},{r}"), &single);
        assert_eq!(paths[i], alone, "({c}, {r})");
        assert_eq!(alone["from"], serde_json::json!([c, r]));
        let feature = json(&std::fs::read(&single).unwrap());
        assert_eq!(feature["type"], "Feature");
        assert_eq!(features[i], feature, "({c}, {r})");
        assert_eq!(feature["properties"]["from"], serde_json::json!([c, r]));
        assert_eq!(feature["properties"]["source"], alone["source"]);
        assert_eq!(feature["properties"]["travel"], "from_source");
    }
    let text = walk_back(dir.path().join("back.tif"), &dem)
        .args(["--from", "10,10", "--from", "0,29"])
        .args(MODEL)
        .output()
        .unwrap();
    assert_exit(&text, 0);
    assert_eq!(String::from_utf8_lossy(&text.stdout).lines().count(), 2);
}

/// The backlinks `dir/b.tif` (and cost `dir/c.tif`) of a search from (1, 1) stopped at cost
/// 100, which leaves the far cells unreached.
fn limited_backlinks(dir: &Path, dem: &Path) -> PathBuf {
    let links = dir.join("b.tif");
    let out = lstar_on("cost", dem)
        .args(["--from", "1,1", "--max-cost", "100", "--quiet"])
        .arg("--out")
        .arg(dir.join("c.tif"))
        .arg("--backlinks")
        .arg(&links)
        .output()
        .unwrap();
    assert_exit(&out, 0);
    links
}

#[test]
fn path_refuses_a_bad_cell_among_many() {
    let dir = tempfile::tempdir().unwrap();
    let dem = dem(dir.path());
    let links = limited_backlinks(dir.path(), &dem);
    std::fs::write(dir.path().join("bad.csv"), "col,row\n2,2\n2;3\n").unwrap();
    let (links, dem) = (links.to_str().unwrap(), dem.to_str().unwrap());
    let bad = dir.path().join("bad.csv");
    let geojson = dir.path().join("p.geojson");
    let cases: [(&[&str], &str); 4] = [
        (
            &["--from", "2,2", "--from", "39,29"],
            "--from 39,29: backlinks: cell (39, 29) was not reached",
        ),
        (
            &["--from", "2,2", "--from", "40,2"],
            "--from 40,2: (40, 2) is outside the 40 x 30 raster",
        ),
        (&["--points", bad.to_str().unwrap()], "bad.csv line 3"),
        (
            &[],
            "give the cells to walk from with --from C,R, --from-xy X,Y or --points FILE",
        ),
    ];
    for (flags, needle) in cases {
        let mut args = vec![
            "path",
            links,
            "--dem",
            dem,
            "--geojson",
            geojson.to_str().unwrap(),
        ];
        args.extend_from_slice(flags);
        refused(dir.path(), &args, needle);
    }
}

/// Writes `values` (row-major, on the DEM's grid) as a GeoTIFF with the DEM's georeferencing
/// shifted by `shift` map units east.
fn sources_raster(dir: &Path, name: &str, values: Vec<f32>, shift: f64) -> PathBuf {
    let mut gt = read(&dem(dir)).geotransform;
    gt.origin_x += shift;
    let raster = Raster::new(W, H, values)
        .unwrap()
        .with_geotransform(gt)
        .unwrap();
    let path = dir.join(name);
    let options = lstar_io::geotiff_write::GeoTiffOptions {
        nodata: Some(-9999.0),
        ..Default::default()
    };
    lstar_io::geotiff_write::write_geotiff(&path, &raster, &options).unwrap();
    path
}

#[test]
fn a_raster_of_sources_allocates_its_values() {
    let dir = tempfile::tempdir().unwrap();
    let dem = dem(dir.path());
    // Zone 7 at (1, 1) and (2, 1), zone 3 at (37, 2), nodata at (20, 27): not a source. Zone 5
    // lies on two holes of the DEM, (5, 0) and (3, 3): skipped with a warning.
    let mut values = vec![0.0f32; W * H];
    let cells = [(1, 1, 7.0), (2, 1, 7.0), (37, 2, 3.0), (20, 27, -9999.0)];
    for (c, r, v) in cells.into_iter().chain([(3, 3, 5.0), (5, 0, 5.0)]) {
        values[r * W + c] = v;
    }
    let zones = sources_raster(dir.path(), "zones.tif", values, 0.0);
    let run = |flags: &[&str], out: &str, alloc: &str| {
        let out_path = dir.path().join(out);
        let result = lstar_on("cost", &dem)
            .args(flags)
            .args(MODEL)
            .arg("--out")
            .arg(&out_path)
            .arg("--allocation")
            .arg(dir.path().join(alloc))
            .arg("--json")
            .output()
            .unwrap();
        assert_exit(&result, 0);
        (
            read(&out_path),
            read(&dir.path().join(alloc)),
            json(&result.stdout),
            String::from_utf8_lossy(&result.stderr).into_owned(),
        )
    };
    let (cost, alloc, report, warned) =
        run(&["--sources", zones.to_str().unwrap()], "z.tif", "za.tif");
    let cells = ["--from", "1,1", "--from", "2,1", "--from", "37,2"];
    let (cost_ref, alloc_ref, _, quiet) = run(&cells, "c.tif", "ca.tif");
    assert_eq!(report["per_source"].as_array().unwrap().len(), 3);
    let warning = "2 of its 5 source cells are obstacles (nodata, masked or a barrier) and start \
                   nothing; the first at cell (5, 0)";
    assert!(warned.contains(warning), "{warned}");
    assert!(!quiet.contains("warning"), "{quiet}");
    // The same search as from the three cells; the allocation holds zones, not numbers.
    assert_eq!(cost.data().len(), cost_ref.data().len());
    for (i, (a, b)) in cost.data().iter().zip(cost_ref.data()).enumerate() {
        assert!(
            a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
            "cell {i}"
        );
    }
    let zone_of = |n: f32| match n {
        n if n.is_nan() => f32::NAN,
        1.0 | 2.0 => 7.0,
        3.0 => 3.0,
        other => panic!("source number {other}"),
    };
    let mut seen = BTreeSet::new();
    for (i, (&z, &n)) in alloc.data().iter().zip(alloc_ref.data()).enumerate() {
        let want = zone_of(n);
        assert!(
            z.to_bits() == want.to_bits() || (z.is_nan() && want.is_nan()),
            "cell {i}: {z} {n}"
        );
        if !z.is_nan() {
            seen.insert(z as u32);
        }
    }
    assert_eq!(seen, BTreeSet::from([3, 7]));
}

/// Rasters of sources `cost` refuses (words naming files of [`bad_source_files`]), with what
/// each refusal says.
const BAD_SOURCES: [(&str, &str); 8] = [
    (
        "--sources HOLES",
        "all its 2 source cells are obstacles (nodata, masked or a barrier), the first at cell (5, 0)",
    ),
    // 1200 sources of some 60 bytes each: more than the 53.7 kB the heights and search fit in.
    (
        "--sources ALL --max-memory 0.00005",
        "more than --max-memory 0.00005 GiB",
    ),
    (
        "--sources HALF --allocation ALLOC",
        "cell (1, 1) of the raster of sources: value 0.5 is not a whole number from 1 to 4294967295",
    ),
    // A zone of 16777217 in an int32 file reads as 16777216 in float32: from 2^24 on, a zone
    // may not be the file's.
    (
        "--sources BIG --allocation ALLOC",
        "cell (1, 1) of the raster of sources: value 16777216 is 16777216 (2^24) or more",
    ),
    (
        "--sources GOOD --from 5,5 --allocation ALLOC",
        "--from 5,5: --allocation writes the values of a raster of sources",
    ),
    ("--sources SHIFTED", "differs from the DEM's"),
    ("--sources EMPTY", "no cell holds a source"),
    (
        "--sources SMALL",
        "2 x 2 cells, but the DEM has 40 x 30: a raster of sources must be on the DEM's grid",
    ),
];

/// Writes the DEM and the rasters of [`BAD_SOURCES`] into `dir`, named by their placeholder.
fn bad_source_files(dir: &Path) -> BTreeMap<&'static str, String> {
    let one_at = |v: f32| {
        let mut values = vec![0.0f32; W * H];
        values[W + 1] = v;
        values
    };
    // Two holes of the DEM (`height`).
    let mut holes = vec![0.0f32; W * H];
    (holes[5], holes[3 * W + 3]) = (1.0, 1.0);
    let small = dir.join("small.npy");
    let tiny = Raster::new(2, 2, vec![1.0f32; 4]).unwrap();
    std::fs::write(&small, lstar_io::npy::to_npy(&tiny)).unwrap();
    let rasters = [
        ("DEM", dem(dir)),
        ("HALF", sources_raster(dir, "half.tif", one_at(0.5), 0.0)),
        (
            "SHIFTED",
            sources_raster(dir, "shifted.tif", one_at(1.0), 30.0),
        ),
        (
            "EMPTY",
            sources_raster(dir, "empty.tif", vec![0.0; W * H], 0.0),
        ),
        ("GOOD", sources_raster(dir, "good.tif", one_at(4.0), 0.0)),
        (
            "BIG",
            sources_raster(dir, "big.tif", one_at(16_777_216.0), 0.0),
        ),
        ("HOLES", sources_raster(dir, "holes.tif", holes, 0.0)),
        ("ALL", sources_raster(dir, "all.tif", vec![1.0; W * H], 0.0)),
        ("SMALL", small),
        ("OUT", dir.join("o.tif")),
        ("ALLOC", dir.join("a.tif")),
    ];
    rasters
        .into_iter()
        .map(|(key, path)| (key, path.to_str().unwrap().to_owned()))
        .collect()
}

#[test]
fn bad_rasters_of_sources_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let files = bad_source_files(dir.path());
    for (words, needle) in BAD_SOURCES {
        let mut args = vec!["cost", &files["DEM"], "--out", &files["OUT"]];
        args.extend(
            words
                .split(' ')
                .map(|w| files.get(w).map_or(w, String::as_str)),
        );
        refused(dir.path(), &args, needle);
    }
    let dem = Path::new(&files["DEM"]);
    // The same budget holds the search from one source: the sources made the difference; and
    // without --allocation a value that is no zone is still a source.
    let runs: [&[&str]; 2] = [
        &["--from", "1,1", "--max-memory", "0.00005"],
        &["--sources", &files["HALF"]],
    ];
    for flags in runs {
        let run = lstar_on("cost", dem)
            .args(flags)
            .args(["--quiet", "--out", &files["OUT"]])
            .output()
            .unwrap();
        assert_exit(&run, 0);
    }
}

/// Cells whose costs the `--toward` tests compare with `plan`.
const TRAVELLERS: [(usize, usize); 5] = [(5, 5), (30, 20), (12, 28), (0, 29), (36, 8)];

/// The cost of each `--to` target in a report of `cost`.
fn target_costs(report: &Value) -> Vec<f64> {
    let targets = report["targets"].as_array().unwrap();
    targets
        .iter()
        .map(|t| t["cost"].as_f64().unwrap())
        .collect()
}

#[test]
fn toward_costs_equal_plans_to_the_nearest_source() {
    let (away, toward) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let to: Vec<String> = TRAVELLERS
        .iter()
        .flat_map(|(c, r)| ["--to".to_owned(), format!("{c},{r}")])
        .collect();
    let to: Vec<&str> = to.iter().map(String::as_str).collect();
    let from_sources = target_costs(&run_cost(away.path(), &to));
    let report = run_cost(toward.path(), &[&["--toward"][..], &to].concat());
    assert_eq!(report["travel"], "to_source");
    let to_sources = target_costs(&report);
    let dem = dem(toward.path());
    let allocation = read(&toward.path().join("alloc.tif"));
    let mut nearest_of = Vec::new();
    for (i, &(c, r)) in TRAVELLERS.iter().enumerate() {
        let cell = format!("{c},{r}");
        // Travel to each source, as `plan` from the cell finds it.
        let plans: Vec<f64> = SOURCES
            .iter()
            .map(|&(sc, sr)| plan_cost(&dem, &cell, &format!("{sc},{sr}"), &[]))
            .collect();
        let (nearest, best) = plans
            .iter()
            .copied()
            .enumerate()
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        assert!(
            rel(to_sources[i], best) < 1e-9,
            "({c}, {r}): {to_sources:?} {plans:?}"
        );
        #[allow(clippy::cast_precision_loss)]
        let number = (nearest + 1) as f32;
        assert_eq!(allocation.get(c, r), Some(&number), "({c}, {r})");
        // The path walks from the cell to that source, at the surface's cost.
        let out = walk_back(toward.path().join("back.tif"), &dem)
            .args(["--from", &cell, "--json"])
            .args(MODEL)
            .output()
            .unwrap();
        assert_exit(&out, 0);
        let walked = json(&out.stdout);
        assert_eq!(walked["travel"], "to_source");
        let path = walked["path"].as_array().unwrap();
        let source = SOURCES[nearest];
        nearest_of.push(source);
        assert_eq!(path[0], serde_json::json!([c, r]));
        assert_eq!(
            path[path.len() - 1],
            serde_json::json!([source.0, source.1])
        );
        assert_eq!(walked["source"], serde_json::json!([source.0, source.1]));
        assert!(
            rel(walked["cost"].as_f64().unwrap(), best) < 1e-9,
            "({c}, {r})"
        );
    }
    // Climbing weighs 2 and descending 0.5: the two directions really differ here.
    let differ = from_sources
        .iter()
        .zip(&to_sources)
        .filter(|(a, b)| rel(**a, **b) > 1e-3)
        .count();
    assert!(differ >= 3, "from {from_sources:?}, to {to_sources:?}");
    let text = walk_back(toward.path().join("back.tif"), &dem)
        .args(["--from", "5,5"])
        .args(MODEL)
        .output()
        .unwrap();
    assert_exit(&text, 0);
    let text = String::from_utf8_lossy(&text.stdout);
    let (sc, sr) = nearest_of[0];
    assert!(
        text.contains(&format!("from (5, 5) to source ({sc}, {sr})")),
        "{text}"
    );
}

#[test]
fn rasters_say_which_way_their_costs_run() {
    let (away, toward) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    run_cost(away.path(), &[]);
    let iso = toward.path().join("iso.geojson");
    let iso_flags = ["--isochrones", iso.to_str().unwrap(), "--levels", "300,600"];
    run_cost(toward.path(), &[&["--toward"][..], &iso_flags].concat());
    let lines = json(&std::fs::read(&iso).unwrap());
    let features = lines["features"].as_array().unwrap();
    assert!(!features.is_empty());
    assert!(features
        .iter()
        .all(|f| f["properties"]["travel"] == "to_source"));
    let travel = |dir: &Path, name: &str| {
        let items = lstar_io::gdal_metadata::read(&dir.join(name)).unwrap();
        let item = |key: &str| items.iter().find(|(k, _)| k == key).map(|(_, v)| v.clone());
        assert_eq!(item("LSTAR_COST_UNIT").as_deref(), Some("cost"), "{name}");
        item("LSTAR_TRAVEL").unwrap()
    };
    for name in ["cost.tif", "back.tif", "alloc.tif"] {
        assert_eq!(travel(away.path(), name), "from_source");
        assert_eq!(travel(toward.path(), name), "to_source");
    }
    // A backlink raster whose travel item is neither value is refused, naming it.
    let links = read(&toward.path().join("back.tif"));
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let codes: Vec<u8> = links
        .data()
        .iter()
        .map(|&v| if v.is_nan() { 255 } else { v as u8 })
        .collect();
    let odd = Raster::new(W, H, codes)
        .unwrap()
        .with_geotransform(links.geotransform)
        .unwrap();
    let options = lstar_io::geotiff_write::GeoTiffOptions {
        nodata: Some(255.0),
        metadata: vec![("LSTAR_TRAVEL".to_owned(), "sideways".to_owned())],
        ..Default::default()
    };
    let odd_path = toward.path().join("odd.tif");
    lstar_io::geotiff_write::write_geotiff(&odd_path, &odd, &options).unwrap();
    let out = walk_back(&odd_path, &dem(toward.path()))
        .args(["--from", "5,5"])
        .output()
        .unwrap();
    assert_exit(&out, 2);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("odd.tif: metadata LSTAR_TRAVEL=sideways: expected"),
        "{stderr}"
    );
    // GDAL reads the same items.
    if gdal_or_skip() {
        let info = gdalinfo(&toward.path().join("cost.tif"), false);
        assert_eq!(info["metadata"][""]["LSTAR_TRAVEL"], "to_source");
        assert_eq!(info["metadata"][""]["LSTAR_COST_UNIT"], "cost");
    }
}

#[test]
fn max_cost_and_targets_stop_early() {
    let dir = tempfile::tempdir().unwrap();
    let full = run_cost(dir.path(), &[]);
    let full_cost = read(&dir.path().join("cost.tif"));
    let limited = run_cost(dir.path(), &["--max-cost", "300"]);
    assert!(limited["reachable_cells"].as_u64() < full["reachable_cells"].as_u64());
    assert!(limited["max_cost"].as_f64().unwrap() <= 300.0);
    let cost = read(&dir.path().join("cost.tif"));
    for (a, b) in cost.data().iter().zip(full_cost.data()) {
        if *b <= 299.9 {
            assert!(rel(f64::from(*a), f64::from(*b)) < 1e-6);
        } else {
            assert!(a.is_nan() || *a <= 300.0, "{a} beyond --max-cost");
        }
    }
    let targets = run_cost(dir.path(), &["--to", "5,5", "--to", "30,20"]);
    assert_eq!(targets["outcome"], "targets_settled");
    assert!(targets["reachable_cells"].as_u64() <= full["reachable_cells"].as_u64());
    for t in targets["targets"].as_array().unwrap() {
        let cell = t["cell"].as_array().unwrap();
        let (c, r) = (
            cell[0].as_u64().unwrap() as usize,
            cell[1].as_u64().unwrap() as usize,
        );
        let want = f64::from(*full_cost.get(c, r).unwrap());
        assert!(rel(t["cost"].as_f64().unwrap(), want) < 1e-6);
    }
}

#[test]
fn text_report_names_each_target_and_whether_it_was_reached() {
    let dir = tempfile::tempdir().unwrap();
    let out = lstar_on("cost", dem(dir.path()))
        .args([
            "--from",
            "1,1",
            "--to",
            "2,2",
            "--to",
            "39,29",
            "--max-cost",
            "100",
        ])
        .arg("--out")
        .arg(dir.path().join("c.tif"))
        .output()
        .unwrap();
    assert_exit(&out, 0);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("target (2, 2): cost "), "{text}");
    assert!(text.contains("target (39, 29): not reached"), "{text}");
}

#[test]
fn sources_csv_with_a_byte_order_mark() {
    // Spreadsheets save CSV with a UTF-8 byte-order mark before the header.
    let dir = tempfile::tempdir().unwrap();
    let dem = dem(dir.path());
    let per_source = |text: &str| {
        let csv = dir.path().join("s.csv");
        std::fs::write(&csv, text).unwrap();
        let out = lstar_on("cost", &dem)
            .arg("--sources")
            .arg(&csv)
            .arg("--out")
            .arg(dir.path().join("c.tif"))
            .arg("--json")
            .output()
            .unwrap();
        assert_exit(&out, 0);
        json(&out.stdout)["per_source"].clone()
    };
    let plain = per_source("col,row\n1,1\n37,2\n");
    assert_eq!(plain.as_array().unwrap().len(), 2);
    assert_eq!(per_source("\u{feff}col,row\n1,1\n37,2\n"), plain);
    assert_eq!(per_source("\u{feff}1,1\n37,2\n"), plain);
}

#[test]
fn isochrones_and_sources_file() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("sources.csv");
    // Map coordinates of the centres of (1, 1) and (37, 2).
    std::fs::write(&csv, "x,y\n500045,4000855\n# a comment\n\n501125,4000825\n").unwrap();
    let iso = dir.path().join("iso.geojson");
    let out = lstar_on("cost", dem(dir.path()))
        .arg("--sources")
        .arg(&csv)
        .args(["--from", "20,27"])
        .args(MODEL)
        .arg("--out")
        .arg(dir.path().join("c.tif"))
        .arg("--isochrones")
        .arg(&iso)
        .args(["--levels", "300,600,1200", "--json"])
        .output()
        .unwrap();
    assert_exit(&out, 0);
    // Same sources as run_cost (the --from source comes first here).
    let per = json(&out.stdout)["per_source"].clone();
    let reference = run_cost(dir.path(), &[])["per_source"].clone();
    let (a, b) = (per.as_array().unwrap(), reference.as_array().unwrap());
    assert_eq!((&a[0], &a[1], &a[2]), (&b[2], &b[0], &b[1]));
    let lines = json(&std::fs::read(&iso).unwrap());
    let features = lines["features"].as_array().unwrap();
    assert_eq!(features.len(), 3);
    assert_eq!(features[1]["properties"]["level"], 600.0);
    assert!(features
        .iter()
        .all(|f| f["properties"]["cost_unit"] == "cost"
            && f["properties"]["travel"] == "from_source"));
    // Vertices lie inside the raster's extent.
    for f in features {
        for line in f["geometry"]["coordinates"].as_array().unwrap() {
            for p in line.as_array().unwrap() {
                let (x, y) = (p[0].as_f64().unwrap(), p[1].as_f64().unwrap());
                assert!(
                    (500_000.0..=501_200.0).contains(&x)
                        && (4_000_000.0..=4_000_900.0).contains(&y)
                );
            }
        }
    }
}

#[test]
fn corridor_equals_two_single_pair_plans() {
    let dir = tempfile::tempdir().unwrap();
    let dem = dem(dir.path());
    let out = lstar_on("corridor", &dem)
        .args(["--from", "1,1", "--to", "38,27"])
        .args(MODEL)
        .arg("--out")
        .arg(dir.path().join("cor.tif"))
        .arg("--json")
        .output()
        .unwrap();
    assert_exit(&out, 0);
    let optimum = json(&out.stdout)["optimum"].as_f64().unwrap();
    let raster = read(&dem);
    let space = space_of(&raster);
    let search = LStar::default();
    let (a, b) = (space.node(1, 1).unwrap(), space.node(38, 27).unwrap());
    assert!(
        rel(
            search.search(&space, a, b).unwrap().cost().unwrap(),
            optimum
        ) < 1e-9
    );
    let excess = read(&dir.path().join("cor.tif"));
    for (c, r) in [(10, 10), (20, 5), (30, 25), (2, 28)] {
        let u = space.node(c, r).unwrap();
        let via = search
            .search(&space, a, u)
            .unwrap()
            .cost()
            .zip(search.search(&space, u, b).unwrap().cost());
        let got = f64::from(*excess.get(c, r).unwrap());
        match via {
            Some((x, y)) => assert!(
                (got - (x + y - optimum)).abs() < 1e-6 * optimum,
                "({c}, {r})"
            ),
            None => assert!(got.is_nan()),
        }
    }
    // --within keeps the cells near the optimum, and the mask marks the same ones.
    let out = lstar_on("corridor", &dem)
        .args(["--from", "1,1", "--to", "38,27", "--within", "5"])
        .args(MODEL)
        .arg("--out")
        .arg(dir.path().join("near.tif"))
        .arg("--mask")
        .arg(dir.path().join("mask.tif"))
        .output()
        .unwrap();
    assert_exit(&out, 0);
    let near = read(&dir.path().join("near.tif"));
    let mask = read(&dir.path().join("mask.tif"));
    for ((n, m), e) in near.data().iter().zip(mask.data()).zip(excess.data()) {
        // Cells at the 5 % edge (within float32 rounding of it) may go either way.
        let e = f64::from(*e);
        let near_edge = (e - 0.05 * optimum).abs() <= 1e-6 * optimum;
        if !near_edge {
            let inside = e <= 0.05 * optimum; // false for NaN (not reached)
            assert_eq!(*m == 1.0, inside);
            assert_eq!(n.is_nan(), !inside);
        }
    }
    assert_eq!(*mask.get(1, 1).unwrap(), 1.0);
}

/// Writes a raster of `value(c, r)` on the DEM's grid as ESRI ASCII.
fn on_dem_grid(path: &Path, value: impl Fn(usize, usize) -> f64) {
    let mut text = format!(
        "ncols {W}\nnrows {H}\nxllcorner 500000\nyllcorner 4000000\ncellsize 30\nNODATA_value -9999\n"
    );
    for r in 0..H {
        let row: Vec<String> = (0..W).map(|c| format!("{}", value(c, r))).collect();
        writeln!(text, "{}", row.join(" ")).unwrap();
    }
    std::fs::write(path, text).unwrap();
}

/// Writes the inputs of the barrier and friction flags into `dir`: a GeoJSON wall down column
/// 20 open below row 24, a mask blocking column 25 but its first five rows, and a friction
/// raster between 1 and 2. Returns their paths.
fn model_flag_files(dir: &Path) -> [PathBuf; 3] {
    let wall = dir.join("wall.geojson");
    // Column 20's centre is x = 500000 + 20.5 · 30; row 24's lower edge is y = 4000150.
    std::fs::write(
        &wall,
        r#"{"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {},
            "geometry": {"type": "LineString",
                         "coordinates": [[500615.0, 4000950.0], [500615.0, 4000160.0]]}}]}"#,
    )
    .unwrap();
    let mask = dir.join("mask.asc");
    on_dem_grid(&mask, |c, r| if c == 25 && r >= 5 { 1.0 } else { 0.0 });
    let friction = dir.join("friction.asc");
    #[allow(clippy::cast_precision_loss)]
    on_dem_grid(&friction, |c, r| 1.0 + ((c * 7 + r * 3) % 5) as f64 / 4.0);
    [wall, mask, friction]
}

/// `plan`'s cost from `from` to `to` under [`MODEL`] and `extra`.
fn plan_cost(dem: &Path, from: &str, to: &str, extra: &[&str]) -> f64 {
    let out = lstar_on("plan", dem)
        .args(["--from", from, "--to", to])
        .args(MODEL)
        .args(extra)
        .arg("--json")
        .output()
        .unwrap();
    assert_exit(&out, 0);
    json(&out.stdout)["cost"].as_f64().unwrap()
}

/// `cost`'s cost at the `--to` target `to` from `from` under [`MODEL`] and `extra`, writing
/// `dir/flags.tif` and `dir/flags_back.tif`.
fn cost_at(dir: &Path, dem: &Path, from: &str, to: &str, extra: &[&str]) -> f64 {
    let out = lstar_on("cost", dem)
        .args(["--from", from, "--to", to])
        .args(MODEL)
        .args(extra)
        .arg("--out")
        .arg(dir.join("flags.tif"))
        .arg("--backlinks")
        .arg(dir.join("flags_back.tif"))
        .arg("--json")
        .output()
        .unwrap();
    assert_exit(&out, 0);
    json(&out.stdout)["targets"][0]["cost"].as_f64().unwrap()
}

#[test]
fn barrier_and_friction_flags_give_plans_costs() {
    let dir = tempfile::tempdir().unwrap();
    let dem = dem(dir.path());
    let [wall, mask, friction] = model_flag_files(dir.path());
    let (wall, mask, friction) = (
        wall.to_str().unwrap(),
        mask.to_str().unwrap(),
        friction.to_str().unwrap(),
    );
    let (from, to) = ("1,10", "38,10");
    let free = cost_at(dir.path(), &dem, from, to, &[]);
    let runs: [&[&str]; 5] = [
        &["--barriers", wall],
        &["--barrier-mask", mask],
        &["--barriers", wall, "--barrier-mask", mask],
        &["--friction", friction],
        &[
            "--friction",
            friction,
            "--friction-mode",
            "rwalk",
            "--friction-lambda",
            "0.5",
        ],
    ];
    for flags in runs {
        let surface = cost_at(dir.path(), &dem, from, to, flags);
        let plan = plan_cost(&dem, from, to, flags);
        assert!(
            rel(surface, plan) <= 1e-9,
            "{flags:?}: cost {surface}, plan {plan}"
        );
        assert!(
            rel(surface, free) > 1e-6,
            "{flags:?}: {surface} is the free cost"
        );
        // `path` under the same flags re-prices its walk to the surface's cost.
        let out = walk_back(dir.path().join("flags_back.tif"), &dem)
            .args(["--from", to])
            .args(MODEL)
            .args(flags)
            .arg("--json")
            .output()
            .unwrap();
        assert_exit(&out, 0);
        let walked = json(&out.stdout)["cost"].as_f64().unwrap();
        assert!(
            rel(walked, surface) <= 1e-9,
            "{flags:?}: path {walked}, cost {surface}"
        );
    }
}

#[test]
fn corridor_with_a_barrier_has_plans_optimum() {
    let dir = tempfile::tempdir().unwrap();
    let dem = dem(dir.path());
    let [wall, ..] = model_flag_files(dir.path());
    let flags = ["--barriers", wall.to_str().unwrap()];
    let corridor = |extra: &[&str]| {
        let out = lstar_on("corridor", &dem)
            .args(["--from", "1,10", "--to", "38,10"])
            .args(MODEL)
            .args(extra)
            .arg("--out")
            .arg(dir.path().join("cor.tif"))
            .arg("--json")
            .output()
            .unwrap();
        assert_exit(&out, 0);
        json(&out.stdout)["optimum"].as_f64().unwrap()
    };
    let walled = corridor(&flags);
    let plan = plan_cost(&dem, "1,10", "38,10", &flags);
    assert!(rel(walled, plan) <= 1e-9, "corridor {walled}, plan {plan}");
    assert!(rel(walled, corridor(&[])) > 1e-6);
}

/// Bad command lines of `cost`, `corridor` and `path`, each with a fragment of the message it
/// must give. The words are split at spaces; the capitalised ones stand for the files of
/// [`bad_input_files`].
const BAD_INPUT: &[(&str, &str)] = &[
    ("cost DEM --out OUT", "no source given"),
    (
        "cost DEM --from 40,0 --out OUT",
        "--from 40,0: source 1 (40, 0) is outside the 40 x 30 raster",
    ),
    (
        "cost DEM --from 1,1 --from 3,3 --out OUT",
        "--from 3,3: source 2 (3, 3) is an obstacle",
    ),
    (
        "cost DEM --from 1,1 --from 2,2 --from 1,1 --out OUT",
        "sources 1 and 3 are the same cell (1, 1)",
    ),
    (
        "cost DEM --from-xy 0,0 --out OUT",
        "--from-xy 0,0: the point (0, 0) is outside the raster",
    ),
    (
        "cost DEM --from 1,1 --max-cost 0 --out OUT",
        "--max-cost 0: expected a finite cost > 0",
    ),
    (
        "cost DEM --from 1,1 --max-cost NaN --out OUT",
        "--max-cost NaN",
    ),
    (
        "cost DEM --from 1,1 --isochrones ISO --levels 5,5 --out OUT",
        "--levels: isochrone levels must increase",
    ),
    (
        "cost DEM --from 1,1 --isochrones ISO --out OUT",
        "--isochrones needs --levels",
    ),
    (
        "cost DEM --from 1,1 --to 3,3 --out OUT",
        "--to 3,3: target cell (3, 3) is an obstacle",
    ),
    (
        "cost DEM --from 1,1 --max-memory 0.00001 --out OUT",
        "KiB, more than --max-memory 0.00001 GiB (which fits about",
    ),
    (
        "cost DEM --sources BAD_CSV --out OUT",
        "bad.csv line 3: expected two comma-separated values",
    ),
    (
        "cost DEM --sources FAR_CSV --out OUT",
        "far.csv line 2: source 2 (99, 2) is outside",
    ),
    // A header claiming 50,000² cells, more than 24 GiB holds: refused from the header, with
    // the size that fits, before the heights are read or allocated. (The default budget is the
    // machine's memory: `the_default_budget_is_the_machines_memory`.)
    (
        "cost HUGE --quiet --max-cells 10000000000 --from 1,1 --out OUT --max-memory 24",
        "more than --max-memory 24 GiB (which fits about 41276 x 41276 cells)",
    ),
    (
        "cost HUGE --json --max-cells 10000000000 --from 1,1 --out OUT --max-memory 24",
        "more than --max-memory 24 GiB (which fits about 36707 x 36707 cells)",
    ),
    // Friction adds 8 bytes per cell (its raster and the space's copy), a barrier 1 (the
    // mask): refused from the header, before the friction or barrier file is read.
    (
        "cost HUGE --quiet --max-cells 10000000000 --friction NOWHERE --from 1,1 --out OUT --max-memory 24",
        "at 23.12 bytes per cell the cost surface needs",
    ),
    (
        "cost HUGE --quiet --max-cells 10000000000 --friction NOWHERE --from 1,1 --out OUT --max-memory 24",
        "(which fits about 33382 x 33382 cells)",
    ),
    (
        "corridor HUGE --quiet --max-cells 10000000000 --barriers NOWHERE --from 1,1 --to 2,2 --out OUT --max-memory 24",
        "more than --max-memory 24 GiB (which fits about 25574 x 25574 cells)",
    ),
    (
        "corridor DEM --from 1,1 --to 2,2 --max-memory NaN --out OUT",
        "--max-memory NaN: expected a size in GiB > 0",
    ),
    (
        "corridor HUGE --quiet --max-cells 10000000000 --from 1,1 --to 2,2 --out OUT --max-memory 24",
        "more than --max-memory 24 GiB (which fits about 25905 x 25905 cells)",
    ),
    (
        "corridor DEM --from 4,2 --to-xy 500135,4000825 --out OUT",
        "--from 4,2 and --to-xy 500135,4000825 are the same cell (4, 2): a corridor needs two different ends",
    ),
    (
        "corridor DEM --from 1,1 --to 2,2 --within 0 --out OUT",
        "--within 0: expected a percentage > 0",
    ),
    (
        "corridor DEM --from 1,1 --to 3,3 --out OUT",
        "--to 3,3: target cell (3, 3) is an obstacle",
    ),
    (
        "corridor DEM --from 1,1 --to 99,2 --out OUT",
        "--to 99,2: target cell (99, 2) is outside the 40 x 30 raster",
    ),
    // An output on an input or on another output, or in a missing folder: refused before the
    // search, the input left as it was.
    (
        "cost DEM --from 1,1 --out DEM",
        "--out DEM_NAME: the output would overwrite the DEM",
    ),
    (
        "cost DEM --sources GOOD_CSV --out GOOD_CSV",
        "the output would overwrite --sources",
    ),
    (
        "cost DEM --from 1,1 --out OUT --backlinks OUT",
        "two outputs on the same file",
    ),
    (
        "cost DEM --from 1,1 --out OUT --isochrones OUT --levels 100",
        "--isochrones OUT_NAME and --out OUT_NAME: two outputs on the same file",
    ),
    (
        "cost DEM --from 1,1 --out MISSING",
        "the folder NO_FOLDER does not exist",
    ),
    (
        "corridor DEM --from 1,1 --to 2,2 --out DEM",
        "the output would overwrite the DEM",
    ),
    (
        "corridor DEM --from 1,1 --to 2,2 --within 5 --out OUT --mask OUT",
        "--mask OUT_NAME and --out OUT_NAME: two outputs on the same file",
    ),
    (
        "path OTHER --dem DEM --from 1,1 --geojson OTHER",
        "the output would overwrite the backlinks",
    ),
    (
        "path OTHER --dem DEM --from 1,1 --geojson DEM",
        "the output would overwrite the DEM",
    ),
    // The barrier and friction flags: a missing file, a raster of another size.
    (
        "cost DEM --from 1,1 --barriers NOWHERE --out OUT",
        "--barriers NOWHERE_NAME",
    ),
    (
        "cost DEM --from 1,1 --barrier-mask OTHER --out OUT",
        "2 x 2 cells, but the DEM has 40 x 30",
    ),
    (
        "cost DEM --from 1,1 --friction NOWHERE --out OUT",
        "--friction NOWHERE_NAME",
    ),
    (
        "cost DEM --from 1,1 --friction SMALL_NPY --out OUT",
        "2 x 2 cells, but the DEM has 40 x 30, and without georeferencing",
    ),
    (
        "cost DEM --from 1,1 --out OUT --barriers OUT",
        "the output would overwrite --barriers",
    ),
    // Backlinks that are not ours, or not of this DEM.
    (
        "path DEM --dem DEM --from 1,1 --geojson GEOJSON",
        "is not a backlink code",
    ),
    (
        "path OTHER --dem DEM --from 1,1 --geojson GEOJSON",
        "is 2 x 2 cells but the DEM is 40 x 30",
    ),
];

#[test]
fn bad_input_exits_2_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let files = bad_input_files(dir.path());
    for (words, needle) in BAD_INPUT {
        let args: Vec<&str> = words
            .split(' ')
            .map(|w| files.get(w).map_or(w, String::as_str))
            .collect();
        let needle = ["DEM_NAME", "OUT_NAME", "NO_FOLDER", "NOWHERE_NAME"]
            .iter()
            .fold((*needle).to_owned(), |n, key| n.replace(key, &files[key]));
        let dem_before = std::fs::read(&files["DEM"]).unwrap();
        refused(dir.path(), &args, &needle);
        assert_eq!(
            std::fs::read(&files["DEM"]).unwrap(),
            dem_before,
            "{args:?}"
        );
    }
}

/// Writes the input files of [`BAD_INPUT`] into `dir`, and names them and the outputs there by
/// their placeholder.
fn bad_input_files(dir: &Path) -> BTreeMap<&'static str, String> {
    let inputs = [
        ("BAD_CSV", "bad.csv", "col,row\n1,1\n2;3\n"),
        ("FAR_CSV", "far.csv", "4,4\n99,2\n"),
        ("GOOD_CSV", "good.csv", "1,1\n"),
        (
            "HUGE",
            "huge.asc",
            "ncols 50000\nnrows 50000\nxllcorner 0\nyllcorner 0\ncellsize 1\n0 0\n",
        ),
        (
            "OTHER",
            "other.asc",
            "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n0 1\n1 1\n",
        ),
    ];
    let path = |name: &str| dir.join(name).to_str().unwrap().to_owned();
    let mut files = BTreeMap::from([
        ("DEM", dem(dir).to_str().unwrap().to_owned()),
        ("OUT", path("out.tif")),
        ("ISO", path("i.geojson")),
        ("GEOJSON", path("p.geojson")),
        ("MISSING", path("no/out.tif")),
        ("NO_FOLDER", path("no")),
        ("NOWHERE", path("nowhere.geojson")),
        ("SMALL_NPY", path("small.npy")),
    ]);
    files.insert("DEM_NAME", files["DEM"].clone());
    files.insert("OUT_NAME", files["OUT"].clone());
    files.insert("NOWHERE_NAME", files["NOWHERE"].clone());
    // Unreferenced, so that it cannot be resampled onto the DEM's grid.
    let small = Raster::new(2, 2, vec![1.0f32; 4]).unwrap();
    std::fs::write(&files["SMALL_NPY"], lstar_io::npy::to_npy(&small)).unwrap();
    for (key, name, text) in inputs {
        std::fs::write(dir.join(name), text).unwrap();
        files.insert(key, path(name));
    }
    files
}

/// Runs a command that must fail with exit 2 and a message containing `needle`, leaving `dir`
/// as it was (no output, no temporary file).
fn refused(dir: &Path, args: &[&str], needle: &str) {
    let listing = || -> BTreeSet<_> {
        std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect()
    };
    let before = listing();
    let out = lstar().args(args).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
    assert!(
        stderr.contains(needle),
        "{args:?}: {stderr:?} lacks {needle:?}"
    );
    let after = listing();
    let written: Vec<_> = after.difference(&before).collect();
    assert!(written.is_empty(), "{args:?} wrote {written:?}");
}

#[test]
fn unreachable_cell_and_no_corridor() {
    let dir = tempfile::tempdir().unwrap();
    let dem = dem(dir.path());
    // A cost limit leaves far cells unreached: walking from one is an error naming it.
    let out = walk_back(limited_backlinks(dir.path(), &dem), &dem)
        .args(["--from", "39,29"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("(39, 29) was not reached"));
}

#[test]
fn cost_function_flag_gives_times_in_seconds() {
    // Tobler's walking time is direction-dependent; the corridor's reverse search must honour it.
    let dir = tempfile::tempdir().unwrap();
    let dem = dem(dir.path());
    let out = lstar_on("cost", &dem)
        .args(["--from", "1,1", "--cost", "tobler", "--json", "--out"])
        .arg(dir.path().join("t.tif"))
        .output()
        .unwrap();
    assert_exit(&out, 0);
    assert_eq!(json(&out.stdout)["cost_unit"], "s");
    let raster = read(&dem);
    let space = TerrainSpace::with_cost(
        std::borrow::Cow::Borrowed(&raster),
        Neighbourhood::Eight,
        CostModel::slope_rule(),
        lstar_terrain::functions::Tobler::on_path(),
        &lstar_terrain::TerrainOptions::default(),
    )
    .unwrap();
    let cost = read(&dir.path().join("t.tif"));
    let (a, b) = (space.node(1, 1).unwrap(), space.node(30, 20).unwrap());
    let single = LStar::default()
        .search(&space, a, b)
        .unwrap()
        .cost()
        .unwrap();
    assert!(rel(f64::from(*cost.get(30, 20).unwrap()), single) < 1e-6);
    let out = lstar_on("corridor", &dem)
        .args([
            "--from", "1,1", "--to", "30,20", "--cost", "tobler", "--json", "--out",
        ])
        .arg(dir.path().join("c.tif"))
        .output()
        .unwrap();
    assert_exit(&out, 0);
    assert!(rel(json(&out.stdout)["optimum"].as_f64().unwrap(), single) < 1e-9);
    let u = space.node(10, 12).unwrap();
    let via = LStar::default()
        .search(&space, a, u)
        .unwrap()
        .cost()
        .unwrap()
        + LStar::default()
            .search(&space, u, b)
            .unwrap()
            .cost()
            .unwrap();
    let corridor = read(&dir.path().join("c.tif"));
    assert!((f64::from(*corridor.get(10, 12).unwrap()) - (via - single)).abs() < 1e-3);
}

/// Width, height and RGB pixels of a PNG.
fn decode_png(path: &Path) -> (usize, usize, Vec<u8>) {
    let file = std::fs::File::open(path).unwrap();
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    buf.truncate(info.buffer_size());
    (info.width as usize, info.height as usize, buf)
}

#[test]
fn cost_and_corridor_write_their_pictures() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("cost.png");
    let png_arg = png.to_str().unwrap();
    run_cost(
        dir.path(),
        &["--png", png_arg, "--png-size", "640", "--levels", "100,200"],
    );
    let (w, h, rgb) = decode_png(&png);
    assert_eq!(w.max(h), 640, "{w} x {h}");
    assert_eq!(rgb.len(), w * h * 3);
    let distinct: std::collections::HashSet<&[u8]> = rgb.chunks_exact(3).collect();
    assert!(distinct.len() > 200, "a coloured map, not a blank page");
    let dem = dem(dir.path());
    let cor = dir.path().join("cor.png");
    let out = lstar_on("corridor", &dem)
        .args(["--from", "1,1", "--to", "38,27", "--within", "20"])
        .arg("--out")
        .arg(dir.path().join("cor.tif"))
        .arg("--png")
        .arg(&cor)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let (w, h, _) = decode_png(&cor);
    assert_eq!(w.max(h), 1200);
    // Bad levels: exit 2, no picture.
    let bad = dir.path().join("bad.png");
    let out = lstar_on("cost", &dem)
        .args(["--from", "1,1", "--levels", "5,2", "--png"])
        .arg(&bad)
        .arg("--out")
        .arg(dir.path().join("bad.tif"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(!bad.exists());
}

/// `lstar path`'s GeoJSON on a DEM with a `.prj` (EPSG:32611) opens in GDAL: one feature, a
/// 3D line string with one vertex per path cell, in WGS 84 (RFC 7946; EPSG:4979 with heights).
#[test]
fn gdal_opens_the_path_geojson() {
    let Some(dir) = costed_for_gdal() else {
        return;
    };
    let dem = dem(dir.path());
    let prj = Path::new(env!("CARGO_MANIFEST_DIR")).join("../lstar-io/tests/fixtures/tiny.prj");
    std::fs::copy(prj, dir.path().join("dem.prj")).unwrap();
    let geojson = dir.path().join("path.geojson");
    walk_to_geojson(dir.path(), &dem, "35,25", &geojson);
    let cells = json(&std::fs::read(&geojson).unwrap())["geometry"]["coordinates"]
        .as_array()
        .unwrap()
        .len();
    assert!(cells > 10);
    let summary = Process::new("ogrinfo")
        .args(["-ro", "-al", "-so"])
        .arg(&geojson)
        .output()
        .unwrap();
    let summary = String::from_utf8_lossy(&summary.stdout).into_owned();
    assert!(summary.contains("Feature Count: 1"), "{summary}");
    // With heights: a 3D line string in WGS 84 with ellipsoidal heights.
    assert!(summary.contains("Geometry: 3D Line String"), "{summary}");
    assert!(summary.contains("ID[\"EPSG\",4979]"), "{summary}");
    let full = Process::new("ogrinfo")
        .args(["-ro", "-al"])
        .arg(&geojson)
        .output()
        .unwrap();
    let full = String::from_utf8_lossy(&full.stdout).into_owned();
    let line = full
        .lines()
        .map(str::trim)
        .find(|l| l.starts_with("LINESTRING"))
        .unwrap_or_else(|| panic!("no LINESTRING in {full}"));
    assert_eq!(line.matches(',').count() + 1, cells, "{line}");
    // WGS 84 longitudes near UTM zone 11's centre (−117°).
    let first = &line[line.find('(').unwrap() + 1..];
    let lon: f64 = first.split_whitespace().next().unwrap().parse().unwrap();
    assert!((-120.0..-114.0).contains(&lon), "{line}");
    // Several cells: one layer of as many features, with the `from` of each.
    let many = dir.path().join("many.geojson");
    let out = walk_back(dir.path().join("back.tif"), &dem)
        .args(["--from", "35,25", "--from", "10,10", "--from", "0,29"])
        .args(MODEL)
        .arg("--geojson")
        .arg(&many)
        .output()
        .unwrap();
    assert_exit(&out, 0);
    let summary = ogrinfo_summary(&many);
    assert_eq!(summary_field(&summary, "Feature Count:"), "3", "{summary}");
    assert!(summary.contains("Geometry: 3D Line String"), "{summary}");
    assert!(summary.contains("from: "), "{summary}");
}

/// A 5000 × 5000 DEM (a gentle slope, 10 m cells) as GeoTIFF: large enough that `lstar cost`
/// runs for seconds.
fn big_dem(dir: &Path) -> PathBuf {
    let side = 5000;
    #[allow(clippy::cast_precision_loss)]
    let z: Vec<f32> = (0..side * side)
        .map(|i| ((i % side) as f32 * 0.3).sin() * 2.0 + (i / side) as f32 * 0.05)
        .collect();
    let gt =
        lstar_io::GeoTransform::from_gdal([500_000.0, 10.0, 0.0, 4_100_000.0, 0.0, -10.0]).unwrap();
    let raster = Raster::new(side, side, z)
        .unwrap()
        .with_geotransform(gt)
        .unwrap();
    let path = dir.join("big.tif");
    lstar_io::geotiff_write::write_geotiff(&path, &raster, &Default::default()).unwrap();
    path
}

#[test]
fn sigint_during_cost_exits_130_and_leaves_no_output() {
    use std::process::Stdio;
    use std::time::{Duration, Instant};
    let dir = tempfile::tempdir().unwrap();
    let dem = big_dem(dir.path());
    let mut child = Process::new(env!("CARGO_BIN_EXE_lstar"))
        .arg("cost")
        .arg(&dem)
        .args([
            "--from",
            "10,10",
            "--from",
            "4000,3000",
            "--quiet",
            "--json",
        ])
        .arg("--out")
        .arg(dir.path().join("cost.tif"))
        .arg("--backlinks")
        .arg(dir.path().join("back.tif"))
        .arg("--allocation")
        .arg(dir.path().join("alloc.tif"))
        .arg("--isochrones")
        .arg(dir.path().join("iso.geojson"))
        .args(["--levels", "1000,2000"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(800));
    assert!(
        child.try_wait().unwrap().is_none(),
        "lstar cost finished before the interrupt; use a bigger DEM"
    );
    let pid = libc::pid_t::try_from(child.id()).unwrap();
    // SAFETY: sending a signal to our own child.
    assert_eq!(unsafe { libc::kill(pid, libc::SIGINT) }, 0);
    let sent = Instant::now();
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("lstar: interrupted"), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(out.stdout.is_empty(), "no report after an interrupt");
    // Reading the DEM and building the terrain are not interruptible; the search polls the
    // flag every 4,096 settlements and the writer between files.
    assert!(
        sent.elapsed() < Duration::from_secs(30),
        "{:?}",
        sent.elapsed()
    );
    let left: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n != "big.tif")
        .collect();
    assert_eq!(left, Vec::<String>::new(), "partial outputs left");
}

/// One source without `--backlinks`: the search keeps neither parents nor sources, and the
/// cost, allocation and counts are those of the run that keeps everything.
#[test]
fn one_source_without_backlinks_gives_the_same_products() {
    let dir = tempfile::tempdir().unwrap();
    let dem = dem(dir.path());
    let run = |name: &str, extra: &[&str]| {
        let out = lstar_on("cost", &dem)
            .args(["--from", "20,27", "--json"])
            .args(MODEL)
            .arg("--out")
            .arg(dir.path().join(format!("{name}.tif")))
            .arg("--allocation")
            .arg(dir.path().join(format!("{name}_alloc.tif")))
            .args(extra)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(0));
        json(&out.stdout)
    };
    let back = dir.path().join("back.tif");
    let full = run("full", &["--backlinks", back.to_str().unwrap()]);
    let lean = run("lean", &[]);
    for key in ["reachable_cells", "max_cost", "per_source", "generated"] {
        assert_eq!(full[key], lean[key], "{key}");
    }
    assert_eq!(lean["per_source"][0], lean["reachable_cells"]);
    for (a, b) in [("full", "lean"), ("full_alloc", "lean_alloc")] {
        let (x, y) = (
            read(&dir.path().join(format!("{a}.tif"))),
            read(&dir.path().join(format!("{b}.tif"))),
        );
        let same = x
            .data()
            .iter()
            .zip(y.data())
            .all(|(p, q)| p == q || (p.is_nan() && q.is_nan()));
        assert!(same, "{a} and {b} differ");
    }
}

#[test]
fn the_default_budget_is_the_machines_memory() {
    let dir = tempfile::tempdir().unwrap();
    let huge = dir.path().join("huge.asc");
    std::fs::write(
        &huge,
        "ncols 50000\nnrows 50000\nxllcorner 0\nyllcorner 0\ncellsize 1\n0 0\n",
    )
    .unwrap();
    let out = lstar_on("cost", &huge)
        .args(["--quiet", "--max-cells", "10000000000", "--from", "1,1"])
        .arg("--out")
        .arg(dir.path().join("o.tif"))
        .output()
        .unwrap();
    assert_exit(&out, 2);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let budget: f64 = stderr
        .split("more than --max-memory ")
        .nth(1)
        .and_then(|rest| rest.split(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no budget named: {stderr}"));
    // The machine's memory (or a container's lower limit) in tenths of a GiB, as lstar-io
    // reads it (its own tests check that reading).
    let default = lstar_io::memory::default_budget_gib();
    assert_eq!(budget.to_bits(), default.to_bits(), "{stderr}");
    if let Some(machine) = lstar_io::memory::machine_gib() {
        assert!(budget <= machine, "{budget} of {machine} GiB");
    }
}

#[test]
fn path_skips_the_unreached_cells_of_a_raster_of_points() {
    let dir = tempfile::tempdir().unwrap();
    let dem = dem(dir.path());
    let links = limited_backlinks(dir.path(), &dem);
    // (2, 2) is reached; (3, 3) is a hole of the DEM and (39, 29) lies beyond the cost limit.
    let mut marks = vec![0.0f32; W * H];
    for (c, r) in [(2, 2), (3, 3), (39, 29)] {
        marks[r * W + c] = 1.0;
    }
    let points = sources_raster(dir.path(), "points.tif", marks, 0.0);
    let routes = dir.path().join("routes.geojson");
    let out = walk_back(links.clone(), &dem)
        .arg("--points")
        .arg(&points)
        .arg("--geojson")
        .arg(&routes)
        .arg("--json")
        .output()
        .unwrap();
    assert_exit(&out, 0);
    let collection = json(&std::fs::read(&routes).unwrap());
    assert_eq!(collection["type"], "FeatureCollection");
    let features = collection["features"].as_array().unwrap();
    assert_eq!(features.len(), 1);
    assert_eq!(features[0]["properties"]["from"], serde_json::json!([2, 2]));
    let alone = walk_back(links.clone(), &dem)
        .args(["--from", "2,2", "--json"])
        .output()
        .unwrap();
    assert_exit(&alone, 0);
    // One path is left, still in a collection: a file of points asks for one.
    assert_eq!(
        json(&out.stdout),
        serde_json::json!({"paths": [json(&alone.stdout)]})
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("2 of its 3 marked cells were not reached (obstacles, or beyond --max-cost) and have no path; the first at cell (3, 3)"),
        "{stderr}"
    );
    // With no marked cell reached there is nothing to write.
    let mut far = vec![0.0f32; W * H];
    far[29 * W + 39] = 1.0;
    let far = sources_raster(dir.path(), "far.tif", far, 0.0);
    let geojson = dir.path().join("p.geojson");
    let out = walk_back(links, &dem)
        .arg("--points")
        .arg(&far)
        .arg("--geojson")
        .arg(&geojson)
        .output()
        .unwrap();
    assert_exit(&out, 2);
    assert!(String::from_utf8_lossy(&out.stderr).contains(
        "none of its 1 marked cells was reached by the backlinks, the first at cell (39, 29)"
    ));
    assert!(!geojson.exists());
}
