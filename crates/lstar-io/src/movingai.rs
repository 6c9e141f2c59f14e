//! Moving AI Lab grid benchmarks: `.map` grids and `.scen` scenario files
//! (Sturtevant, "Benchmarks for Grid-Based Pathfinding", 2012).
//!
//! `.map`: `type octile`, `height H`, `width W` (height first, but either order is accepted),
//! `map`, then H lines of W characters. `.`, `G` and `S` are passable; `@`, `O`, `T` and `W`
//! are blocked (octile rules: water is not entered from land). Lines may end in CRLF.
//!
//! `.scen`: an optional first line `version 1` / `version 1.0`, then one problem per line:
//! `bucket map width height start_x start_y goal_x goal_y optimal_length`, tab- or
//! space-separated, CRLF or LF.

use std::path::{Path, PathBuf};

use lstar_terrain::{GeoTransform, Raster};

use crate::error::check_cells;
use crate::util::{read_file, read_file_within};
use crate::{IoError, ReadOptions};

/// A Moving AI grid: `passable[y * width + x]`, (0, 0) top-left.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MovingAiMap {
    /// Columns.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// Row-major passability.
    pub passable: Vec<bool>,
}

/// Iterates over lines, stripping a trailing `\r`, with 1-based numbers.
fn lines(bytes: &[u8]) -> impl Iterator<Item = (usize, &[u8])> {
    bytes
        .split(|&b| b == b'\n')
        .map(|l| l.strip_suffix(b"\r").unwrap_or(l))
        .enumerate()
        .map(|(i, l)| (i + 1, l))
}

fn text(line: &[u8]) -> String {
    String::from_utf8_lossy(line).into_owned()
}

/// The header up to its `map` line: (width, height, line number of `map`).
fn header<'a>(
    it: &mut impl Iterator<Item = (usize, &'a [u8])>,
) -> Result<(u64, u64, usize), IoError> {
    let (mut width, mut height) = (None, None);
    let mut header_end = None;
    for (n, line) in it {
        let s = text(line);
        let mut words = s.split_whitespace();
        let Some(key) = words.next() else { continue };
        let value = words.next();
        let key_lc = key.to_ascii_lowercase();
        let number = |slot: &mut Option<u64>| -> Result<(), IoError> {
            let v = value.and_then(|v| v.parse::<u64>().ok()).ok_or_else(|| {
                IoError::malformed(format!("line {n} ({key_lc})"), "a non-negative integer", &s)
            })?;
            if slot.replace(v).is_some() {
                return Err(IoError::malformed(
                    format!("line {n}"),
                    format!("a single `{key_lc}` line"),
                    &s,
                ));
            }
            Ok(())
        };
        match key_lc.as_str() {
            "type" => {}
            "height" => number(&mut height)?,
            "width" => number(&mut width)?,
            "map" => {
                header_end = Some(n);
                break;
            }
            _ => {
                return Err(IoError::malformed(
                    format!("line {n}"),
                    "a header line `type`, `height H`, `width W` or `map`",
                    &s,
                ))
            }
        }
    }
    let Some(map_line) = header_end else {
        return Err(IoError::malformed(
            "header",
            "a `map` line after `type`, `height` and `width`",
            "end of file",
        ));
    };
    let width = width.ok_or_else(|| IoError::malformed("header", "a `width W` line", "none"))?;
    let height = height.ok_or_else(|| IoError::malformed("header", "a `height H` line", "none"))?;
    Ok((width, height, map_line))
}

/// Appends map row `rows` (line `n`, `w` cells) to `passable`.
fn grid_row(
    n: usize,
    rows: usize,
    line: &[u8],
    w: usize,
    passable: &mut Vec<bool>,
) -> Result<(), IoError> {
    // Some files pad lines with trailing spaces.
    let trimmed = line
        .iter()
        .rposition(|&b| b != b' ' && b != b'\t')
        .map_or(&line[..0], |p| &line[..=p]);
    if trimmed.len() != w {
        return Err(IoError::malformed(
            format!("line {n} (map row {rows})"),
            format!("{w} cells (header width)"),
            format!("{} cells: {}", trimmed.len(), text(trimmed)),
        ));
    }
    for (col, &c) in trimmed.iter().enumerate() {
        passable.push(match c {
            b'.' | b'G' | b'S' => true,
            b'@' | b'O' | b'T' | b'W' => false,
            _ => {
                return Err(IoError::malformed(
                    format!("line {n}, column {}", col + 1),
                    "a terrain character . G S @ O T W",
                    text(&[c]),
                ))
            }
        });
    }
    Ok(())
}

