//! `--friction`, `--friction-mode` and `--friction-lambda` from the command line.

mod support;

use std::path::{Path, PathBuf};

use support::{assert_exit, lstar};

/// An ESRI ASCII grid of `cols` × `rows` cells of `size` m, with `value(c, r)` in each.
fn grid(path: &Path, cols: usize, rows: usize, size: u32, value: impl Fn(usize, usize) -> String) {
    let mut text = format!(
        "ncols {cols}\nnrows {rows}\nxllcorner 0\nyllcorner 0\ncellsize {size}\nNODATA_value -9999\n"
    );
    for r in 0..rows {
        let row: Vec<String> = (0..cols).map(|c| value(c, r)).collect();
        text.push_str(&row.join(" "));
        text.push('\n');
    }
    std::fs::write(path, text).unwrap();
}

fn dem(dir: &Path) -> PathBuf {
    let path = dir.join("ramp.asc");
    grid(&path, 6, 5, 10, |c, r| format!("{}", c + r));
    path
}

fn plan(map: &Path, extra: &[&str]) -> std::process::Output {
    support::plan(map, "0,0", "5,4")
        .arg("--json")
        .args(extra)
        .output()
        .unwrap()
}

fn cost_of(out: &std::process::Output) -> f64 {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    v["cost"].as_f64().unwrap()
}

#[test]
fn multiply_by_two_doubles_and_zero_rwalk_friction_changes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let map = dem(dir.path());
    let two = dir.path().join("two.asc");
    grid(&two, 6, 5, 10, |_, _| "2".into());
    let zero = dir.path().join("zero.asc");
    grid(&zero, 6, 5, 10, |_, _| "0".into());
    let two_s = two.to_str().unwrap();
    let zero_s = zero.to_str().unwrap();
    for cost in ["slope", "tobler", "rwalk"] {
        let plain = cost_of(&plan(&map, &["--cost", cost]));
        let doubled = cost_of(&plan(&map, &["--cost", cost, "--friction", two_s]));
        assert!(
            (doubled - 2.0 * plain).abs() <= 1e-9 * doubled,
            "{cost}: {doubled} vs {plain}"
        );
        let same = cost_of(&plan(
            &map,
            &[
                "--cost",
                cost,
                "--friction",
                zero_s,
                "--friction-mode",
                "rwalk",
            ],
        ));
        assert!((same - plain).abs() <= 1e-9 * plain, "{cost}");
    }
    // λ·F·ΔS with F = 2 everywhere adds 2λ per planar metre.
    let plain = cost_of(&plan(&map, &["--cost", "rwalk"]));
    let added = cost_of(&plan(
        &map,
        &[
            "--cost",
            "rwalk",
            "--friction",
            two_s,
            "--friction-mode",
            "rwalk",
            "--friction-lambda",
            "0.5",
        ],
    ));
    assert!(
        added > plain + 50.0,
        "{added} vs {plain}: at least 5 cells of 10 m at +1 s/m"
    );
}

#[test]
fn bad_friction_is_refused_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let map = dem(dir.path());
    let neg = dir.path().join("negative.asc");
    grid(&neg, 6, 5, 10, |c, r| {
        if (c, r) == (3, 2) {
            "-1".into()
        } else {
            "1".into()
        }
    });
    let out = plan(&map, &["--friction", neg.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("negative.asc") && err.contains("(3, 2)"),
        "{err}"
    );
    let zero = dir.path().join("zero.asc");
    grid(&zero, 6, 5, 10, |_, _| "0".into());
    let out = plan(&map, &["--friction", zero.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2), "a zero multiplier is refused");
    let out = plan(
        &map,
        &[
            "--friction",
            zero.to_str().unwrap(),
            "--friction-mode",
            "rwalk",
            "--friction-lambda",
            "-1",
        ],
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("lambda"));
    let out = plan(
        &map,
        &[
            "--friction",
            dir.path().join("missing.asc").to_str().unwrap(),
        ],
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("missing.asc"));
}

