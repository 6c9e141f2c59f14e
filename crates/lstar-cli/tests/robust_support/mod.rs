//! Helpers of `robustness.rs`: running `lstar`, and writing small files of every format at test
//! time (valid ones to truncate, and deliberately broken ones).

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;

/// What a finished `lstar` run returned.
pub struct Run {
    pub code: i32,
    pub stdout: String,
    pub stderr: String,
}

/// The `lstar` binary under test.
pub fn lstar() -> Command {
    Command::new(assert_cmd::cargo::cargo_bin("lstar"))
}

/// Runs `lstar args…` quietly and checks it did not panic.
pub fn run<I, S>(args: I) -> Run
where
    I: IntoIterator<Item = S>,
    S: AsRef<std::ffi::OsStr>,
{
    let cmd_args: Vec<std::ffi::OsString> =
        args.into_iter().map(|a| a.as_ref().to_owned()).collect();
    let out = lstar()
        .arg("--quiet")
        .args(&cmd_args)
        .output()
        .expect("lstar runs");
    let run = Run {
        code: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    };
    // ROBUST_DUMP=FILE appends every run to FILE: how ROBUSTNESS.md's messages were collected.
    if let Some(dump) = std::env::var_os("ROBUST_DUMP") {
        use std::io::Write;
        let mut f = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(dump)
            .unwrap();
        let args: Vec<String> = cmd_args
            .iter()
            .map(|a| a.to_string_lossy().into_owned())
            .collect();
        let test = std::thread::current().name().unwrap_or("?").to_owned();
        writeln!(
            f,
            "TEST {test}\nARGS {}\nEXIT {}\nERR {}\nOUT {}",
            args.join(" "),
            run.code,
            run.stderr.trim_end(),
            run.stdout.lines().next().unwrap_or_default()
        )
        .unwrap();
    }
    assert!(
        !run.stderr.contains("panicked") && !run.stderr.contains("RUST_BACKTRACE"),
        "lstar panicked: {}",
        run.stderr
    );
    run
}

/// Runs `lstar plan FILE --from 0,0 --to 1,1 extra…`.
pub fn plan(file: &Path, extra: &[&str]) -> Run {
    let mut args: Vec<String> = vec![
        "plan".into(),
        file.display().to_string(),
        "--from".into(),
        "0,0".into(),
        "--to".into(),
        "1,1".into(),
    ];
    args.extend(extra.iter().map(|s| (*s).to_owned()));
    run(args)
}

/// Runs `lstar plan FILE --from FROM --to TO extra…`.
pub fn plan_between(file: &Path, from: &str, to: &str, extra: &[&str]) -> Run {
    let mut args = vec!["plan", file.to_str().unwrap(), "--from", from, "--to", to];
    args.extend_from_slice(extra);
    run(args)
}

/// Asserts an error run: exit 2, one `lstar: error:` line naming `file` and every fragment.
pub fn assert_error(run: &Run, file: &Path, fragments: &[&str]) {
    assert_error_unnamed(run, fragments);
    let name = file.file_name().unwrap().to_string_lossy();
    assert!(
        run.stderr.contains(name.as_ref()),
        "message does not name {name}: {}",
        run.stderr
    );
}

/// Asserts an error run (exit 2, one `lstar: error:` line with every fragment) whose message
/// need not name the input file: errors about a flag's value, which name the flag.
pub fn assert_error_unnamed(run: &Run, fragments: &[&str]) {
    assert_eq!(run.code, 2, "exit code; stderr: {}", run.stderr);
    assert!(
        run.stderr.starts_with("lstar: error: "),
        "message: {}",
        run.stderr
    );
    for f in fragments {
        assert!(
            run.stderr.contains(f),
            "message lacks {f:?}: {}",
            run.stderr
        );
    }
}

