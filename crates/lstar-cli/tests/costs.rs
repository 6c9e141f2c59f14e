//! `--cost`, `lstar costs` and `--barrier-mask` from the command line.

mod support;

use lstar_terrain::functions::FUNCTIONS;
use support::{lstar, plan};

/// A 6 × 5 ESRI ASCII DEM with 10 m cells and a gentle ramp.
fn dem(dir: &std::path::Path) -> std::path::PathBuf {
    let path = dir.join("ramp.asc");
    let mut text = String::from(
        "ncols 6\nnrows 5\nxllcorner 0\nyllcorner 0\ncellsize 10\nNODATA_value -9999\n",
    );
    for r in 0..5 {
        let row: Vec<String> = (0..6).map(|c| format!("{}", c + r)).collect();
        text.push_str(&row.join(" "));
        text.push('\n');
    }
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn costs_lists_every_function_with_its_unit() {
    let out = lstar().args(["costs", "--json"]).output().unwrap();
    assert!(out.status.success());
    let list: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let names: Vec<&str> = list
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["name"].as_str().unwrap())
        .collect();
    let want: Vec<&str> = FUNCTIONS.iter().map(|f| f.name).collect();
    assert_eq!(names, want);
    let text = lstar().arg("costs").output().unwrap();
    let text = String::from_utf8(text.stdout).unwrap();
    assert!(text.contains("rwalk") && text.contains("kJ") && text.contains("Tobler 1993"));
}

#[test]
fn plan_reports_the_unit_and_refuses_bad_functions() {
    let dir = tempfile::tempdir().unwrap();
    let map = dem(dir.path());
    let run = |cost: &str| {
        plan(&map, "0,0", "5,4")
            .args(["--json", "--cost", cost])
            .output()
            .unwrap()
    };
    for (cost, unit) in [
        ("slope", "cost"),
        ("tobler", "s"),
        ("llobera-sluckin", "kJ"),
    ] {
        let out = run(cost);
        assert!(
            out.status.success(),
            "{cost}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(v["cost_unit"], unit, "{cost}");
        assert!(v["cost"].as_f64().unwrap() > 0.0);
    }
    for bad in [
        "walking",
        "herzog-vehicle:s_crit=0",
        "rwalk:a=NaN",
        "table:missing.csv",
    ] {
        let out = run(bad);
        assert_eq!(out.status.code(), Some(2), "{bad}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("--cost"), "{bad}: {err}");
    }
    let text = plan(&map, "0,0", "5,4")
        .args(["--cost", "tobler"])
        .output()
        .unwrap();
    let text = String::from_utf8(text.stdout).unwrap();
    assert!(text.contains(" s)") && text.contains("min"), "{text}");
}

#[test]
fn barrier_mask_blocks_cells() {
    let dir = tempfile::tempdir().unwrap();
    let map = dem(dir.path());
    // A wall down column 2.
    let mask = dir.path().join("wall.asc");
    let mut text = String::from(
        "ncols 6\nnrows 5\nxllcorner 0\nyllcorner 0\ncellsize 10\nNODATA_value -9999\n",
    );
    for _ in 0..5 {
        text.push_str("0 0 1 0 0 0\n");
    }
    std::fs::write(&mask, text).unwrap();
    let out = plan(&map, "0,0", "5,4")
        .arg("--barrier-mask")
        .arg(&mask)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1), "the wall cuts the map: no path");
    let info = lstar()
        .arg("info")
        .arg(&map)
        .arg("--json")
        .arg("--barrier-mask")
        .arg(&mask)
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&info.stdout).unwrap();
    assert_eq!(v["barrier_cells"], 5);
    assert!(v["barrier_moves_removed"].as_u64().unwrap() > 0);
}