impl MovingAiMap {
    /// Parses a `.map` file's bytes with the default cell budget.
    ///
    /// # Errors
    /// [`IoErrorKind::Malformed`](crate::IoErrorKind::Malformed) naming the line (a missing or
    /// repeated header field, a map line of the wrong length, an unknown terrain character),
    /// [`IoErrorKind::Truncated`](crate::IoErrorKind::Truncated) if there are fewer than `height`
    /// map lines, [`IoErrorKind::TooLarge`](crate::IoErrorKind::TooLarge) for a header beyond the
    /// budget.
    pub fn parse(bytes: &[u8]) -> Result<Self, IoError> {
        Self::parse_with_budget(bytes, crate::ReadOptions::DEFAULT_MAX_CELLS)
    }

    /// Parses a `.map` file's bytes, refusing headers claiming more than `max_cells` cells.
    ///
    /// # Errors
    /// As [`MovingAiMap::parse`].
    #[allow(clippy::too_many_lines)]
    pub fn parse_with_budget(bytes: &[u8], max_cells: u64) -> Result<Self, IoError> {
        let mut it = lines(bytes);
        let (width, height, map_line) = header(&mut it)?;
        // Each map cell takes at least one byte of the file.
        let cells = check_cells(width, height, max_cells, bytes.len() as u64, 1, 1)?;
        let (w, h) = (
            usize::try_from(width).unwrap_or(usize::MAX),
            usize::try_from(height).unwrap_or(usize::MAX),
        );
        let mut passable = Vec::with_capacity(cells);
        let mut rows = 0usize;
        for (n, line) in it.by_ref() {
            if rows == h {
                // Trailing blank lines are fine; anything else is a lying header.
                if line.iter().all(u8::is_ascii_whitespace) {
                    continue;
                }
                return Err(IoError::malformed(
                    format!("line {n}"),
                    format!("end of file after {h} map lines (header says height {h})"),
                    text(line),
                ));
            }
            grid_row(n, rows, line, w, &mut passable)?;
            rows += 1;
        }
        if rows < h {
            return Err(IoError::malformed(
                format!("line {}", map_line + rows + 1),
                format!("{h} map lines (header height)"),
                format!("end of file after {rows}"),
            ));
        }
        Ok(Self {
            width: w,
            height: h,
            passable,
        })
    }

    /// Reads a `.map` file.
    ///
    /// # Errors
    /// [`IoErrorKind::Io`](crate::IoErrorKind::Io) if the file cannot be read, else as
    /// [`MovingAiMap::parse`], naming `path`.
    pub fn read(path: &Path, max_cells: u64) -> Result<Self, IoError> {
        let bytes = read_file_within(path, max_cells, 4, "Moving AI .map")?;
        Self::parse_with_budget(&bytes, max_cells).map_err(|e| e.with_path(path))
    }

    /// Whether (`x`, `y`) is inside and passable.
    #[must_use]
    pub fn is_passable(&self, x: usize, y: usize) -> bool {
        x < self.width
            && y < self.height
            && self
                .passable
                .get(y * self.width + x)
                .copied()
                .unwrap_or(false)
    }

    /// The grid as a raster: 0.0 for passable cells, NaN (nodata, an obstacle) for blocked ones;
    /// 1-unit cells, origin (0, 0), row 0 at the top.
    ///
    /// # Errors
    /// [`IoErrorKind::Raster`](crate::IoErrorKind::Raster) if the grid is empty.
    pub fn to_raster(&self) -> Result<Raster<f32>, IoError> {
        let data = self
            .passable
            .iter()
            .map(|&p| if p { 0.0 } else { f32::NAN })
            .collect();
        Raster::new(self.width, self.height, data).map_err(IoError::raster)
    }
}

