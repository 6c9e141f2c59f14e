//! Robustness: bad inputs of every format, out-of-range parameters, bounded memory, thread
//! safety, interrupts, and the `plan` fuzz property on stable Rust. ROBUSTNESS.md (repository
//! root) is the table of these tests: each row names the test that backs it.
//!
//! Every bad file is made at test time in a temporary directory. Every `lstar` run goes through
//! `robust_support::run`, which fails the test if the process panicked.

mod robust_support;

use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use lstar_core::{
    AStar, Algorithm, CsrGraph, Dijkstra, FnSpace, LStar, Limit, Limits, Outcome, Scratch,
};
use lstar_terrain::{CostModel, Neighbourhood, Raster, TerrainSpace};
use robust_support::{
    assert_error, assert_error_unnamed, fixtures, map, npy, npy_header, peak_rss, plan,
    plan_between, png16, pseudo_random, run, tiff, tiff_f32, valid_files, write, write_big_npy,
};
use serde_json::Value;

#[path = "../../../fuzz/plan_check.rs"]
mod plan_check;

/// `lstar scen SCEN`.
fn run_scen(scen: &Path) -> robust_support::Run {
    run(["scen", scen.to_str().unwrap()])
}

/// Writes `text` as `dir/name`, runs `lstar scen` on it and asserts the error names it and
/// every fragment.
fn assert_scen_refused(dir: &Path, name: &str, text: impl AsRef<[u8]>, fragments: &[&str]) {
    let scen = write(dir, name, text);
    assert_error(&run_scen(&scen), &scen, fragments);
}

fn tempdir() -> tempfile::TempDir {
    tempfile::tempdir().unwrap()
}

// ---------------------------------------------------------------------------------------------
// Bad files of every format

