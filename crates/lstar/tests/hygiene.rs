//! Source-level rules the compiler cannot check for us: no library message names a command-line
//! flag, and the crates without `unsafe` forbid it.

use std::fs;
use std::path::{Path, PathBuf};

fn crates_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The string literals of a line that is code (not a comment).
fn literals(line: &str) -> Vec<&str> {
    let code = line.trim_start();
    if code.starts_with("//") {
        return Vec::new();
    }
    code.split('"').skip(1).step_by(2).collect()
}

#[test]
fn no_library_message_names_a_cli_flag() {
    let mut files = Vec::new();
    for lib in ["lstar-core", "lstar-terrain", "lstar-io", "lstar"] {
        rust_files(&crates_dir().join(lib).join("src"), &mut files);
    }
    assert!(files.len() > 20, "found {} files", files.len());
    let mut offenders = Vec::new();
    for file in &files {
        let text = fs::read_to_string(file).unwrap();
        for (n, line) in text.lines().enumerate() {
            for lit in literals(line) {
                let flag = lit
                    .split("--")
                    .skip(1)
                    .any(|rest| rest.starts_with(|c: char| c.is_ascii_lowercase()));
                if flag {
                    offenders.push(format!("{}:{}: {lit}", file.display(), n + 1));
                }
            }
        }
    }
    assert!(offenders.is_empty(), "{offenders:#?}");
}

#[test]
fn crates_without_unsafe_forbid_it() {
    for root in [
        "lstar/src/lib.rs",
        "lstar-io/src/lib.rs",
        "lstar-cli/src/lib.rs",
        "lstar-cli/src/main.rs",
    ] {
        let text = fs::read_to_string(crates_dir().join(root)).unwrap();
        assert!(text.contains("#![forbid(unsafe_code)]"), "{root}");
    }
}