#[test]
fn another_grid_is_resampled_with_a_warning_and_nan_blocks() {
    let dir = tempfile::tempdir().unwrap();
    let map = dem(dir.path());
    // 20 m cells: 3 × 3 of them cover the 60 × 50 m DEM.
    let coarse = dir.path().join("coarse.asc");
    grid(&coarse, 3, 3, 20, |_, _| "2".into());
    let plain = cost_of(&plan(&map, &[]));
    let out = plan(&map, &["--friction", coarse.to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("nearest neighbour"));
    assert!((cost_of(&out) - 2.0 * plain).abs() <= 1e-9 * plain);
    // A nodata wall down column 2 cuts the map.
    let wall = dir.path().join("wall.asc");
    grid(&wall, 6, 5, 10, |c, _| {
        if c == 2 {
            "-9999".into()
        } else {
            "1".into()
        }
    });
    let out = plan(&map, &["--friction", wall.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1), "no path");
    let info = lstar()
        .arg("info")
        .arg(&map)
        .args(["--json", "--friction"])
        .arg(&wall)
        .output()
        .unwrap();
    assert!(info.status.success());
    let v: serde_json::Value = serde_json::from_slice(&info.stdout).unwrap();
    assert_eq!(v["friction_cells"], 25);
    assert_eq!(v["friction_min"], 1.0);
    assert_eq!(v["friction_max"], 1.0);
    assert_eq!(v["obstacle_cells"], 5);
}

#[test]
fn route_geojson_carries_the_cost_unit() {
    let dir = tempfile::tempdir().unwrap();
    let map = dem(dir.path());
    for (cost, unit) in [
        ("tobler", "s"),
        ("slope", "cost"),
        ("llobera-sluckin", "kJ"),
    ] {
        let out = dir.path().join(format!("{cost}.geojson"));
        let run = plan(&map, &["--cost", cost, "--geojson", out.to_str().unwrap()]);
        assert!(
            run.status.success(),
            "{}",
            String::from_utf8_lossy(&run.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&out).unwrap()).unwrap();
        assert_eq!(v["properties"]["cost_unit"], unit, "{cost}");
    }
}

#[test]
fn geojson_barriers_block_and_combine_with_a_mask() {
    let dir = tempfile::tempdir().unwrap();
    let map = dem(dir.path());
    // The DEM spans x 0..60, y 0..50: a wall down x = 25 (column 2).
    let wall = dir.path().join("wall.geojson");
    std::fs::write(
        &wall,
        r#"{"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {},
            "geometry": {"type": "LineString", "coordinates": [[25.0, -5.0], [25.0, 55.0]]}}]}"#,
    )
    .unwrap();
    let out = plan(&map, &["--barriers", wall.to_str().unwrap()]);
    assert_exit(&out, 1);
    let info = |extra: &[&str]| -> serde_json::Value {
        let out = lstar()
            .arg("info")
            .arg(&map)
            .arg("--json")
            .args(extra)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let v = info(&["--barriers", wall.to_str().unwrap()]);
    assert_eq!(v["barrier_cells"], 5);
    assert!(v["barrier_moves_removed"].as_u64().unwrap() > 0);
    // A mask blocking column 4 adds 5 more cells.
    let mask = dir.path().join("mask.asc");
    grid(&mask, 6, 5, 10, |c, _| {
        if c == 4 {
            "1".into()
        } else {
            "0".into()
        }
    });
    let v = info(&[
        "--barriers",
        wall.to_str().unwrap(),
        "--barrier-mask",
        mask.to_str().unwrap(),
    ]);
    assert_eq!(v["barrier_cells"], 10);
    // Bad files.
    let points = dir.path().join("points.geojson");
    std::fs::write(&points, r#"{"type": "Point", "coordinates": [1.0, 2.0]}"#).unwrap();
    let text = dir.path().join("text.geojson");
    std::fs::write(&text, "hello").unwrap();
    for bad in [&points, &text] {
        let out = plan(&map, &["--barriers", bad.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(2));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains(bad.file_name().unwrap().to_str().unwrap()),
            "{err}"
        );
    }
}