#[test]
fn empty_file_of_each_format() {
    let dir = tempdir();
    let cases: [(&str, &[&str]); 6] = [
        (
            "empty.map",
            &["header", "expected a `map` line", "end of file"],
        ),
        (
            "empty.asc",
            &["header field ncols", "expected the field to be present"],
        ),
        ("empty.tif", &["TIFF", "signature"]),
        (
            "N44W072.hgt",
            &["file size", "expected 2·n² bytes", "0 bytes"],
        ),
        ("empty.npy", &["magic (bytes 0-5)", "found nothing"]),
        ("empty.png", &["PNG", "end of file"]),
    ];
    for (name, fragments) in cases {
        let file = write(dir.path(), name, b"");
        assert_error(&plan(&file, &[]), &file, fragments);
    }
    // An empty .scen has no problems; it still needs its map, and the message names both.
    let scen = write(dir.path(), "empty.scen", b"");
    let r = run_scen(&scen);
    assert_error(&r, &scen, &["no map named empty found; searched"]);
    // With the map present, an empty scenario file is zero queries: valid, exit 0.
    write(dir.path(), "empty", map(&["...."]));
    let r = run(["scen", scen.to_str().unwrap(), "--json"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let v: Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(v["queries"], 0);
}

#[test]
fn truncated_file_of_each_format() {
    let dir = tempdir();
    for (ext, file) in valid_files(dir.path()) {
        // Valid as written.
        let ok = plan(&file, &[]);
        assert_eq!(ok.code, 0, "{ext} should plan: {}", ok.stderr);
        let bytes = std::fs::read(&file).unwrap();
        // Cut inside the data (and for the text formats, inside a row).
        let cut = match ext {
            "map" => bytes.len() - 7,
            _ => bytes.len() * 2 / 3,
        };
        std::fs::write(&file, &bytes[..cut]).unwrap();
        let r = plan(&file, &[]);
        let fragments: &[&str] = match ext {
            "map" => &["line", "row"],
            "asc" => &["truncated", "data section (8 x 8 values)"],
            "tif" => &["TIFF"],
            "hgt" => &["file size", "expected 2·n² bytes"],
            "npy" => &["truncated", "the data of 8 x 8 cells"],
            "png" => &["PNG"],
            _ => unreachable!(),
        };
        assert_error(&r, &file, fragments);
    }
    // A .scen cut in the middle of a line.
    assert_scen_refused(
        dir.path(),
        "cut.scen",
        "version 1\n0\tok.map\t4\t4\t0\t0\t3\t3\t4.24264069\n0\tok.map\t4\t4\t0\t",
        &["line 3", "expected 9 fields"],
    );
}

#[test]
fn random_bytes_under_each_extension() {
    let dir = tempdir();
    for seed in 1..=8u64 {
        let bytes = pseudo_random(seed, 64 + 997 * usize::try_from(seed).unwrap());
        for name in ["r.map", "r.asc", "r.tif", "N44W072.hgt", "r.npy", "r.png"] {
            let file = write(dir.path(), name, &bytes);
            assert_error(&plan(&file, &[]), &file, &[]);
        }
        let scen = write(dir.path(), "r.scen", &bytes);
        assert_error(&run_scen(&scen), &scen, &["line"]);
    }
    // Random bytes after a valid magic get past the first check.
    for seed in 1..=8u64 {
        let tail = pseudo_random(seed, 3000);
        let mut tif = b"II*\0\x08\0\0\0".to_vec();
        tif.extend_from_slice(&tail);
        let file = write(dir.path(), "m.tif", &tif);
        assert_error(&plan(&file, &[]), &file, &[]);
        let mut npy = b"\x93NUMPY\x01\x00".to_vec();
        npy.extend_from_slice(&tail);
        let file = write(dir.path(), "m.npy", &npy);
        assert_error(&plan(&file, &[]), &file, &[]);
        let mut png = b"\x89PNG\r\n\x1a\n".to_vec();
        png.extend_from_slice(&tail);
        let file = write(dir.path(), "m.png", &png);
        assert_error(&plan(&file, &[]), &file, &[]);
    }
}

/// CRC-32 (IEEE 802.3), as PNG chunks carry it.
fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = u32::MAX;
    for &b in bytes {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 == 1 {
                (crc >> 1) ^ 0xEDB8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

#[test]
fn header_claiming_1e9_by_1e9_cells() {
    let dir = tempdir();
    let g = "1000000000";
    let map_file = write(
        dir.path(),
        "huge.map",
        format!("type octile\nheight {g}\nwidth {g}\nmap\n....\n"),
    );
    let asc_file = write(
        dir.path(),
        "huge.asc",
        format!("ncols {g}\nnrows {g}\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3\n"),
    );
    let mut npy_bytes = npy_header(1_000_000_000, 1_000_000_000);
    npy_bytes.extend_from_slice(&[0; 16]);
    let npy_file = write(dir.path(), "huge.npy", npy_bytes);
    let tif_file = write(
        dir.path(),
        "huge.tif",
        tiff(1_000_000_000, 1_000_000_000, 32, 3, 1, &[0; 16]),
    );
    let png_file = write(dir.path(), "huge.png", png16(4, 4, |_, _| 0));
    // Patch the PNG's IHDR to claim 10⁹ × 10⁹, with a CRC that matches (the decoder checks it).
    let mut png_bytes = std::fs::read(&png_file).unwrap();
    png_bytes[16..20].copy_from_slice(&1_000_000_000u32.to_be_bytes());
    png_bytes[20..24].copy_from_slice(&1_000_000_000u32.to_be_bytes());
    let crc = crc32(&png_bytes[12..29]);
    png_bytes[29..33].copy_from_slice(&crc.to_be_bytes());
    std::fs::write(&png_file, png_bytes).unwrap();
    let claim = "1000000000 x 1000000000 cells exceeds the cell budget of 268435456 cells";
    for file in [&map_file, &asc_file, &npy_file, &tif_file, &png_file] {
        let t = Instant::now();
        assert_error(&plan(file, &[]), file, &[claim]);
        assert!(t.elapsed() < Duration::from_secs(5), "refused at once");
    }
}

#[test]
fn dimensions_that_disagree_with_the_data() {
    let dir = tempdir();
    let f = write(
        dir.path(),
        "short.map",
        "type octile\nheight 3\nwidth 4\nmap\n....\n....\n",
    );
    assert_error(&plan(&f, &[]), &f, &["line", "row"]);
    let f = write(
        dir.path(),
        "narrow.map",
        "type octile\nheight 2\nwidth 4\nmap\n....\n...\n",
    );
    assert_error(&plan(&f, &[]), &f, &["line 6"]);
    let f = write(
        dir.path(),
        "short.asc",
        "ncols 3\nnrows 3\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3\n4 5 6\n",
    );
    assert_error(
        &plan(&f, &[]),
        &f,
        &["truncated", "the data of 3 x 3 cells"],
    );
    // Enough bytes for the claim, but a value short.
    let f = write(
        dir.path(),
        "few.asc",
        "ncols 3\nnrows 3\nxllcorner 0\nyllcorner 0\ncellsize 1\n100 200 300\n400 500 600\n700 800\n",
    );
    assert_error(
        &plan(&f, &[]),
        &f,
        &["truncated: data section (3 x 3 values) needs at least 9 values but only 8 are present"],
    );
    let f = write(
        dir.path(),
        "long.asc",
        "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2\n4 5\n7 8\n",
    );
    assert_error(
        &plan(&f, &[]),
        &f,
        &["line 8: expected only 4 values (2 x 2)"],
    );
    let mut bytes = npy_header(4, 4);
    bytes.extend(std::iter::repeat_n(0u8, 8 * 4));
    let f = write(dir.path(), "short.npy", bytes);
    assert_error(
        &plan(&f, &[]),
        &f,
        &["truncated", "the data of 4 x 4 cells", "64 bytes"],
    );
    let f = write(dir.path(), "short.tif", tiff(4, 4, 32, 3, 1, &[0; 32]));
    assert_error(&plan(&f, &[]), &f, &[]);
    // 2·n² bytes with n not an integer.
    let f = write(dir.path(), "N10E010.hgt", vec![0u8; 2 * 17]);
    assert_error(&plan(&f, &[]), &f, &["file size"]);
}

// ---------------------------------------------------------------------------------------------
// Heights: NaN and ±Inf are nodata, −0.0 is height 0

fn info_json(file: &Path) -> Value {
    let r = run(["info", file.to_str().unwrap(), "--json"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    serde_json::from_str(&r.stdout).unwrap()
}

#[test]
fn nan_inf_heights_are_nodata_and_negative_zero_is_height_zero() {
    let dir = tempdir();
    // Row 0: NaN +inf -inf -0.0; rows 1-3: -0.0 everywhere.
    let mut z = vec![-0.0f32; 16];
    z[0] = f32::NAN;
    z[1] = f32::INFINITY;
    z[2] = f32::NEG_INFINITY;
    for (name, bytes) in [
        ("special.npy", npy(4, 4, &z)),
        ("special.tif", tiff_f32(4, 4, &z)),
    ] {
        let f = write(dir.path(), name, bytes);
        let v = info_json(&f);
        assert_eq!(v["nodata_cells"], 3, "{name}: {v}");
        assert_eq!(v["min"], 0.0, "{name}");
        assert_eq!(v["max"], 0.0, "{name}");
        for cell in ["0,0", "1,0", "2,0"] {
            let r = plan_between(&f, "3,3", cell, &[]);
            assert_error(&r, &f, &["goal cell", "is an obstacle (nodata"]);
        }
        let r = plan_between(&f, "3,0", "0,3", &["--json"]);
        assert_eq!(r.code, 0, "{name}: {}", r.stderr);
        let v: Value = serde_json::from_str(&r.stdout).unwrap();
        assert_eq!(v["ascent"], 0.0);
        assert_eq!(v["descent"], 0.0);
        assert!(
            (v["cost"].as_f64().unwrap() - (2.0 + 2.0 * 2f64.sqrt())).abs() < 1e-9,
            "{v}"
        );
    }
    // The same in text: "nan", "inf", "-inf" and "-0" parse; the declared NODATA is nodata too.
    let f = write(
        dir.path(),
        "special.asc",
        "ncols 4\nnrows 3\nxllcorner 0\nyllcorner 0\ncellsize 1\nNODATA_value -9999\nnan inf -inf -0\n-0 -0.0 -9999 -0\n-0 0 -0 -0\n",
    );
    let v = info_json(&f);
    assert_eq!(v["nodata_cells"], 4, "{v}");
    assert_eq!(v["min"], 0.0);
    let r = plan_between(&f, "3,0", "0,1", &["--json"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
}

// ---------------------------------------------------------------------------------------------
// GeoTIFF features outside the supported set

#[test]
fn geotiff_unsupported_sample_format_and_compression() {
    let dir = tempdir();
    let complex = write(dir.path(), "complex.tif", tiff(2, 2, 64, 6, 1, &[0; 32]));
    assert_error(
        &plan(&complex, &[]),
        &complex,
        &[
            "unsupported sample type (SampleFormat 6, 64 bits)",
            "gdal_translate -ot Float32",
        ],
    );
    let one_bit = write(dir.path(), "onebit.tif", tiff(8, 2, 1, 1, 1, &[0; 2]));
    assert_error(
        &plan(&one_bit, &[]),
        &one_bit,
        &["unsupported sample type (SampleFormat 1, 1 bits)"],
    );
    let jpeg = write(
        dir.path(),
        "jpeg.tif",
        tiff(2, 2, 16, 1, 7, &[0xff, 0xd8, 0xff, 0xd9]),
    );
    assert_error(
        &plan(&jpeg, &[]),
        &jpeg,
        &["unsupported compression 7", "COMPRESS=DEFLATE"],
    );
    let multi = write(dir.path(), "float16.tif", tiff(2, 2, 16, 3, 1, &[0; 8]));
    assert_error(&plan(&multi, &[]), &multi, &["SampleFormat 3, 16 bits"]);
}

#[test]
fn geotiff_lzw_stream_without_end_code_is_an_error_not_a_panic() {
    // Found by the `geotiff` fuzz target: tiff 0.9.1's LZW reader asserts on it.
    let regression = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fuzz/regressions/geotiff/lzw-no-end-code-panic.tif");
    let dir = tempdir();
    let f = write(dir.path(), "lzw.tif", std::fs::read(regression).unwrap());
    let r = plan(&f, &[]);
    assert_error(
        &r,
        &f,
        &["truncated: an LZW chunk, once decompressed, needs at least"],
    );
}

// ---------------------------------------------------------------------------------------------
// Scenario files

#[test]
fn scen_naming_a_missing_map() {
    let dir = tempdir();
    let scen = write(
        dir.path(),
        "lost.map.scen",
        "version 1\n0\tlost.map\t4\t4\t0\t0\t3\t3\t4.24264069\n",
    );
    let r = run_scen(&scen);
    assert_error(&r, &scen, &["no map named lost.map found; searched"]);
    let searched = r.stderr.split("searched ").nth(1).unwrap().trim();
    let list: Vec<&str> = searched.split(", ").collect();
    let mut unique = list.clone();
    unique.sort_unstable();
    unique.dedup();
    assert_eq!(unique.len(), list.len(), "each path once: {searched}");
}

#[test]
fn scen_points_outside_the_map() {
    let dir = tempdir();
    write(dir.path(), "m.map", map(&["....", "....", "....", "...."]));
    write(dir.path(), "b.map", map(&["..@.", "....", "....", "...."]));
    // (scenario file, its text, fragments of the error)
    let cases: [(&str, &str, &[&str]); 4] = [
        // Outside the size the line itself states: a parse error naming line and field.
        (
            "m.map.scen",
            "version 1\n0\tm.map\t4\t4\t0\t0\t4\t3\t4.2\n",
            &[
                "line 2, field goal",
                "a cell inside the stated 4 x 4 map",
                "(4, 3)",
            ],
        ),
        // Inside the stated size but outside the real map.
        (
            "m.map.scen",
            "version 1\n0\tm.map\t9\t9\t0\t0\t8\t8\t11.3\n",
            &["line 2", "goal (8, 8) is outside the 4 x 4 map", "m.map"],
        ),
        // A field that is not a number.
        (
            "b.map.scen",
            "version 1\n0\tb.map\t4\t4\tx\t0\t3\t3\t4.2\n",
            &["line 2, field start_x", "a non-negative integer", "\"x\""],
        ),
        (
            "b.map.scen",
            "version 1\n0\tb.map\t4\t4\t0\t0\t3\t3\tNaN\n",
            &["line 2, field optimal_length", "a non-negative number"],
        ),
    ];
    for (name, text, fragments) in cases {
        assert_scen_refused(dir.path(), name, text, fragments);
    }
    // A problem on a blocked cell is reported and counted invalid, not fatal (tests/scen.rs).
    let scen = write(
        dir.path(),
        "b.map.scen",
        "version 1\n0\tb.map\t4\t4\t2\t0\t3\t3\t4.2\n",
    );
    let r = run_scen(&scen);
    assert_eq!(r.code, 0, "{}", r.stderr);
    for fragment in [
        "line 2",
        "start (2, 0) is a blocked cell of",
        "b.map",
        "invalid",
    ] {
        assert!(r.stderr.contains(fragment), "{fragment}: {}", r.stderr);
    }
}

// ---------------------------------------------------------------------------------------------
// Start and goal

fn wall_map(dir: &Path) -> std::path::PathBuf {
    // A wall splits the map; (0, 0) and (4, 0) are on different sides.
    write(dir, "wall.map", map(&["..@..", "..@..", "..@..", "..@.."]))
}

#[test]
fn start_or_goal_out_of_bounds() {
    let dir = tempdir();
    let f = wall_map(dir.path());
    // The start/goal messages name the map file (`true`); the flag errors name the flag.
    let cases: [(&[&str], bool, &[&str]); 6] = [
        (
            &["--from", "5,0", "--to", "0,0"],
            true,
            &[
                "start cell (5, 0) is outside the 5 x 4 raster",
                "columns 0..5, rows 0..4",
            ],
        ),
        (
            &["--from", "0,0", "--to", "0,4"],
            true,
            &["goal cell (0, 4) is outside the 5 x 4 raster"],
        ),
        (
            &["--from=-1,0", "--to", "0,0"],
            false,
            &["--from \"-1,0\": expected two numbers"],
        ),
        (
            &["--from", "99999999999999999999,0", "--to", "0,0"],
            false,
            &["--from"],
        ),
        (
            &["--from-xy", "100,100", "--to", "0,0"],
            false,
            &["--from-xy 100,100: the point is outside the raster"],
        ),
        (
            &["--from-xy", "NaN,0", "--to", "0,0"],
            false,
            &["--from-xy NaN,0"],
        ),
    ];
    for (flags, names_the_file, fragments) in cases {
        let mut args = vec!["plan", f.to_str().unwrap()];
        args.extend_from_slice(flags);
        let r = run(args);
        if names_the_file {
            assert_error(&r, &f, fragments);
        } else {
            assert_error_unnamed(&r, fragments);
        }
    }
}

#[test]
fn start_or_goal_on_an_obstacle() {
    let dir = tempdir();
    let f = wall_map(dir.path());
    let r = plan_between(&f, "2,1", "0,0", &[]);
    assert_error(
        &r,
        &f,
        &["start cell (2, 1) is an obstacle", "choose a free cell"],
    );
    let r = plan_between(&f, "0,0", "2,3", &[]);
    assert_error(&r, &f, &["goal cell (2, 3) is an obstacle"]);
}

#[test]
fn start_equal_to_goal_is_a_path_of_one_cell() {
    let dir = tempdir();
    let f = wall_map(dir.path());
    for algo in ["lstar", "astar", "dijkstra"] {
        let r = plan_between(&f, "1,1", "1,1", &["--json", "--algorithm", algo]);
        assert_eq!(r.code, 0, "{}", r.stderr);
        let v: Value = serde_json::from_str(&r.stdout).unwrap();
        assert_eq!(v["found"], true);
        assert_eq!(v["cost"], 0.0);
        assert_eq!(v["path"], serde_json::json!([[1, 1]]));
    }
}

#[test]
fn unreachable_goal_exits_1_with_a_no_path_message() {
    let dir = tempdir();
    let f = wall_map(dir.path());
    let gj = dir.path().join("out.geojson");
    let r = plan_between(&f, "0,0", "4,3", &["--geojson", gj.to_str().unwrap()]);
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(
        r.stdout
            .contains("no path: the goal cannot be reached from the start"),
        "{}",
        r.stdout
    );
    assert!(r.stderr.contains("no path, so") && r.stderr.contains("out.geojson was not written"));
    assert!(!gj.exists());
    // --max-expansions: exit 1 too, with its own message.
    let r = plan_between(&f, "0,0", "1,3", &["--max-expansions", "1"]);
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(
        r.stdout.contains("no path: stopped at --max-expansions"),
        "{}",
        r.stdout
    );
    // The slope rule can cut the map as well: a cliff of 10 m between unit cells.
    let z: Vec<f32> = (0..16)
        .map(|i| if i % 4 >= 2 { 10.0 } else { 0.0 })
        .collect();
    let cliff = write(dir.path(), "cliff.npy", npy(4, 4, &z));
    let r = plan_between(&cliff, "0,0", "3,3", &["--json"]);
    assert_eq!(r.code, 1, "{}", r.stderr);
    let v: Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(v["outcome"], "unreachable");
    assert_eq!(v["found"], false);
}

#[test]
fn unwritable_output_is_an_error_naming_it() {
    let dir = tempdir();
    let f = wall_map(dir.path());
    // Under /proc nothing can be created, even by root: the write itself fails.
    for flag in ["--geojson", "--csv", "--png", "--svg"] {
        let out = format!("/proc/out{}", flag.trim_start_matches('-'));
        let r = plan_between(&f, "0,0", "1,1", &[flag, &out]);
        assert_eq!(r.code, 2, "{flag}: {}", r.stderr);
        assert!(
            r.stderr.starts_with("lstar: error: ")
                && r.stderr
                    .contains(&format!("cannot write {out}: No such file or directory")),
            "{flag}: {}",
            r.stderr
        );
    }
    // A missing folder is refused before the search.
    for flag in ["--geojson", "--csv", "--png", "--svg"] {
        let out = format!("/proc/no-such-dir/out{}", flag.trim_start_matches('-'));
        let r = plan_between(&f, "0,0", "1,1", &[flag, &out]);
        assert_eq!(r.code, 2, "{flag}: {}", r.stderr);
        assert!(
            r.stderr.starts_with("lstar: error: ")
                && r.stderr.contains(&format!(
                    "{flag} {out}: the folder /proc/no-such-dir does not exist"
                )),
            "{flag}: {}",
            r.stderr
        );
    }
    assert_eq!(leftovers(dir.path(), &["wall.map"]), Vec::<String>::new());
}

// ---------------------------------------------------------------------------------------------
// Parameters

#[test]
fn parameters_out_of_range() {
    let dir = tempdir();
    let f = wall_map(dir.path());
    let cases: [(&[&str], &[&str]); 18] = [
        (
            &["--w", "1"],
            &["--w 1", "L* weight w = 1 is outside [0, 1)"],
        ),
        (&["--w", "-0.5"], &["--w -0.5", "outside [0, 1)"]),
        (&["--w", "NaN"], &["--w NaN", "outside [0, 1)"]),
        (
            &["--df", "0"],
            &["--df", "bucket width df = 0 is not a finite number > 0"],
        ),
        (&["--df", "inf"], &["--df", "not a finite number > 0"]),
        (
            &["--algorithm", "astar", "--w", "0.5"],
            &["--w and --df apply to --algorithm lstar only"],
        ),
        (
            &["--uphill-weight", "-1"],
            &["--uphill-weight", "up_weight", "-1", "a finite number >= 0"],
        ),
        (
            &["--downhill-weight", "inf"],
            &["--downhill-weight", "down_weight"],
        ),
        (
            &["--max-slope", "NaN"],
            &["--max-slope / --max-downhill", "max_up", "NaN"],
        ),
        (
            &["--max-slope", "-1"],
            &["--max-slope / --max-downhill", "max_up", "-1"],
        ),
        (&["--max-downhill", "-0.1"], &["max_down", "-0.1"]),
        (
            &["--vertical-scale", "0"],
            &["--vertical-scale", "vertical_scale"],
        ),
        (
            &["--cell-size", "0"],
            &["--cell-size 0: expected a finite length > 0"],
        ),
        // Extreme values print in scientific notation, not as 300-digit numbers.
        (
            &["--w", "1e308"],
            &["--w 1e308: L* weight w = 1e308 is outside [0, 1)"],
        ),
        (&["--max-slope", "-1e308"], &["max_up = -1e308 is invalid"]),
        (
            &["--cell-size", "1e308"],
            &["cell size = inf is invalid", "--cell-size"],
        ),
        (
            &["--cell-size", "-1e308"],
            &["--cell-size -1e308: expected"],
        ),
        // Too narrow a bucket width: the width that fits, and the flag.
        (&["--df", "5e-324"], &["use df >= ", "(set by --df)"]),
    ];
    for (flags, fragments) in cases {
        let mut args = vec!["plan", f.to_str().unwrap(), "--from", "0,0", "--to", "1,1"];
        args.extend_from_slice(flags);
        let r = refused_naming(&args, fragments);
        assert!(
            r.stderr.starts_with("lstar: error: "),
            "{flags:?}: {}",
            r.stderr
        );
        assert!(
            !r.stderr.contains("0000000000"),
            "{flags:?}: a number printed in full: {}",
            r.stderr
        );
    }
}

/// --roughness, flags clap rejects (usage errors) and scen parameters: exit 2, and every
/// fragment in the message.
#[test]
fn usage_and_scen_parameters_out_of_range() {
    let dir = tempdir();
    let f = wall_map(dir.path());
    let (scen, maps) = (fixtures().join("tiny.map.scen"), fixtures());
    let (f, scen, maps) = (
        f.to_str().unwrap(),
        scen.to_str().unwrap(),
        maps.to_str().unwrap(),
    );
    let plan_args = |extra: [&'static str; 2]| {
        let mut args = vec!["plan", f, "--from", "0,0", "--to", "1,1"];
        args.extend(extra);
        args
    };
    let scen_args = |extra: [&'static str; 2]| {
        let mut args = vec!["scen", scen, "--maps", maps];
        args.extend(extra);
        args
    };
    let more: [(Vec<&str>, &[&str]); 5] = [
        (
            plan_args(["--roughness", "-2"]),
            &["--roughness", "roughness.k"],
        ),
        (
            plan_args(["--connectivity", "6"]),
            &["--connectivity", "expected 4, 8 or 16"],
        ),
        (
            plan_args(["--uphill-weight", "heavy"]),
            &["--uphill-weight"],
        ),
        (
            scen_args(["--jobs", "0"]),
            &["--jobs 0: expected at least 1"],
        ),
        (
            scen_args(["--tolerance", "NaN"]),
            &["--tolerance NaN: expected a finite number >= 0"],
        ),
    ];
    for (args, fragments) in more {
        refused_naming(&args, fragments);
    }
}

/// Runs `args`, which must exit 2 with every fragment in the message; returns the run.
fn refused_naming(args: &[&str], fragments: &[&str]) -> robust_support::Run {
    let r = run(args);
    assert_eq!(r.code, 2, "{args:?}: {}", r.stderr);
    for frag in fragments {
        assert!(
            r.stderr.contains(frag),
            "{args:?}: lacks {frag:?}: {}",
            r.stderr
        );
    }
    r
}

// ---------------------------------------------------------------------------------------------
// Cell budget and memory

/// `lstar --max-cells BUDGET plan FILE --from 0,0 --to TO`.
fn plan_within(budget: &str, file: &str, to: &str) -> robust_support::Run {
    run([
        "--max-cells",
        budget,
        "plan",
        file,
        "--from",
        "0,0",
        "--to",
        to,
    ])
}

#[test]
fn map_larger_than_max_cells_is_refused() {
    let dir = tempdir();
    let z = vec![0.0f32; 100 * 100];
    let f = write(dir.path(), "hundred.npy", npy(100, 100, &z));
    let r = plan_within("9999", f.to_str().unwrap(), "1,1");
    assert_error(
        &r,
        &f,
        &["100 x 100 cells exceeds the cell budget of 9999 cells"],
    );
    let r = plan_within("10000", f.to_str().unwrap(), "1,1");
    assert_eq!(r.code, 0, "{}", r.stderr);
    let m = write(dir.path(), "wide.map", map(&[&".".repeat(200)]));
    let r = plan_within("100", m.to_str().unwrap(), "1,0");
    assert_error(
        &r,
        &m,
        &["200 x 1 cells exceeds the cell budget of 100 cells"],
    );
    let r = run(["--max-cells", "100", "info", m.to_str().unwrap()]);
    assert_error(&r, &m, &["exceeds the cell budget of 100 cells"]);
}

#[test]
fn map_above_max_cells_is_refused_before_allocation() {
    // A 30 000 × 30 000 f32 .npy whose data is a sparse hole: 3.6 GB on paper, nothing on disk.
    let dir = tempdir();
    let path = dir.path().join("sparse.npy");
    let header = npy_header(30_000, 30_000);
    std::fs::write(&path, &header).unwrap();
    let file = std::fs::OpenOptions::new().write(true).open(&path).unwrap();
    file.set_len(header.len() as u64 + 4 * 30_000 * 30_000)
        .unwrap();
    drop(file);
    let p = path.to_str().unwrap();
    // Default budget (2²⁸ cells): the file is larger than any .npy within it can be
    // (8 bytes × 2²⁸ + 64 MiB), so it is refused by its size before being read.
    let (code, rss) = peak_rss(&["plan", p, "--from", "0,0", "--to", "1,1"]);
    assert_eq!(code, 2);
    assert!(
        rss < 64 << 20,
        "peak RSS {} MiB: the file was loaded",
        rss >> 20
    );
    // Under a small budget the file size alone refuses it, before reading it.
    let (code, rss) = peak_rss(&[
        "--max-cells",
        "1000000",
        "plan",
        p,
        "--from",
        "0,0",
        "--to",
        "1,1",
    ]);
    assert_eq!(code, 2);
    assert!(
        rss < 64 << 20,
        "peak RSS {} MiB: the file was loaded",
        rss >> 20
    );
    let r = plan_within("1000000", p, "1,1");
    assert_error(
        &r,
        &path,
        &["3600000128 bytes is more than a .npy file within the cell budget of 1000000 cells can take", "--max-cells"],
    );
    // A device of unknown size is read only up to the same limit.
    let r = run([
        "--max-cells",
        "1000",
        "plan",
        "/dev/zero",
        "--format",
        "npy",
        "--from",
        "0,0",
        "--to",
        "1,1",
    ]);
    assert_error(
        &r,
        Path::new("/dev/zero"),
        &["bytes is more than a .npy file within the cell budget of 1000 cells can take"],
    );
}

/// The documented bound of ROBUSTNESS.md: `lstar plan` (L*, no pictures) on an N-cell `.npy`
/// peaks below `BASE + PER_CELL·N` bytes.
const RSS_BASE: u64 = 16 << 20;
const RSS_PER_CELL: u64 = 40;

#[test]
fn peak_memory_of_plan_is_bounded_per_cell() {
    let dir = tempdir();
    let side = 2000usize;
    let path = dir.path().join("big.npy");
    write_big_npy(&path, side, side);
    let cells = (side * side) as u64;
    let to = format!("{},{}", side - 1, side - 1);
    let (code, rss) = peak_rss(&["plan", path.to_str().unwrap(), "--from", "0,0", "--to", &to]);
    assert_eq!(code, 0);
    let bound = RSS_BASE + RSS_PER_CELL * cells;
    println!(
        "peak RSS {} MiB for {cells} cells = {:.1} bytes/cell (bound {} MiB)",
        rss >> 20,
        rss as f64 / cells as f64,
        bound >> 20
    );
    assert!(rss < bound, "peak RSS {rss} >= bound {bound}");
    // And the search state really is per cell: a quarter of the map takes clearly less.
    let small = dir.path().join("small.npy");
    write_big_npy(&small, side / 2, side / 2);
    let to = format!("{},{}", side / 2 - 1, side / 2 - 1);
    let (code, rss_small) = peak_rss(&[
        "plan",
        small.to_str().unwrap(),
        "--from",
        "0,0",
        "--to",
        &to,
    ]);
    assert_eq!(code, 0);
    assert!(rss_small < rss / 2, "{rss_small} vs {rss}");
}

// ---------------------------------------------------------------------------------------------
// Threads

fn assert_send_sync<T: Send + Sync>() {}
fn assert_send<T: Send>() {}

#[test]
fn map_types_and_planners_are_send_and_sync() {
    assert_send_sync::<TerrainSpace<'static>>();
    assert_send_sync::<Raster<f32>>();
    assert_send_sync::<Raster<bool>>();
    assert_send_sync::<CostModel>();
    assert_send_sync::<LStar>();
    assert_send_sync::<AStar>();
    assert_send_sync::<Dijkstra>();
    assert_send_sync::<Algorithm>();
    assert_send_sync::<Limits>();
    assert_send_sync::<CsrGraph>();
    assert_send_sync::<lstar_io::IoError>();
    assert_send::<Scratch>();
    // And in use: one space shared by reference, one Scratch per thread, same answers.
    let z: Vec<f32> = (0..64 * 64)
        .map(|i| ((i % 64) as f32 * 0.3).sin())
        .collect();
    let raster = Raster::new(64, 64, z).unwrap();
    let space =
        TerrainSpace::new(&raster, Neighbourhood::Sixteen, CostModel::slope_rule()).unwrap();
    let goal = space.node(63, 63).unwrap();
    let costs: Vec<Vec<Option<f64>>> = std::thread::scope(|s| {
        let handles: Vec<_> = Algorithm::all()
            .into_iter()
            .map(|algo| {
                let space = &space;
                s.spawn(move || {
                    let mut scratch = Scratch::new();
                    (0..64)
                        .map(|i| {
                            algo.search_with(space, i, goal, &mut scratch, &Limits::default())
                                .unwrap()
                                .cost()
                        })
                        .collect()
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for other in &costs[1..] {
        for (a, b) in costs[0].iter().zip(other) {
            match (a, b) {
                (Some(a), Some(b)) => assert!((a - b).abs() <= 1e-9 * a.max(1.0)),
                _ => assert_eq!(a.is_some(), b.is_some()),
            }
        }
    }
}

/// Removes the timing fields of `scen --json`, recursively.
fn without_timings(v: &mut Value) {
    match v {
        Value::Object(m) => {
            for key in ["mean_us", "median_us", "expansions_per_s"] {
                m.remove(key);
            }
            m.values_mut().for_each(without_timings);
        }
        Value::Array(a) => a.iter_mut().for_each(without_timings),
        _ => {}
    }
}

/// A random 48 × 48 map with 25 % obstacles and `per_file` problems per scen file, with
/// optimal lengths from Dijkstra printed to 8 decimals.
fn generated_scenarios(dir: &Path, files: usize, per_file: usize, side: usize) {
    let bits = pseudo_random(7, side * side);
    let rows: Vec<String> = bits
        .chunks(side)
        .map(|r| r.iter().map(|&b| if b < 64 { '@' } else { '.' }).collect())
        .collect();
    let row_refs: Vec<&str> = rows.iter().map(String::as_str).collect();
    let map_text = map(&row_refs);
    std::fs::write(dir.join("gen.map"), &map_text).unwrap();
    let m = lstar_io::MovingAiMap::parse(map_text.as_bytes()).unwrap();
    let raster = m.to_raster().unwrap();
    let space = TerrainSpace::new(&raster, Neighbourhood::Eight, CostModel::distance()).unwrap();
    let free: Vec<u32> = (0..u32::try_from(side * side).unwrap())
        .filter(|&n| space.is_free_node(n))
        .collect();
    let picks = pseudo_random(11, files * per_file * 4);
    let mut scratch = Scratch::new();
    for f in 0..files {
        let mut text = String::from("version 1\n");
        for q in 0..per_file {
            let k = (f * per_file + q) * 4;
            let pick = |i: usize| {
                free[(usize::from(picks[k + i]) * 256 + usize::from(picks[k + i + 1])) % free.len()]
            };
            let (s, g) = (pick(0), pick(2));
            let cost = Dijkstra
                .search_with(&space, s, g, &mut scratch, &Limits::default())
                .unwrap()
                .cost()
                .unwrap_or(0.0);
            let ((sx, sy), (gx, gy)) = (space.cell(s), space.cell(g));
            text.push_str(&format!(
                "0\tgen.map\t{side}\t{side}\t{sx}\t{sy}\t{gx}\t{gy}\t{cost:.8}\n"
            ));
        }
        std::fs::write(dir.join(format!("gen{f:02}.scen")), text).unwrap();
    }
}

#[test]
fn scen_results_do_not_depend_on_the_thread_count() {
    let dir = tempdir();
    generated_scenarios(dir.path(), 6, 40, 48);
    let fixture_scen = fixtures().join("tiny.map.scen");
    let fixture_maps = fixtures();
    // The fixture is a reader fixture: its stated lengths do not follow the benchmark's rules
    // (T and W are blocked), so `scen` reports mismatches, exit 3, the same for every job count.
    for (inputs, maps, expected_code) in [
        (dir.path().to_path_buf(), dir.path().to_path_buf(), 0),
        (fixture_scen, fixture_maps, 3),
    ] {
        let outputs: Vec<Value> = ["1", "2", "3"]
            .iter()
            .map(|jobs| {
                let r = run([
                    "scen",
                    inputs.to_str().unwrap(),
                    "--maps",
                    maps.to_str().unwrap(),
                    "--all-algorithms",
                    "--json",
                    "--jobs",
                    jobs,
                ]);
                assert_eq!(
                    r.code, expected_code,
                    "--jobs {jobs}: {}{}",
                    r.stdout, r.stderr
                );
                let mut v: Value = serde_json::from_str(&r.stdout).unwrap();
                without_timings(&mut v);
                v
            })
            .collect();
        assert!(outputs[0]["queries"].as_u64().unwrap() > 0);
        assert_eq!(outputs[0]["mismatches"] == 0, expected_code == 0);
        assert_eq!(outputs[0], outputs[1], "--jobs 1 vs --jobs 2");
        assert_eq!(outputs[0], outputs[2], "--jobs 1 vs --jobs 3");
    }
}

#[test]
fn cancel_flag_from_another_thread_stops_within_1024_expansions() {
    // A 2000 × 2000 open grid through the closure adapter, counting expansions as they happen.
    let side: u32 = 2000;
    let expanded = Arc::new(AtomicU64::new(0));
    let counter = Arc::clone(&expanded);
    let space = FnSpace::new(
        (side * side) as usize,
        move |n: u32, visit: &mut dyn FnMut(u32, f64)| {
            counter.fetch_add(1, Ordering::Relaxed);
            let (c, r) = (n % side, n / side);
            if c + 1 < side {
                visit(n + 1, 1.0);
            }
            if c > 0 {
                visit(n - 1, 1.0);
            }
            if r + 1 < side {
                visit(n + side, 1.0);
            }
            if r > 0 {
                visit(n - side, 1.0);
            }
        },
        |_: u32, _: u32| 0.0,
        1.0,
    );
    for algo in Algorithm::all() {
        expanded.store(0, Ordering::SeqCst);
        let cancel = Arc::new(AtomicBool::new(false));
        let limits = Limits {
            max_expansions: None,
            cancel: Some(Arc::clone(&cancel)),
        };
        let at_cancel = std::thread::scope(|s| {
            let watcher = s.spawn(|| {
                while expanded.load(Ordering::SeqCst) < 50_000 {
                    std::hint::spin_loop();
                }
                cancel.store(true, Ordering::SeqCst);
                expanded.load(Ordering::SeqCst)
            });
            let r = algo
                .search_with(&space, 0, side * side - 1, &mut Scratch::new(), &limits)
                .unwrap();
            assert_eq!(
                r.outcome,
                Outcome::LimitReached(Limit::Cancelled),
                "{}",
                algo.name()
            );
            let at_cancel = watcher.join().unwrap();
            let after = r.stats.expansions.saturating_sub(at_cancel);
            assert!(
                after <= 1024,
                "{}: {after} expansions after the flag was set",
                algo.name()
            );
            at_cancel
        });
        assert!(at_cancel >= 50_000);
    }
}

// ---------------------------------------------------------------------------------------------
// Interrupts

/// Spawns `lstar args…`, sends SIGINT after `delay`, and returns the exit code and the time
/// from the signal to the exit.
fn interrupt_after(args: &[&str], delay: Duration) -> (Option<i32>, Duration, String) {
    use std::process::Stdio;
    let mut child = robust_support::lstar()
        .arg("--quiet")
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(delay);
    assert!(
        child.try_wait().unwrap().is_none(),
        "lstar finished before the interrupt; use a bigger input"
    );
    let pid = libc::pid_t::try_from(child.id()).unwrap();
    // SAFETY: sending a signal to our own child.
    assert_eq!(unsafe { libc::kill(pid, libc::SIGINT) }, 0);
    let sent = Instant::now();
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(!stderr.contains("panicked"), "{stderr}");
    (out.status.code(), sent.elapsed(), stderr)
}

fn leftovers(dir: &Path, keep: &[&str]) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| !keep.contains(&n.as_str()))
        .collect()
}

#[test]
fn sigint_during_plan_exits_130_and_leaves_no_output() {
    let dir = tempdir();
    let side = 4000;
    let input = dir.path().join("huge.npy");
    write_big_npy(&input, side, side);
    let png = dir.path().join("out.png");
    let gj = dir.path().join("out.geojson");
    let to = format!("{},{}", side - 1, side - 1);
    let (code, latency, stderr) = interrupt_after(
        &[
            "plan",
            input.to_str().unwrap(),
            "--from",
            "0,0",
            "--to",
            &to,
            "--png",
            png.to_str().unwrap(),
            "--geojson",
            gj.to_str().unwrap(),
        ],
        Duration::from_millis(300),
    );
    assert_eq!(code, Some(130), "{stderr}");
    assert!(stderr.contains("lstar: interrupted"), "{stderr}");
    // Reading and building the space are not interruptible; the search stops within
    // 1,024 expansions of the flag.
    assert!(
        latency < Duration::from_secs(30),
        "took {latency:?} to stop"
    );
    assert_eq!(leftovers(dir.path(), &["huge.npy"]), Vec::<String>::new());
}

#[test]
fn sigint_during_replan_exits_130_and_leaves_no_output() {
    let dir = tempdir();
    let side = 2500;
    let input = dir.path().join("big.npy");
    write_big_npy(&input, side, side);
    let gj = dir.path().join("paths.geojson");
    let log = dir.path().join("found.csv");
    let to = format!("{},{}", side - 1, side - 1);
    let (code, latency, stderr) = interrupt_after(
        &[
            "replan",
            input.to_str().unwrap(),
            "--from",
            "0,0",
            "--to",
            &to,
            "--rover",
            // Climbs cost far more than the heuristic's distance: the first replan is a
            // long search (≈ 1 s here), where the signal lands.
            "--uphill-weight",
            "100",
            "--geojson",
            gj.to_str().unwrap(),
            "--write-changes",
            log.to_str().unwrap(),
        ],
        Duration::from_millis(1000),
    );
    assert_eq!(code, Some(130), "{stderr}");
    assert!(stderr.contains("lstar: interrupted"), "{stderr}");
    // Reading and building the space are not interruptible; a replan stops within 1,024
    // expansions of the flag.
    assert!(
        latency < Duration::from_secs(30),
        "took {latency:?} to stop"
    );
    assert_eq!(leftovers(dir.path(), &["big.npy"]), Vec::<String>::new());
}

#[test]
fn sigint_during_scen_exits_130() {
    let dir = tempdir();
    generated_scenarios(dir.path(), 4, 10, 400);
    // Many copies of the files so that the run lasts seconds.
    for i in 0..40 {
        let text = std::fs::read(dir.path().join(format!("gen{:02}.scen", i % 4))).unwrap();
        std::fs::write(dir.path().join(format!("copy{i:02}.scen")), text).unwrap();
    }
    let (code, latency, stderr) = interrupt_after(
        &[
            "scen",
            dir.path().to_str().unwrap(),
            "--maps",
            dir.path().to_str().unwrap(),
            "--jobs",
            "2",
            "--algorithm",
            "dijkstra",
        ],
        Duration::from_millis(300),
    );
    assert_eq!(code, Some(130), "{stderr}");
    assert!(stderr.contains("lstar: interrupted"), "{stderr}");
    assert!(latency < Duration::from_secs(5), "took {latency:?} to stop");
}

/// Runs `lstar` with its stdout pipe closed before anything is read, as `lstar … | head -0`.
fn run_with_stdout_closed(args: &[&str]) -> (Option<i32>, String) {
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_lstar"))
        .args(args)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn closed_stdout_is_a_quiet_exit_not_a_panic() {
    let dir = tempdir();
    let out = dir.path().to_str().unwrap();
    let f = wall_map(dir.path());
    let f = f.to_str().unwrap();
    let cases: [(&[&str], i32); 5] = [
        (&["costs"], 0),
        (&["plan", f, "--from", "0,0", "--to", "1,1"], 0),
        (&["demo", "--out", out], 0),
        (&["info", f], 0),
        (&["plan", f, "--from", "0,0", "--to", "4,0"], 1),
    ];
    for (args, expected) in cases {
        let (code, stderr) = run_with_stdout_closed(args);
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
        assert_eq!(code, Some(expected), "{args:?}: {stderr}");
        assert!(!stderr.contains("stdout"), "{args:?}: {stderr}");
    }
}

// ---------------------------------------------------------------------------------------------
// The `plan` fuzz property on stable

/// The corpus entries that draw parameters from the whole range reach the overflow checks: the
/// extreme ones are refused with a typed error, the others are searched.
#[test]
fn whole_range_plan_inputs_reach_the_overflow_checks() {
    let corpus = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus/plan");
    for (name, refused) in [
        ("whole-roughness-1e308", Some("roughness k")),
        ("whole-surface-rough-1e200-up-1e200", Some("roughness k")),
        ("whole-vertical-scale-1e308", Some("vertical_scale")),
        ("whole-up-weight-1e308", Some("up_weight")),
        ("whole-subnormal-everything", None),
    ] {
        let data = std::fs::read(corpus.join(name)).unwrap();
        let p = plan_check::decode(&data).unwrap_or_else(|| panic!("{name} does not decode"));
        let built = TerrainSpace::with_options(
            std::borrow::Cow::Borrowed(&p.raster),
            p.neighbourhood,
            p.model.clone(),
            &p.options,
        );
        match (refused, built) {
            (Some(field), Err(lstar_terrain::TerrainError::Overflow { field: got, .. })) => {
                assert_eq!(got, field, "{name}");
            }
            (None, Ok(_)) => {}
            (want, got) => panic!("{name}: expected {want:?}, got {:?}", got.map(|_| ())),
        }
        plan_check::check(&data);
    }
}

#[test]
fn replay_plan_fuzz_corpus_and_regressions() {
    let fuzz = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz");
    let mut n = 0;
    for kind in ["corpus", "regressions"] {
        let Ok(files) = std::fs::read_dir(fuzz.join(kind).join("plan")) else {
            continue;
        };
        for f in files.flatten() {
            let t = Instant::now();
            plan_check::check(&std::fs::read(f.path()).unwrap());
            if std::env::var_os("ROBUST_PLAN_TIMES").is_some() {
                println!("{:.6} {}", t.elapsed().as_secs_f64(), f.path().display());
            }
            n += 1;
        }
    }
    println!("replayed {n} plan fuzz inputs");
    assert!(n > 0, "no plan corpus under {}", fuzz.display());
}

#[test]
fn plan_property_on_pseudo_random_inputs() {
    let mut decoded = 0;
    for seed in 0..600u64 {
        let len = 16 + usize::try_from(seed % 97).unwrap() * 11;
        let data = pseudo_random(seed + 1000, len);
        if plan_check::decode(&data).is_some() {
            decoded += 1;
        }
        plan_check::check(&data);
    }
    assert!(decoded > 500, "{decoded}");
}

// ---------------------------------------------------------------------------------------------
// Extreme parameter values (issue 17): an answer, or exit 2 naming the flag and the range

/// A 64 × 64 gentle ramp (relief 6.3 m) with ripples, as ESRI ASCII (georeferenced, 1 m cells)
/// and as `.npy` (no georeferencing).
fn ramp(dir: &std::path::Path) -> (std::path::PathBuf, std::path::PathBuf) {
    let z: Vec<f32> = (0..64 * 64)
        .map(|i| {
            let (c, r) = ((i % 64) as f32, (i / 64) as f32);
            0.05 * (c + r) + (c * 0.7).sin() * 0.1
        })
        .collect();
    let asc = write(dir, "ramp.asc", robust_support::asc(64, 64, &z));
    let npy = write(dir, "ramp.npy", npy(64, 64, &z));
    (asc, npy)
}

/// `lstar plan FILE --from 0,0 --to 63,63 flags…` on the 64 × 64 ramp.
fn plan_corner_to_corner(file: &std::path::Path, flags: &[&str]) -> robust_support::Run {
    let mut args = vec![
        "plan",
        file.to_str().unwrap(),
        "--from",
        "0,0",
        "--to",
        "63,63",
    ];
    args.extend_from_slice(flags);
    run(&args)
}

/// Extreme flags for `plan` corner to corner on the ramp: the ramp file's extension, the flags
/// (split at spaces), the exit code, fragments of stdout + stderr.
const EXTREME_CASES: [(&str, &str, i32, &[&str]); 13] = [
    (
        "asc",
        "--roughness 1e308",
        2,
        &["roughness k", "(set by --roughness)", "use roughness k <="],
    ),
    (
        "asc",
        "--surface --roughness 1e200 --uphill-weight 1e200",
        2,
        &["roughness k = 1e200", "(set by --roughness)"],
    ),
    (
        "asc",
        "--roughness 1e300 --algorithm astar",
        0,
        &["  cost ", "e30"],
    ),
    ("asc", "--roughness 1e300", 0, &["  cost ", "e30"]),
    (
        "asc",
        "--vertical-scale 1e308",
        2,
        &[
            "vertical_scale = 1e308",
            "(set by --vertical-scale)",
            "use vertical_scale <=",
        ],
    ),
    (
        "asc",
        "--uphill-weight 1e308",
        2,
        &[
            "up_weight = 1e308",
            "(set by --uphill-weight)",
            "use up_weight <=",
        ],
    ),
    (
        "asc",
        "--downhill-weight 1e308",
        2,
        &["down_weight = 1e308", "(set by --downhill-weight)"],
    ),
    (
        "asc",
        "--uphill-weight 1e308 --algorithm astar",
        2,
        &["up_weight"],
    ),
    (
        "asc",
        "--cell-size 2",
        2,
        &[
            "--cell-size 2",
            "ramp.asc",
            "carries its own georeferencing",
        ],
    ),
    ("asc", "--cell-size 1", 0, &["  cost "]),
    ("npy", "--cell-size 2", 0, &["length 17"]),
    (
        "asc",
        "--approximate --df 100",
        2,
        &["unexpected argument '--approximate'"],
    ),
    ("asc", "--vertical-scale 5e-324", 0, &["ascent 0.0 m"]),
];

#[test]
fn extreme_parameters_give_an_answer_or_name_the_flag() {
    let dir = tempdir();
    let (asc, npy) = ramp(dir.path());
    for (ext, flags, code, fragments) in EXTREME_CASES {
        let file = if ext == "npy" { &npy } else { &asc };
        let flags: Vec<&str> = flags.split(' ').collect();
        let r = plan_corner_to_corner(file, &flags);
        let text = format!("{}{}", r.stdout, r.stderr);
        assert_eq!(r.code, code, "{flags:?}: {text}");
        for frag in fragments {
            assert!(text.contains(frag), "{flags:?}: lacks {frag:?}: {text}");
        }
    }
}

#[test]
fn every_float_flag_survives_its_extremes() {
    let dir = tempdir();
    let (asc, npy) = ramp(dir.path());
    let flags = [
        "--max-slope",
        "--max-downhill",
        "--uphill-weight",
        "--downhill-weight",
        "--roughness",
        "--vertical-scale",
        "--cell-size",
        "--w",
        "--df",
    ];
    let values = [
        "0", "-0", "5e-324", "2.2e-308", "1e-300", "1e300", "1e308", "inf", "-inf", "NaN", "-1e308",
    ];
    for file in [&asc, &npy] {
        for flag in flags {
            for value in values {
                // `--flag=value`, so that clap takes "-inf" as a value.
                let r = plan_corner_to_corner(file, &[&format!("{flag}={value}")]);
                let what = format!("{} {flag} {value}", file.display());
                assert!(
                    matches!(r.code, 0..=2),
                    "{what}: exit {}: {}",
                    r.code,
                    r.stderr
                );
                assert!(!r.stderr.contains("panicked"), "{what}: {}", r.stderr);
                if r.code == 2 {
                    assert!(
                        r.stderr.starts_with("lstar: error: "),
                        "{what}: {}",
                        r.stderr
                    );
                }
                if r.code == 0 {
                    // A cost line that reads at any magnitude: at most ~14 characters.
                    let cost = r
                        .stdout
                        .split("cost ")
                        .nth(1)
                        .and_then(|t| t.split_whitespace().next());
                    assert!(cost.is_some_and(|c| c.len() <= 16), "{what}: {}", r.stdout);
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Extreme weights: the L* bucket ring is bounded, so a cost range too wide for w is refused

#[test]
fn extreme_w_and_uphill_weight_do_not_abort() {
    let dir = tempdir();
    let z: Vec<f32> = (0..64 * 64)
        .map(|i| ((i % 64) as f32 * 0.7).sin() * 0.4 + ((i / 64) as f32 * 0.5).cos() * 0.4)
        .collect();
    let f = write(dir.path(), "relief.npy", npy(64, 64, &z));
    let r = plan_between(
        &f,
        "0,0",
        "63,63",
        &["--w", "0.99999", "--uphill-weight", "1e6"],
    );
    // Either a path, or a clean error naming a weight that fits (or A*); never an abort.
    assert!(
        r.code == 0 || (r.code == 2 && r.stderr.contains("bucket ring") && r.stderr.contains("A*")),
        "exit {}: {}",
        r.code,
        r.stderr
    );
}
