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
