//! End-to-end tests of the `lstar` binary: every subcommand, every exit code.
//!
//! `tests/data/block.map` is an 8 × 6 map with a 2 × 2 block; the optimal lengths in
//! `block.map.scen` were worked out by hand (see the comments in `scen_fixture_lengths`).

#[path = "../../../testing/external.rs"]
mod external;
mod support;

use std::fs;
use std::path::{Path, PathBuf};

use predicates::prelude::*;
use serde_json::Value;
use support::{asset, file_flags, lstar, plan, plan_on_asset};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

fn json_of(output: &[u8]) -> Value {
    serde_json::from_slice(output).unwrap_or_else(|e| {
        panic!(
            "stdout is not JSON ({e}): {}",
            String::from_utf8_lossy(output)
        )
    })
}

fn plan_json(extra: &[&str]) -> (Value, i32) {
    let out = plan(asset(), "20,320", "380,25")
        .arg("--json")
        .args(extra)
        .output()
        .unwrap();
    (json_of(&out.stdout), out.status.code().unwrap_or(-1))
}

#[test]
fn help_documents_the_exit_codes() {
    lstar()
        .arg("--help")
        .assert()
        .success()
        .stdout(predicate::str::contains("130  interrupted"))
        .stdout(predicate::str::contains("3    scen"));
    lstar()
        .args(["plan", "--help"])
        .assert()
        .success()
        .stdout(predicate::str::contains("--max-slope"))
        .stdout(predicate::str::contains("Exit codes"));
}

