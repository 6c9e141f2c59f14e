//! What the end-to-end tests of the `lstar` binary share: the binary, and the check of a
//! finished run's exit code.
#![allow(dead_code)] // each test crate uses a part

use std::process::Output;

/// The `lstar` binary under test.
pub fn lstar() -> assert_cmd::Command {
    assert_cmd::Command::cargo_bin("lstar").expect("the lstar binary is built")
}

/// Asserts that `out` exited with `code`, showing its stderr if not.
pub fn assert_exit(out: &Output, code: i32) {
    assert_eq!(
        out.status.code(),
        Some(code),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The DEM the CLI ships as its demo asset (Jacksboro fault, ESRI ASCII).
pub fn asset() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/jacksboro_fault_dem.asc")
}

/// `lstar COMMAND FILE`, to add more flags to.
pub fn lstar_on(command: &str, file: impl AsRef<std::ffi::OsStr>) -> assert_cmd::Command {
    let mut cmd = lstar();
    cmd.arg(command).arg(file);
    cmd
}

/// `lstar plan MAP --from FROM --to TO`, to add more flags to.
pub fn plan(map: impl AsRef<std::ffi::OsStr>, from: &str, to: &str) -> assert_cmd::Command {
    let mut cmd = lstar_on("plan", map);
    cmd.args(["--from", from, "--to", to]);
    cmd
}

/// `lstar plan ASSET --from 100,100 --to 300,200 --json`, to add more flags to.
pub fn plan_on_asset() -> assert_cmd::Command {
    let mut cmd = plan(asset(), "100,100", "300,200");
    cmd.arg("--json");
    cmd
}

/// `[flag, file, flag, file, …]`, for `Command::args`.
pub fn file_flags<'a>(pairs: &[(&'a str, &'a std::path::Path)]) -> Vec<&'a std::ffi::OsStr> {
    pairs
        .iter()
        .flat_map(|&(flag, file)| [std::ffi::OsStr::new(flag), file.as_os_str()])
        .collect()
}
