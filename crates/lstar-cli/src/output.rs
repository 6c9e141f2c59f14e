//! Output files written atomically: to a temporary name beside the target, renamed when complete,
//! so an interrupted or failed run never leaves a partial file; and the text forms shared by the
//! commands (costs at any magnitude, the flag behind a library parameter).

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

/// Writes `bytes` to `path` through a temporary file in the same directory.
///
/// # Errors
/// When the directory is not writable or the rename fails; the message names the path.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let tmp = temp_name(path);
    let result = (|| -> std::io::Result<()> {
        let mut file = fs::File::create(&tmp)?;
        file.write_all(bytes)?;
        file.sync_all()?;
        fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result.with_context(|| format!("cannot write {}", path.display()))
}

fn temp_name(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
    path.with_file_name(format!(".{name}.lstar-tmp-{}", std::process::id()))
}

/// Refuses, before any work, outputs that would overwrite an input or each other, and outputs
/// whose folder does not exist, naming the flag. `inputs` and `outputs` pair a label (the flag,
/// or "the DEM") with its path; paths are compared after resolving `.`, `..` and links, so
/// `./dem.tif` and `dem.tif` are the same file.
///
/// # Errors
/// Two outputs on one file, an output on an input, a missing folder, or an output that is a
/// folder.
pub fn check_outputs(inputs: &[(&str, &Path)], outputs: &[(&str, &Path)]) -> Result<()> {
    let mut seen: Vec<(&str, &Path, PathBuf)> = Vec::new();
    for &(flag, path) in outputs {
        if path.is_dir() {
            anyhow::bail!(
                "{flag} {}: is a folder, expected a file name",
                path.display()
            );
        }
        let folder = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        if !folder.is_dir() {
            anyhow::bail!(
                "{flag} {}: the folder {} does not exist",
                path.display(),
                folder.display()
            );
        }
        let id = identity(path);
        for &(label, input) in inputs {
            if identity(input) == id {
                anyhow::bail!(
                    "{flag} {}: the output would overwrite {label} {}; choose another file",
                    path.display(),
                    input.display()
                );
            }
        }
        if let Some((other, other_path, _)) = seen.iter().find(|s| s.2 == id) {
            anyhow::bail!(
                "{flag} {} and {other} {}: two outputs on the same file; give each its own",
                path.display(),
                other_path.display()
            );
        }
        seen.push((flag, path, id));
    }
    Ok(())
}

/// The file `path` names: canonical if it exists, else its canonical folder joined with its name.
fn identity(path: &Path) -> PathBuf {
    if let Ok(p) = fs::canonicalize(path) {
        return p;
    }
    let folder = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    match (fs::canonicalize(folder), path.file_name()) {
        (Ok(f), Some(name)) => f.join(name),
        _ => path.to_path_buf(),
    }
}

/// A cost as text: three decimals within `[1e-3, 1e12)`, scientific notation outside (and `0`).
#[must_use]
pub fn cost_text(cost: f64) -> String {
    let magnitude = cost.abs();
    if magnitude == 0.0 || (1e-3..1e12).contains(&magnitude) || !cost.is_finite() {
        format!("{cost:.3}")
    } else {
        format!("{cost:.6e}")
    }
}

/// Writes command output to stdout. A reader that closed the pipe early (`lstar demo | head`)
/// ends the output quietly instead of panicking as `println!` does; the command still finishes
/// and exits with its own code. Any other write error is reported once on stderr.
pub fn write_stdout(args: std::fmt::Arguments<'_>) {
    use std::sync::atomic::{AtomicBool, Ordering};
    static CLOSED: AtomicBool = AtomicBool::new(false);
    if CLOSED.load(Ordering::Relaxed) {
        return;
    }
    if let Err(err) = std::io::stdout().lock().write_fmt(args) {
        CLOSED.store(true, Ordering::Relaxed);
        if err.kind() != std::io::ErrorKind::BrokenPipe {
            eprintln!("lstar: cannot write to stdout: {err}");
        }
    }
}

/// `println!` through [`write_stdout`].
macro_rules! outln {
    () => { crate::output::write_stdout(format_args!("\n")) };
    ($($arg:tt)*) => {
        crate::output::write_stdout(format_args!("{}\n", format_args!($($arg)*)))
    };
}
pub(crate) use outln;

/// The command-line flags that set the library parameter an error names, as a hint to append to
/// the message (empty when the error names none).
#[must_use]
pub fn flag_hint(err: &anyhow::Error) -> String {
    // The terrain's overflow error reads "… overflows on this raster: FIELD = …", whichever
    // error type carries it (the terrain's, or the facade's that wraps it).
    let text = format!("{err:#}");
    if text.contains("bucket ring") && text.contains("use df >= ") {
        return " (set by --df)".into();
    }
    if text.contains("cell size = ") {
        return " (the raster's pixel size, or --cell-size)".into();
    }
    let field = text
        .split_once("overflows on this raster: ")
        .and_then(|(_, rest)| rest.split_once(" = "))
        .map(|(field, _)| field);
    let flags = match field {
        Some("vertical_scale") => "--vertical-scale",
        Some("roughness k") => "--roughness",
        Some("up_weight") => "--uphill-weight",
        Some("down_weight") => "--downhill-weight",
        _ => return String::new(),
    };
    format!(" (set by {flags})")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_whole_file_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("a.txt");
        write_atomic(&target, b"hello").unwrap();
        assert_eq!(fs::read(&target).unwrap(), b"hello");
        let names: Vec<_> = fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 1, "{names:?}");
    }

    #[test]
    fn unwritable_target_is_an_error_naming_it() {
        let err = write_atomic(Path::new("/nonexistent-dir/x.png"), b"x").unwrap_err();
        assert!(format!("{err:#}").contains("/nonexistent-dir/x.png"));
    }

    #[test]
    fn outputs_on_inputs_or_each_other_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let dem = dir.path().join("dem.tif");
        fs::write(&dem, b"x").unwrap();
        let via_dot = dir.path().join(".").join("dem.tif");
        let out = dir.path().join("c.tif");
        let err = |inputs: &[(&str, &Path)], outputs: &[(&str, &Path)]| {
            format!("{:#}", check_outputs(inputs, outputs).unwrap_err())
        };
        let e = err(&[("the DEM", &dem)], &[("--out", &via_dot)]);
        assert!(e.contains("would overwrite the DEM"), "{e}");
        let e = err(&[], &[("--out", &out), ("--backlinks", &out)]);
        assert!(e.contains("--backlinks") && e.contains("same file"), "{e}");
        let e = err(&[], &[("--out", &dir.path().join("no/c.tif"))]);
        assert!(e.contains("does not exist"), "{e}");
        let e = err(&[], &[("--out", dir.path())]);
        assert!(e.contains("is a folder"), "{e}");
        check_outputs(
            &[("the DEM", &dem)],
            &[("--out", &out), ("--png", Path::new("p.png"))],
        )
        .unwrap();
    }

    #[test]
    fn costs_read_at_any_magnitude() {
        assert_eq!(super::cost_text(608.126_4), "608.126");
        assert_eq!(super::cost_text(0.0), "0.000");
        assert_eq!(super::cost_text(1.5e300), "1.500000e300");
        assert_eq!(super::cost_text(2.5e-7), "2.500000e-7");
        assert_eq!(super::cost_text(999_999_999_999.0), "999999999999.000");
        assert!(super::cost_text(1.667e304).len() < 20);
    }

    #[test]
    fn an_overflow_names_the_flag() {
        let err = anyhow::Error::new(lstar_terrain::TerrainError::Overflow {
            what: "heights",
            field: "vertical_scale",
            value: 1e308,
            max: 1e306,
        })
        .context("dem.tif");
        assert_eq!(super::flag_hint(&err), " (set by --vertical-scale)");
        assert_eq!(super::flag_hint(&anyhow::anyhow!("other")), "");
        let ring = lstar_core::SearchError::RingTooLarge {
            buckets: f64::INFINITY,
            max_w: 0.0,
            min_df: Some(4e-8),
        };
        assert_eq!(
            super::flag_hint(&anyhow::Error::new(ring)),
            " (set by --df)"
        );
    }
}
