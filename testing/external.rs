//! The one rule for tests that need data or tools from outside the repository (`LSTAR_DATA`,
//! GDAL): on a developer machine they skip with a message; when `CI=true` they fail, so that a
//! CI run without the data cannot show green. Each test crate includes this file with
//! `#[path = "…/testing/external.rs"] mod external;`.
#![allow(dead_code)] // each test crate uses a part

use std::ffi::OsString;
use std::path::PathBuf;

/// Whether `ci` (the value of `CI`) asks for strict runs: `true` or `1`, as CI services set it.
fn strict(ci: Option<&str>) -> bool {
    ci.is_some_and(|v| v.eq_ignore_ascii_case("true") || v == "1")
}

/// What to do when `what` is missing: `Ok(message)` to skip, `Err(message)` to fail.
///
/// # Errors
/// When `ci` asks for strict runs.
pub fn verdict(what: &str, ci: Option<&str>) -> Result<String, String> {
    if strict(ci) {
        Err(format!("{what}; CI=true, so this test must not skip"))
    } else {
        Ok(format!("SKIP: {what}"))
    }
}

/// Skips (prints why) or, when `CI=true`, fails (panics) because `what` is missing.
///
/// # Panics
/// When `CI=true`.
pub fn missing(what: &str) {
    match verdict(what, std::env::var("CI").ok().as_deref()) {
        Ok(message) => eprintln!("{message}"),
        Err(message) => panic!("{message}"),
    }
}

/// The folder that `value` (the value of `LSTAR_DATA`) names; an empty value counts as unset,
/// since `LSTAR_DATA=` would otherwise send every test to paths relative to its own folder.
fn root_from(value: Option<OsString>) -> Option<PathBuf> {
    value.filter(|v| !v.is_empty()).map(PathBuf::from)
}

/// The folder `LSTAR_DATA` names, when it is set and not empty; no message when it is not.
pub fn data_root() -> Option<PathBuf> {
    root_from(std::env::var_os("LSTAR_DATA"))
}

/// `$LSTAR_DATA/<rel>` when it exists; otherwise [`missing`] says why and this returns `None`.
pub fn lstar_data(rel: &str) -> Option<PathBuf> {
    let Some(dir) = data_root() else {
        missing("LSTAR_DATA is not set (export LSTAR_DATA=/path/to/data, see the data README)");
        return None;
    };
    let path = dir.join(rel);
    if path.exists() {
        Some(path)
    } else {
        missing(&format!("{} is missing", path.display()));
        None
    }
}

#[test]
fn missing_data_skips_on_a_developer_machine_and_fails_under_ci() {
    for ci in [None, Some("false"), Some("0"), Some("")] {
        let skip = verdict("LSTAR_DATA is not set", ci).unwrap();
        assert!(skip.starts_with("SKIP: LSTAR_DATA"), "{ci:?}: {skip}");
    }
    for ci in [Some("true"), Some("TRUE"), Some("1")] {
        let fail = verdict("x.tif is missing", ci).unwrap_err();
        assert!(
            fail.contains("x.tif is missing") && fail.contains("CI=true"),
            "{fail}"
        );
    }
}

#[test]
fn an_empty_lstar_data_counts_as_unset() {
    assert_eq!(root_from(None), None);
    assert_eq!(root_from(Some(OsString::new())), None);
    assert_eq!(
        root_from(Some(OsString::from("/data"))),
        Some(PathBuf::from("/data"))
    );
}
