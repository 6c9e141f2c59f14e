//! `--png-size` on `lstar plan` and `lstar demo`, and the figures written on the picture.

mod support;

use std::fs;

use support::{assert_exit, file_flags, lstar, plan_on_asset};

/// Width and height from a PNG's IHDR chunk.
fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert_eq!(&bytes[1..4], b"PNG");
    let be = |i: usize| u32::from_be_bytes(bytes[i..i + 4].try_into().unwrap());
    (be(16), be(20))
}

#[test]
fn plan_png_size_sets_the_long_side_and_svg_carries_the_figures() {
    let dir = tempfile::tempdir().unwrap();
    let (png, svg) = (dir.path().join("p.png"), dir.path().join("p.svg"));
    let out = plan_on_asset()
        .args(["--png-size", "700"])
        .args(file_flags(&[
            ("--png", png.as_path()),
            ("--svg", svg.as_path()),
        ]))
        .output()
        .unwrap();
    assert_exit(&out, 0);
    let (w, h) = png_size(&fs::read(&png).unwrap());
    assert_eq!(w.max(h), 700, "{w} x {h}");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let text = fs::read_to_string(&svg).unwrap();
    let cost = format!("cost {:.0} (cost units)", v["cost"].as_f64().unwrap());
    assert!(text.contains(&cost), "the SVG says {cost:?}");
    assert!(text.contains("Least-cost path on jacksboro_fault_dem.asc"));
    assert!(text.contains(r#"width="700""#) || text.contains(r#"height="700""#));
}

#[test]
fn default_picture_is_readable_and_bad_sizes_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = lstar()
        .arg("demo")
        .arg("--out")
        .arg(dir.path())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let (w, h) = png_size(&fs::read(dir.path().join("lstar-demo.png")).unwrap());
    assert_eq!(w.max(h), 1200, "{w} x {h}");
    let out = lstar()
        .args(["demo", "--png-size", "10", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--png-size"));
}