/// Reads a `.map` file as a raster ([`MovingAiMap::to_raster`]), with the cells of
/// [`ReadOptions::cell_size`] if given: the `(path, &ReadOptions)` shape every reader has.
///
/// # Errors
/// As [`MovingAiMap::read`], naming `path`.
pub fn read(path: &Path, options: &ReadOptions) -> Result<Raster<f32>, IoError> {
    let map = MovingAiMap::read(path, options.max_cells)?;
    let raster = map.to_raster().map_err(|e| e.with_path(path))?;
    match options.cell_size {
        Some(size) => raster
            .with_geotransform(GeoTransform::unit(size))
            .map_err(|e| IoError::raster(e).with_path(path)),
        None => Ok(raster),
    }
}

/// One problem of a scenario file.
#[derive(Clone, Debug, PartialEq)]
pub struct ScenEntry {
    /// Difficulty bucket.
    pub bucket: u32,
    /// The map column, as written (often a path that does not exist here).
    pub map: String,
    /// Map width as stated.
    pub map_width: usize,
    /// Map height as stated.
    pub map_height: usize,
    /// Start (x = column, y = row).
    pub start: (usize, usize),
    /// Goal (x = column, y = row).
    pub goal: (usize, usize),
    /// Optimal length with moves of 1 and √2, no corner cutting (printed to ~6 digits).
    pub optimal_length: f64,
}

/// A parsed `.scen` file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Scenario {
    /// The version line's value (`1`, `1.0`), if present.
    pub version: Option<String>,
    /// The problems, in file order.
    pub entries: Vec<ScenEntry>,
}

impl ScenEntry {
    /// The problem on line `n` (its text trimmed, not empty).
    fn parse(n: usize, trimmed: &str) -> Result<Self, IoError> {
        const NAMES: [&str; 9] = [
            "bucket",
            "map",
            "width",
            "height",
            "start_x",
            "start_y",
            "goal_x",
            "goal_y",
            "optimal_length",
        ];
        let fields: Vec<&str> = if trimmed.contains('\t') {
            trimmed.split('\t').map(str::trim).collect()
        } else {
            trimmed.split_whitespace().collect()
        };
        if fields.len() != 9 {
            return Err(IoError::malformed(
                format!("line {n}"),
                "9 fields: bucket map width height start_x start_y goal_x goal_y optimal_length",
                format!("{} fields: {trimmed}", fields.len()),
            ));
        }
        let int = |i: usize| -> Result<usize, IoError> {
            fields[i].parse::<usize>().map_err(|_| {
                IoError::malformed(
                    format!("line {n}, field {}", NAMES[i]),
                    "a non-negative integer",
                    fields[i],
                )
            })
        };
        let bucket = u32::try_from(int(0)?).map_err(|_| {
            IoError::malformed(
                format!("line {n}, field bucket"),
                "a 32-bit bucket",
                fields[0],
            )
        })?;
        let optimal_length = fields[8]
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite() && *v >= 0.0)
            .ok_or_else(|| {
                IoError::malformed(
                    format!("line {n}, field optimal_length"),
                    "a non-negative number",
                    fields[8],
                )
            })?;
        let entry = Self {
            bucket,
            map: fields[1].to_owned(),
            map_width: int(2)?,
            map_height: int(3)?,
            start: (int(4)?, int(5)?),
            goal: (int(6)?, int(7)?),
            optimal_length,
        };
        for (what, (x, y)) in [("start", entry.start), ("goal", entry.goal)] {
            if x >= entry.map_width || y >= entry.map_height {
                return Err(IoError::malformed(
                    format!("line {n}, field {what}"),
                    format!(
                        "a cell inside the stated {} x {} map",
                        entry.map_width, entry.map_height
                    ),
                    format!("({x}, {y})"),
                ));
            }
        }
        Ok(entry)
    }
}

impl Scenario {
    /// Parses a `.scen` file's bytes.
    ///
    /// # Errors
    /// [`IoErrorKind::Malformed`](crate::IoErrorKind::Malformed) naming the line and field that is
    /// missing or not a number.
    pub fn parse(bytes: &[u8]) -> Result<Self, IoError> {
        let mut out = Self::default();
        for (n, line) in lines(bytes) {
            let s = text(line);
            let trimmed = s.trim();
            if trimmed.is_empty() {
                continue;
            }
            if out.entries.is_empty() && out.version.is_none() {
                if let Some(rest) = trimmed.strip_prefix("version") {
                    out.version = Some(rest.trim().to_owned());
                    continue;
                }
            }
            out.entries.push(ScenEntry::parse(n, trimmed)?);
        }
        Ok(out)
    }