/// Peak resident set size, in bytes, and exit code of `lstar --quiet args…` run alone.
///
/// Measured with GNU time (`/usr/bin/time -f "%M %x"`), which forks the command from its own
/// small process: the kernel counts an exec'd process's peak from the memory of the process
/// that exec'd it, so `wait4` on a child spawned straight from this (large, multi-test) process
/// would report this process's peak. Without GNU time, `VmHWM` of `/proc/PID/status` is polled
/// instead (it is per address space, so the new image starts at zero).
pub fn peak_rss(args: &[&str]) -> (i32, u64) {
    use std::process::Stdio;
    let time = Path::new("/usr/bin/time");
    if time.exists() {
        let out_file = tempfile::NamedTempFile::new().unwrap();
        let status = Command::new(time)
            .args(["-f", "%M %x", "-o"])
            .arg(out_file.path())
            .arg(assert_cmd::cargo::cargo_bin("lstar"))
            .arg("--quiet")
            .args(args)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status()
            .unwrap();
        let text = std::fs::read_to_string(out_file.path()).unwrap();
        let last = text.lines().last().unwrap_or_default();
        let mut parts = last.split_whitespace();
        let kib: u64 = parts
            .next()
            .and_then(|s| s.parse().ok())
            .unwrap_or_else(|| panic!("time said {text:?}"));
        let code: i32 = parts
            .next()
            .and_then(|s| s.parse().ok())
            .unwrap_or(status.code().unwrap_or(-1));
        return (code, kib * 1024);
    }
    let mut child = lstar()
        .arg("--quiet")
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let status_file = format!("/proc/{}/status", child.id());
    let mut peak = 0u64;
    loop {
        if let Ok(text) = std::fs::read_to_string(&status_file) {
            if let Some(line) = text.lines().find(|l| l.starts_with("VmHWM:")) {
                let kib: u64 = line
                    .split_whitespace()
                    .nth(1)
                    .and_then(|s| s.parse().ok())
                    .unwrap_or(0);
                peak = peak.max(kib * 1024);
            }
        }
        if let Some(status) = child.try_wait().unwrap() {
            return (status.code().unwrap_or(-1), peak);
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
}

/// A deterministic byte stream (the top byte of each `SplitMix64` draw).
pub fn pseudo_random(seed: u64, n: usize) -> Vec<u8> {
    let mut rng = lstar_core::rng::SplitMix64::new(seed);
    (0..n).map(|_| rng.next_u64().to_be_bytes()[0]).collect()
}

/// A little-endian `<f4` C-order `.npy` header for `rows × cols`, padded to 64 bytes.
pub fn npy_header(rows: u64, cols: u64) -> Vec<u8> {
    let dict = format!("{{'descr': '<f4', 'fortran_order': False, 'shape': ({rows}, {cols}), }}");
    let mut header = dict.into_bytes();
    let total = 10 + header.len() + 1;
    let pad = (64 - total % 64) % 64;
    header.extend(std::iter::repeat_n(b' ', pad));
    header.push(b'\n');
    let mut out = b"\x93NUMPY\x01\x00".to_vec();
    out.extend_from_slice(&u16::try_from(header.len()).unwrap().to_le_bytes());
    out.extend(header);
    out
}

/// A `.npy` of `f32` heights, row-major.
pub fn npy(width: usize, height: usize, z: &[f32]) -> Vec<u8> {
    assert_eq!(z.len(), width * height);
    let mut out = npy_header(height as u64, width as u64);
    for v in z {
        out.extend_from_slice(&v.to_le_bytes());
    }
    out
}

/// A `.npy` of `width × height` with a smooth surface, written straight to `path` (no
/// intermediate buffer of the whole file).
pub fn write_big_npy(path: &Path, width: usize, height: usize) {
    use std::io::Write;
    let mut f = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
    f.write_all(&npy_header(height as u64, width as u64))
        .unwrap();
    let mut row = Vec::with_capacity(width * 4);
    for r in 0..height {
        row.clear();
        for c in 0..width {
            #[allow(clippy::cast_precision_loss)]
            let z = ((c as f32) * 0.01).sin() * 0.3 + ((r as f32) * 0.013).cos() * 0.3;
            row.extend_from_slice(&z.to_le_bytes());
        }
        f.write_all(&row).unwrap();
    }
    f.flush().unwrap();
}

/// An ESRI ASCII grid.
pub fn asc(width: usize, height: usize, z: &[f32]) -> String {
    let mut s = format!(
        "ncols {width}\nnrows {height}\nxllcorner 0\nyllcorner 0\ncellsize 1\nNODATA_value -9999\n"
    );
    for row in z.chunks(width) {
        let line: Vec<String> = row.iter().map(ToString::to_string).collect();
        s.push_str(&line.join(" "));
        s.push('\n');
    }
    s
}

/// A Moving AI map from rows of `.`/`@`.
pub fn map(rows: &[&str]) -> String {
    format!(
        "type octile\nheight {}\nwidth {}\nmap\n{}\n",
        rows.len(),
        rows[0].len(),
        rows.join("\n")
    )
}

/// A baseline little-endian TIFF, one strip, with the given sample layout and compression tag.
pub fn tiff(
    width: u32,
    height: u32,
    bits: u16,
    sample_format: u16,
    compression: u16,
    data: &[u8],
) -> Vec<u8> {
    // (tag, type, value); type 3 = SHORT, 4 = LONG.
    let n_entries = 10u32;
    let data_offset = 8 + 2 + n_entries * 12 + 4;
    let entries: [(u16, u16, u32); 10] = [
        (256, 4, width),
        (257, 4, height),
        (258, 3, u32::from(bits)),
        (259, 3, u32::from(compression)),
        (262, 3, 1),
        (273, 4, data_offset),
        (277, 3, 1),
        (278, 4, height),
        (279, 4, u32::try_from(data.len()).unwrap()),
        (339, 3, u32::from(sample_format)),
    ];
    let mut out = b"II*\0".to_vec();
    out.extend_from_slice(&8u32.to_le_bytes());
    out.extend_from_slice(&u16::try_from(n_entries).unwrap().to_le_bytes());
    for (tag, ty, value) in entries {
        out.extend_from_slice(&tag.to_le_bytes());
        out.extend_from_slice(&ty.to_le_bytes());
        out.extend_from_slice(&1u32.to_le_bytes());
        if ty == 3 {
            out.extend_from_slice(&u16::try_from(value).unwrap().to_le_bytes());
            out.extend_from_slice(&[0, 0]);
        } else {
            out.extend_from_slice(&value.to_le_bytes());
        }
    }
    out.extend_from_slice(&0u32.to_le_bytes());
    assert_eq!(out.len() as u32, data_offset);
    out.extend_from_slice(data);
    out
}

/// A valid uncompressed Float32 TIFF.
pub fn tiff_f32(width: u32, height: u32, z: &[f32]) -> Vec<u8> {
    let data: Vec<u8> = z.iter().flat_map(|v| v.to_le_bytes()).collect();
    tiff(width, height, 32, 3, 1, &data)
}

/// An SRTM tile of `n × n` big-endian `i16` (the reader accepts any square).
pub fn hgt(n: usize, z: impl Fn(usize, usize) -> i16) -> Vec<u8> {
    let mut out = Vec::with_capacity(2 * n * n);
    for r in 0..n {
        for c in 0..n {
            out.extend_from_slice(&z(c, r).to_be_bytes());
        }
    }
    out
}

/// A 16-bit grayscale PNG heightmap.
pub fn png16(width: u32, height: u32, z: impl Fn(u32, u32) -> u16) -> Vec<u8> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, width, height);
        enc.set_color(png::ColorType::Grayscale);
        enc.set_depth(png::BitDepth::Sixteen);
        let mut w = enc.write_header().unwrap();
        let mut data = Vec::new();
        for r in 0..height {
            for c in 0..width {
                data.extend_from_slice(&z(c, r).to_be_bytes());
            }
        }
        w.write_image_data(&data).unwrap();
    }
    out
}

/// Writes `bytes` to `dir/name` and returns the path.
pub fn write(dir: &Path, name: &str, bytes: impl AsRef<[u8]>) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    path
}

/// One valid small file of every raster format, by extension (hgt under an SRTM name).
pub fn valid_files(dir: &Path) -> Vec<(&'static str, PathBuf)> {
    let z: Vec<f32> = (0..64).map(|i| (i % 7) as f32 * 0.1).collect();
    vec![
        (
            "map",
            write(dir, "ok.map", map(&["....", "....", "....", "...."])),
        ),
        ("asc", write(dir, "ok.asc", asc(8, 8, &z))),
        ("tif", write(dir, "ok.tif", tiff_f32(8, 8, &z))),
        (
            "hgt",
            write(
                dir,
                "N44W072.hgt",
                hgt(16, |c, r| i16::try_from(c + r).unwrap()),
            ),
        ),
        ("npy", write(dir, "ok.npy", npy(8, 8, &z))),
        (
            "png",
            write(dir, "ok.png", png16(8, 8, |c, _| u16::from(c % 2 == 0))),
        ),
    ]
}

/// Every `.map` of the committed fixtures directory, and the `.scen`.
pub fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../lstar-io/tests/fixtures")
}