#[test]
fn usage_errors_exit_2() {
    lstar().arg("frobnicate").assert().code(2);
    lstar().args(["plan", "x.map"]).assert().code(2);
    plan(asset(), "1,1", "2,2")
        .args(["--connectivity", "6"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("expected 4, 8 or 16"));
}

#[test]
fn demo_writes_a_picture_and_geojson() {
    let dir = tempfile::tempdir().unwrap();
    lstar()
        .args(["demo", "--out"])
        .arg(dir.path())
        .assert()
        .success()
        .stdout(predicate::str::contains("slope limit 0.25"))
        .stdout(predicate::str::contains("0.85 limit"));
    let png = fs::read(dir.path().join("lstar-demo.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    let geojson: Value =
        serde_json::from_slice(&fs::read(dir.path().join("lstar-demo.geojson")).unwrap()).unwrap();
    assert_eq!(geojson["geometry"]["type"], "LineString");
    assert!(geojson["geometry"]["coordinates"].as_array().unwrap().len() > 100);
    assert!(geojson["properties"]["cost"].as_f64().unwrap() > 0.0);
}

#[test]
fn demo_json_obeys_its_limit_and_costs_more_than_the_paper_limit() {
    let out = lstar()
        .args(["demo", "--json", "--out"])
        .arg(tempfile::tempdir().unwrap().path())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let v = json_of(&out.stdout);
    assert!(v["max_slope"].as_f64().unwrap() <= 0.25 + 1e-12);
    assert!(v["cost"].as_f64().unwrap() >= v["cost_at_0_85"].as_f64().unwrap());
}

#[test]
fn plan_json_has_the_stable_keys_and_a_consistent_path() {
    let (v, code) = plan_json(&[]);
    assert_eq!(code, 0);
    for key in [
        "found",
        "cost",
        "length",
        "ascent",
        "descent",
        "max_slope",
        "expanded",
        "list_accesses",
        "stats",
        "path",
        "algorithm",
        "search_ms",
    ] {
        assert!(v.get(key).is_some(), "missing key {key}");
    }
    assert_eq!(v["found"], true);
    assert_eq!(v["algorithm"], "lstar");
    let path = v["path"].as_array().unwrap();
    assert_eq!(path.first().unwrap(), &serde_json::json!([20, 320]));
    assert_eq!(path.last().unwrap(), &serde_json::json!([380, 25]));
    for pair in path.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        let dc = (a[0].as_i64().unwrap() - b[0].as_i64().unwrap()).abs();
        let dr = (a[1].as_i64().unwrap() - b[1].as_i64().unwrap()).abs();
        assert!(
            dc <= 1 && dr <= 1 && dc + dr > 0,
            "not an 8-neighbour step: {a} -> {b}"
        );
    }
    assert!(v["max_slope"].as_f64().unwrap() <= 0.85);
    let stats = &v["stats"];
    assert_eq!(stats["expansions"], v["expanded"]);
    let parts: u64 = [
        "inserts",
        "relinks",
        "pops",
        "sift_steps",
        "buckets_visited",
    ]
    .iter()
    .map(|k| stats[k].as_u64().unwrap())
    .sum();
    assert_eq!(parts, v["list_accesses"].as_u64().unwrap());
}

#[test]
fn plan_gives_the_same_cost_with_every_algorithm() {
    let (lstar_v, _) = plan_json(&["--max-slope", "0.3"]);
    let cost = lstar_v["cost"].as_f64().unwrap();
    for algorithm in ["astar", "dijkstra"] {
        let (v, code) = plan_json(&["--max-slope", "0.3", "--algorithm", algorithm]);
        assert_eq!(code, 0);
        let other = v["cost"].as_f64().unwrap();
        assert!(
            (other - cost).abs() <= 1e-9 * cost,
            "{algorithm}: {other} vs lstar {cost}"
        );
    }
    // A stricter limit is never cheaper.
    let (loose, _) = plan_json(&[]);
    assert!(loose["cost"].as_f64().unwrap() <= cost + 1e-9);
}

#[test]
fn plan_rejects_bad_parameters_naming_the_flag() {
    for (args, needle) in [
        (&["--w", "1"][..], "--w"),
        (&["--uphill-weight", "-1"][..], "--uphill-weight"),
        (&["--max-slope", "NaN"][..], "--max-slope"),
        (&["--df", "-0.5"][..], "--df"),
        (
            &["--approximate"][..],
            "unexpected argument '--approximate'",
        ),
        (&["--algorithm", "astar", "--w", "0.5"][..], "lstar only"),
    ] {
        plan(asset(), "1,1", "5,5")
            .args(args)
            .assert()
            .code(2)
            .stderr(predicate::str::contains(needle))
            .stderr(predicate::str::contains("panicked").not());
    }
}

/// An export on the map itself, or two exports on one file, is refused before the search:
/// exit 2, the map untouched, nothing written.
#[test]
fn plan_refuses_exports_on_the_map_or_on_each_other() {
    let dir = tempfile::tempdir().unwrap();
    let map = dir.path().join("dem.asc");
    fs::copy(asset(), &map).unwrap();
    let before = fs::read(&map).unwrap();
    let same = dir.path().join("p.out");
    for (args, needle) in [
        (
            vec!["--geojson".into(), map.clone()],
            "would overwrite the map",
        ),
        (vec!["--png".into(), map.clone()], "would overwrite the map"),
        (
            vec!["--csv".into(), same.clone(), "--svg".into(), same.clone()],
            "same file",
        ),
        (
            vec!["--geojson".into(), dir.path().join("no/p.geojson")],
            "does not exist",
        ),
    ] {
        plan(&map, "1,1", "5,5")
            .args(&args)
            .assert()
            .code(2)
            .stderr(predicate::str::contains(needle))
            .stderr(predicate::str::contains("panicked").not());
        assert_eq!(fs::read(&map).unwrap(), before);
        let left: Vec<_> = fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(left.len(), 1, "{args:?} left files: {left:?}");
    }
}

#[test]
fn plan_exports_read_back_to_the_same_path() {
    let dir = tempfile::tempdir().unwrap();
    let (gj, csv, png, svg) = (
        dir.path().join("p.geojson"),
        dir.path().join("p.csv"),
        dir.path().join("p.png"),
        dir.path().join("p.svg"),
    );
    let outputs = [
        ("--geojson", gj.as_path()),
        ("--csv", csv.as_path()),
        ("--png", png.as_path()),
        ("--svg", svg.as_path()),
    ];
    let out = plan_on_asset().args(file_flags(&outputs)).output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    let v = json_of(&out.stdout);
    let cells: Vec<(usize, usize)> = v["path"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            (
                p[0].as_u64().unwrap() as usize,
                p[1].as_u64().unwrap() as usize,
            )
        })
        .collect();
    let (export, _) = lstar_io::export::read_geojson_path(&gj).unwrap();
    assert_eq!(export.cells, cells);
    assert!((export.properties.cost - v["cost"].as_f64().unwrap()).abs() < 1e-9);
    let steps = lstar_io::export::read_csv_path(&csv).unwrap();
    let csv_cells: Vec<(usize, usize)> = steps.iter().map(|s| (s.col, s.row)).collect();
    assert_eq!(csv_cells, cells);
    let last = steps.last().unwrap().cumulative_cost;
    assert!((last - v["cost"].as_f64().unwrap()).abs() < 1e-6);
    assert_eq!(&fs::read(&png).unwrap()[1..4], b"PNG");
    assert!(fs::read_to_string(&svg).unwrap().contains("<svg"));
}

#[test]
fn plan_takes_map_coordinates() {
    // Cell centre of (20, 320) on the geographic Jacksboro grid (3" cells).
    let raster = lstar_io::read_raster(&asset(), &lstar_io::ReadOptions::default()).unwrap();
    let (x, y) = raster.cell_to_map(20, 320);
    let (x2, y2) = raster.cell_to_map(380, 25);
    let (by_cell, _) = plan_json(&[]);
    let out = lstar()
        .arg("plan")
        .arg(asset())
        .args([
            "--from-xy",
            &format!("{x},{y}"),
            "--to-xy",
            &format!("{x2},{y2}"),
            "--json",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let v = json_of(&out.stdout);
    assert_eq!(v["from"], serde_json::json!([20, 320]));
    assert_eq!(v["cost"], by_cell["cost"]);
    lstar()
        .arg("plan")
        .arg(asset())
        .args(["--from-xy", "0,0", "--to", "1,1"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("outside the raster"));
}

#[test]
fn unreachable_goal_exits_1_and_bad_cells_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let map = dir.path().join("walled.map");
    fs::write(
        &map,
        "type octile\nheight 4\nwidth 5\nmap\n.....\n...@@\n...@.\n...@@\n",
    )
    .unwrap();
    plan(&map, "0,0", "4,2")
        .assert()
        .code(1)
        .stdout(predicate::str::contains("no path"));
    let out = plan(&map, "0,0", "4,2").arg("--json").output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    let v = json_of(&out.stdout);
    assert_eq!(v["found"], false);
    assert_eq!(v["outcome"], "unreachable");
    plan(&map, "0,0", "3,1")
        .assert()
        .code(2)
        .stderr(predicate::str::contains("goal cell (3, 1) is an obstacle"));
    plan(&map, "9,0", "1,1")
        .assert()
        .code(2)
        .stderr(predicate::str::contains("start cell (9, 0) is outside"));
    // Start = goal is a path of one cell and cost 0.
    let out = plan(&map, "1,1", "1,1").arg("--json").output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    let v = json_of(&out.stdout);
    assert_eq!(v["cost"].as_f64(), Some(0.0));
    assert_eq!(v["path"], serde_json::json!([[1, 1]]));
    // The expansion limit is "no path", exit 1.
    plan(asset(), "20,320", "380,25")
        .args(["--max-expansions", "10"])
        .assert()
        .code(1)
        .stdout(predicate::str::contains("max-expansions"));
}

#[test]
fn a_bad_file_of_each_format_exits_2_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    for (name, bytes) in [
        ("bad.map", &b"type octile\nheight 3\nwidth 2\nmap\n..\n"[..]),
        (
            "bad.asc",
            &b"ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3\n"[..],
        ),
        ("bad.tif", &b"II*\0garbage"[..]),
        ("N10E010.hgt", &b"\0\x01\0\x02"[..]),
        ("bad.npy", &b"\x93NUMPY\x01\0"[..]),
        ("bad.png", &b"\x89PNG\r\n\x1a\nnot really"[..]),
        ("bad.xyz", &b"1 2 3"[..]),
    ] {
        let path = dir.path().join(name);
        fs::write(&path, bytes).unwrap();
        plan(&path, "0,0", "1,1")
            .assert()
            .code(2)
            .stderr(predicate::str::contains(name))
            .stderr(predicate::str::contains("panicked").not());
        lstar().arg("info").arg(&path).assert().code(2);
    }
}

#[test]
fn info_reports_the_stable_keys() {
    let out = lstar()
        .arg("info")
        .arg(asset())
        .arg("--json")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let v = json_of(&out.stdout);
    assert_eq!(v["width"], 403);
    assert_eq!(v["height"], 344);
    assert_eq!(v["nodata_cells"], 0);
    let (min, max) = (v["min"].as_f64().unwrap(), v["max"].as_f64().unwrap());
    assert!(min < max);
    assert!(v["crs"].is_string());
    // A stricter limit forbids a larger share of the moves.
    let strict = json_of(
        &lstar()
            .arg("info")
            .arg(asset())
            .args(["--json", "--max-slope", "0.2"])
            .output()
            .unwrap()
            .stdout,
    );
    assert!(
        strict["forbidden_move_share"].as_f64().unwrap()
            > v["forbidden_move_share"].as_f64().unwrap()
    );
}

/// Lengths of `block.map.scen`, by hand (the block covers columns 3–4 of rows 2–3; no corner
/// cutting): (0,0)→(7,0) straight, 7; (0,2)→(7,2) must leave row 2 by one diagonal before the
/// block and return by one after it, 5 + 2√2 = 7.82842712; (0,0)→(0,5) straight, 5; (3,1)→(3,4)
/// goes round the block's left side with orthogonal moves only (the diagonals beside the block
/// would cut its corners), 5; (6,4)→(6,4) is 0.
#[test]
fn scen_fixture_lengths_match_for_every_algorithm() {
    let out = lstar()
        .arg("scen")
        .arg(data("block.map.scen"))
        .args(["--all-algorithms", "--json"])
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    let v = json_of(&out.stdout);
    assert_eq!(v["queries"], 5);
    assert_eq!(v["mismatches"], 0);
    assert!(v["max_abs_error"].as_f64().unwrap() < 1e-8);
    let by = v["by_algorithm"].as_array().unwrap();
    let names: Vec<&str> = by
        .iter()
        .map(|r| r["algorithm"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["lstar", "astar", "dijkstra"]);
    assert!(by.iter().all(|r| r["mismatches"] == 0 && r["queries"] == 5));
    for key in ["mean_us", "median_us", "per_map"] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
}

/// `--every N` runs the 1st, N+1st, … problem of each file, and only those: a wrong optimum
/// on a skipped line goes unseen, one on a run line is a mismatch.
#[test]
fn scen_every_runs_every_nth_problem() {
    let dir = tempfile::tempdir().unwrap();
    fs::copy(data("block.map"), dir.path().join("block.map")).unwrap();
    let good = fs::read_to_string(data("block.map.scen")).unwrap();
    let mut lines: Vec<&str> = good.lines().collect();
    // Problems 0..5 are lines 1..6; break problem 1, which `--every 2` skips.
    let broken = lines[2].rsplit_once('\t').unwrap().0.to_string() + "\t999";
    lines[2] = &broken;
    let scen = dir.path().join("block.map.scen");
    fs::write(&scen, lines.join("\n") + "\n").unwrap();
    let run = |every: &str| {
        let out = lstar()
            .arg("scen")
            .arg(&scen)
            .args(["--json", "--every", every])
            .output()
            .unwrap();
        (out.status.code(), json_of(&out.stdout))
    };
    let (code, v) = run("2");
    assert_eq!(code, Some(0));
    assert_eq!(
        (v["queries"].clone(), v["every"].clone()),
        (3.into(), 2.into())
    );
    let (code, v) = run("1");
    assert_eq!(code, Some(3));
    assert_eq!(
        (v["queries"].clone(), v["mismatches"].clone()),
        (5.into(), 1.into())
    );
    lstar()
        .arg("scen")
        .arg(&scen)
        .args(["--every", "0"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--every"));
}

#[test]
fn scen_mismatch_exits_3_and_missing_map_exits_2() {
    let dir = tempfile::tempdir().unwrap();
    fs::copy(data("block.map"), dir.path().join("block.map")).unwrap();
    let wrong = dir.path().join("block.map.scen");
    fs::write(&wrong, "version 1\n0\tblock.map\t8\t6\t0\t0\t7\t0\t6.5\n").unwrap();
    lstar()
        .arg("scen")
        .arg(&wrong)
        .assert()
        .code(3)
        .stdout(predicate::str::contains("1 mismatches"))
        .stdout(predicate::str::contains("optimum 6.5"));
    let orphan = dir.path().join("nowhere.map.scen");
    fs::write(&orphan, "version 1\n0\tnowhere.map\t8\t6\t0\t0\t7\t0\t7\n").unwrap();
    lstar()
        .arg("scen")
        .arg(&orphan)
        .assert()
        .code(2)
        .stderr(predicate::str::contains("nowhere.map"));
}

#[test]
fn bench_quick_writes_csv_and_plots() {
    let dir = tempfile::tempdir().unwrap();
    lstar()
        .args(["bench", "--quick", "--quiet", "--out"])
        .arg(dir.path())
        .assert()
        .success()
        .stdout(predicate::str::contains("paper"));
    let csv = fs::read_to_string(dir.path().join("bench.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    // 10 paper grids and 3 scale grids (64, 128, 256), 4 searches each.
    assert_eq!(rows.len(), (10 + 3) * 4, "{csv}");
    assert!(
        rows.iter().all(|r| r.split(',').nth(5) == Some("true")),
        "every query found a path"
    );
    for plot in [
        "bench-accesses.svg",
        "bench-time.svg",
        "bench-accesses-per-cell.svg",
    ] {
        let svg = fs::read_to_string(dir.path().join(plot)).unwrap();
        assert!(svg.contains("<polyline"), "{plot} has no series");
    }
}

/// Every map of the `dao` and `rooms` sets, every algorithm: no mismatch. L\* and A\* run all
/// 238,305 problems; Dijkstra, whose searches cost several times theirs and which is the
/// textbook reference rather than a search to vouch for, every fourth (still every map and
/// every length bucket).
#[test]
fn movingai_dao_and_rooms_match_for_every_algorithm() {
    let Some(scenarios) = external::lstar_data("movingai/scenarios/dao")
        .and_then(|dao| dao.parent().map(std::path::Path::to_path_buf))
    else {
        return;
    };
    for (algorithm, every, at_least) in [
        ("lstar", 1, 200_000),
        ("astar", 1, 200_000),
        ("dijkstra", 4, 50_000),
    ] {
        let out = lstar()
            .arg("scen")
            .arg(scenarios.join("dao"))
            .arg(scenarios.join("rooms"))
            .args(["--algorithm", algorithm, "--every"])
            .arg(every.to_string())
            .args(["--json", "--quiet"])
            .output()
            .unwrap();
        let v = json_of(&out.stdout);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{algorithm}: mismatches: {}",
            v["mismatches"]
        );
        assert_eq!(v["algorithm"], algorithm);
        assert_eq!(v["mismatches"], 0, "{algorithm}");
        assert_eq!(v["invalid"], 0, "{algorithm}");
        assert!(v["queries"].as_u64().unwrap() > at_least, "{algorithm}");
    }
}
