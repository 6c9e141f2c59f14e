//! `lstar scen` on problems whose start or goal is blocked, and on `version 1.0` files.

mod support;

use std::fs;
use std::path::Path;

use support::lstar;

/// `lstar --quiet scen INPUT extra…`.
fn run_scen(input: impl AsRef<std::ffi::OsStr>, extra: &[&str]) -> std::process::Output {
    lstar()
        .args(["--quiet", "scen"])
        .arg(input)
        .args(extra)
        .output()
        .unwrap()
}

/// A 4 × 4 map with a wall segment at (2, 0) and (2, 1).
const MAP: &str = "type octile\nheight 4\nwidth 4\nmap\n..@.\n..@.\n....\n....\n";

fn write_set(dir: &Path, version: &str, problems: &[&str]) -> std::path::PathBuf {
    fs::write(dir.join("w.map"), MAP).unwrap();
    let scen = dir.join("w.map.scen");
    let mut text = format!("version {version}\n");
    for p in problems {
        text.push_str(p);
        text.push('\n');
    }
    fs::write(&scen, text).unwrap();
    scen
}

fn json(out: &[u8]) -> serde_json::Value {
    serde_json::from_slice(out).expect("JSON on stdout")
}

#[test]
fn blocked_problems_are_counted_invalid_and_the_others_checked() {
    let dir = tempfile::tempdir().unwrap();
    // (0, 0) → (3, 0) goes round the wall without cutting its corners: √2 + 5.
    let good = format!(
        "0\tw.map\t4\t4\t0\t0\t3\t0\t{:.8}",
        5.0 + std::f64::consts::SQRT_2
    );
    let scen = write_set(
        dir.path(),
        "1",
        &[
            &good,
            "0\tw.map\t4\t4\t2\t0\t3\t3\t4.2", // start blocked
            "0\tw.map\t4\t4\t0\t3\t2\t1\t2.4", // goal blocked
            "0\tw.map\t4\t4\t0\t0\t1\t0\t1",
        ],
    );
    let out = run_scen(&scen, &["--json"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    assert!(
        stderr.contains("line 3: start (2, 0) is a blocked cell of"),
        "{stderr}"
    );
    assert!(
        stderr.contains("line 4: goal (2, 1) is a blocked cell of"),
        "{stderr}"
    );
    assert!(!stderr.contains("version 1.0"), "{stderr}");
    let v = json(&out.stdout);
    assert_eq!(v["queries"], 2);
    assert_eq!(v["invalid"], 2);
    assert_eq!(v["mismatches"], 0);
    assert_eq!(v["per_map"][0]["invalid"], 2);

    let out = run_scen(&scen, &[]);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("2 invalid"), "{text}");
    assert!(
        text.contains("total: 2 queries, 0 mismatches, 2 invalid"),
        "{text}"
    );
}

#[test]
fn a_mismatch_beside_invalid_problems_still_fails() {
    let dir = tempfile::tempdir().unwrap();
    let scen = write_set(
        dir.path(),
        "1",
        &[
            "0\tw.map\t4\t4\t2\t0\t3\t3\t4.2",
            "0\tw.map\t4\t4\t0\t0\t1\t0\t7",
        ],
    );
    let out = run_scen(&scen, &["--json"]);
    assert_eq!(out.status.code(), Some(3));
    let v = json(&out.stdout);
    assert_eq!(
        (v["invalid"].as_u64(), v["mismatches"].as_u64()),
        (Some(1), Some(1))
    );
}

#[test]
fn version_1_0_is_noted_once() {
    let dir = tempfile::tempdir().unwrap();
    let scen = write_set(dir.path(), "1.0", &["0\tw.map\t4\t4\t0\t0\t1\t0\t1"]);
    fs::copy(&scen, dir.path().join("copy.map.scen")).unwrap();
    fs::copy(dir.path().join("w.map"), dir.path().join("copy.map")).unwrap();
    let out = run_scen(dir.path(), &[]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    assert_eq!(stderr.matches("version 1.0").count(), 1, "{stderr}");
    assert!(stderr.contains("2 of 2 scenario files"), "{stderr}");
    assert!(stderr.contains("older corner rules"), "{stderr}");
}