    /// Reads a `.scen` file.
    ///
    /// # Errors
    /// [`IoErrorKind::Io`](crate::IoErrorKind::Io), or as [`Scenario::parse`] naming `path`.
    pub fn read(path: &Path) -> Result<Self, IoError> {
        let bytes = read_file(path)?;
        Self::parse(&bytes).map_err(|e| e.with_path(path))
    }
}

/// Finds the `.map` file of a scenario by file name.
///
/// The map column of `.scen` files often names a path that does not exist, so the map is matched
/// by file name: the scenario's own name without `.scen` (`arena.map.scen` → `arena.map`), then
/// the file name of the first entry's map column. For each name, it tries in order:
/// `maps_dir/NAME`, `maps_dir/SET/NAME` (SET = the scenario's folder name), `maps_dir/*/NAME`,
/// the scenario's folder, `../../maps/SET/NAME` from it (the benchmark layout
/// `scenarios/SET/x.map.scen` ↔ `maps/SET/x.map`), and the map column as a path relative to the
/// scenario's folder.
///
/// # Errors
/// [`IoErrorKind::MapNotFound`](crate::IoErrorKind::MapNotFound) listing every path tried;
/// [`IoErrorKind::Io`](crate::IoErrorKind::Io)/[`IoErrorKind::Malformed`](crate::IoErrorKind::Malformed)
/// if the scenario must be read to learn the map column and cannot be.
pub fn find_scen_map(scen_path: &Path, maps_dir: Option<&Path>) -> Result<PathBuf, IoError> {
    let mut names: Vec<String> = Vec::new();
    if let Some(name) = scen_path.file_name().and_then(|n| n.to_str()) {
        if let Some(stem) = name.strip_suffix(".scen") {
            if !stem.is_empty() {
                names.push(stem.to_owned());
            }
        }
    }
    let scen_dir = scen_path.parent().unwrap_or(Path::new("."));
    let set = scen_dir.file_name().map(PathBuf::from);
    let mut searched = Vec::new();
    let try_names = |names: &[String], searched: &mut Vec<PathBuf>| -> Option<PathBuf> {
        for name in names {
            let mut candidates = Vec::new();
            if let Some(dir) = maps_dir {
                candidates.push(dir.join(name));
                if let Some(set) = &set {
                    candidates.push(dir.join(set).join(name));
                }
                if let Ok(rd) = std::fs::read_dir(dir) {
                    let mut subdirs: Vec<PathBuf> = rd
                        .filter_map(Result::ok)
                        .map(|e| e.path())
                        .filter(|p| p.is_dir())
                        .collect();
                    subdirs.sort();
                    candidates.extend(subdirs.into_iter().map(|d| d.join(name)));
                }
            }
            candidates.push(scen_dir.join(name));
            if let Some(set) = &set {
                candidates.push(scen_dir.join("../../maps").join(set).join(name));
            }
            for c in candidates {
                if c.is_file() {
                    return Some(c);
                }
                if !searched.contains(&c) {
                    searched.push(c);
                }
            }
        }
        None
    };
    if let Some(found) = try_names(&names, &mut searched) {
        return Ok(found);
    }
    // Fall back to the map column of the first entry.
    let scen = Scenario::read(scen_path)?;
    if let Some(first) = scen.entries.first() {
        let column = first.map.replace('\\', "/");
        let column_path = Path::new(&column);
        if let Some(file) = column_path.file_name().and_then(|n| n.to_str()) {
            let extra = vec![file.to_owned()];
            if let Some(found) = try_names(&extra, &mut searched) {
                return Ok(found);
            }
            if !names.contains(&extra[0]) {
                names.extend(extra);
            }
        }
        let relative = scen_dir.join(column_path);
        if relative.is_file() {
            return Ok(relative);
        }
        if !searched.contains(&relative) {
            searched.push(relative);
        }
    }
    Err(IoError::new(
        scen_path,
        crate::IoErrorKind::MapNotFound {
            map_name: names.join(" or "),
            searched,
        },
    ))
}
