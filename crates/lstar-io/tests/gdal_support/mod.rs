//! GDAL as the reference in tests: run its tools, read `gdalinfo -json`, dump a band.
#![allow(dead_code)]

#[path = "../../../../testing/external.rs"]
pub mod external;

use std::path::Path;
use std::process::Command;

use serde_json::Value;

/// Whether `gdalinfo` and `gdal_translate` run. Without them a test skips with a message, but
/// fails when `CI=true` (CI installs GDAL).
pub fn gdal_or_skip() -> bool {
    let ok = |tool: &str| {
        Command::new(tool)
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success())
    };
    if ok("gdal_translate") && ok("gdalinfo") && ok("ogrinfo") {
        return true;
    }
    external::missing("gdalinfo/gdal_translate/ogrinfo not found (apt-get install gdal-bin)");
    false
}

/// Runs a tool, panicking with its stderr if it fails.
pub fn run(cmd: &mut Command) -> std::process::Output {
    let out = cmd.output().expect("run GDAL tool");
    assert!(
        out.status.success(),
        "{cmd:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// `gdalinfo -json [-stats]`.
pub fn gdalinfo(path: &Path, stats: bool) -> Value {
    let mut cmd = Command::new("gdalinfo");
    cmd.arg("-json");
    if stats {
        cmd.arg("-stats");
    }
    serde_json::from_slice(&run(cmd.arg(path)).stdout).unwrap()
}

/// The EPSG code GDAL reports for a raster (`stac.proj:epsg`), if any.
pub fn raster_epsg(info: &Value) -> Option<u64> {
    info.pointer("/stac/proj:epsg").and_then(Value::as_u64)
}

/// Band 1 as GDAL reads it, converted to Float64 (exact for every type written here).
pub fn band_f64(path: &Path, scratch: &Path) -> Vec<f64> {
    let raw = scratch.join(format!(
        "dump-{}.bin",
        path.file_name().unwrap().to_string_lossy()
    ));
    run(Command::new("gdal_translate")
        .args(["-q", "-of", "ENVI", "-ot", "Float64"])
        .arg(path)
        .arg(&raw));
    let bytes = std::fs::read(&raw).unwrap();
    let header = std::fs::read_to_string(raw.with_extension("hdr")).unwrap_or_default();
    let big = header.contains("byte order = 1");
    bytes
        .chunks_exact(8)
        .map(|c| {
            let b: [u8; 8] = c.try_into().unwrap();
            if big {
                f64::from_be_bytes(b)
            } else {
                f64::from_le_bytes(b)
            }
        })
        .collect()
}

/// `ogrinfo -ro -al -so FILE`: the summary of every layer, as text (GDAL 3.6 has no `-json`).
pub fn ogrinfo_summary(file: &Path) -> String {
    String::from_utf8(
        run(Command::new("ogrinfo")
            .args(["-ro", "-al", "-so"])
            .arg(file))
        .stdout,
    )
    .unwrap()
}

/// The value after `key` on the first line of an `ogrinfo` summary that starts with it.
///
/// # Panics
/// If no line does.
pub fn summary_field(summary: &str, key: &str) -> String {
    summary
        .lines()
        .find_map(|l| l.strip_prefix(key))
        .unwrap_or_else(|| panic!("no {key} in\n{summary}"))
        .trim()
        .to_owned()
}
