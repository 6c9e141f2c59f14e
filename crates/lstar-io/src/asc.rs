//! ESRI ASCII grids (`.asc`), with the CRS from a `.prj` beside them.
//!
//! Header keys (case-insensitive, any order): `ncols`, `nrows`, `xllcorner` or `xllcenter`,
//! `yllcorner` or `yllcenter`, `cellsize` or `dx` + `dy`, optional `nodata_value`. Then
//! `nrows × ncols` numbers, row 0 north. Cells equal to `nodata_value`, and non-finite values,
//! read as NaN.
//!
//! **CRS.** From `NAME.prj` if present: WKT starting with `GEOGCS`/`GEOGCRS` is geographic;
//! an `AUTHORITY["EPSG","code"]` (or WKT2 `ID["EPSG",code]`) directly inside the outermost node
//! gives the EPSG code. **Without a `.prj`** the reader guesses: if the whole extent lies within
//! longitude −180…360 and latitude −90…90 and the cell size is below 1, the raster is taken as
//! geographic (degrees), with no EPSG code. This matches the shipped
//! `jacksboro_fault_dem.asc` (3″ cells in Tennessee); a projected grid in metres would have to be
//! tiny and near the false origin to be mistaken for degrees.

use std::path::Path;

use lstar_terrain::{Crs, GeoTransform, Raster};

use crate::error::check_cells;
use crate::util::{finite_or_nan, read_file, read_file_within};
use crate::{IoError, ReadOptions};

/// Parses the bytes of an `.asc` file; `prj` is the text of the `.prj` beside it, if any.
///
/// # Errors
/// [`IoErrorKind::Malformed`](crate::IoErrorKind::Malformed) naming the header field or the line of
/// a bad value, [`IoErrorKind::Truncated`](crate::IoErrorKind::Truncated) if fewer values than
/// `nrows × ncols` follow, [`IoErrorKind::TooLarge`](crate::IoErrorKind::TooLarge) if the header
/// claims more cells than the budget or the file can hold,
/// [`IoErrorKind::Raster`](crate::IoErrorKind::Raster) for a zero or non-finite cell size.
pub fn parse(
    bytes: &[u8],
    prj: Option<&str>,
    options: &ReadOptions,
) -> Result<Raster<f32>, IoError> {
    let (fields, pos, line_no) = read_header(bytes)?;
    let header = fields.resolve()?;
    let data = bytes.get(pos..).unwrap_or_default();
    // Each value takes at least one character and one separator (the last needs none).
    let cells = check_cells(
        header.ncols,
        header.nrows,
        options.max_cells,
        data.len() as u64 + 1,
        2,
        1,
    )?;
    let (w, h) = (
        usize::try_from(header.ncols).unwrap_or(usize::MAX),
        usize::try_from(header.nrows).unwrap_or(usize::MAX),
    );
    let (px, py) = (header.px, header.py);
    let rows_f = crate::util::f64_of(h);
    let origin_x = if header.x_center {
        header.x0 - px / 2.0
    } else {
        header.x0
    };
    let origin_y = if header.y_center {
        header.y0 - py / 2.0 + rows_f * py
    } else {
        header.y0 + rows_f * py
    };
    let values = read_values(data, line_no, cells, (w, h), header.nodata)?;
    let crs = match prj {
        Some(text) => crs_from_wkt(text),
        None => {
            let x1 = origin_x + crate::util::f64_of(w) * px;
            let geographic = px < 1.0
                && py < 1.0
                && origin_x >= -180.0
                && x1 <= 360.0
                && header.y0 >= -90.0
                && origin_y <= 90.0;
            Crs {
                epsg: None,
                wkt: None,
                geographic,
            }
        }
    };
    let raster = Raster::new(w, h, values)
        .and_then(|r| {
            r.with_geotransform(GeoTransform {
                origin_x,
                origin_y,
                pixel_x: px,
                pixel_y: -py,
            })
        })
        .map_err(IoError::raster)?;
    let mut raster = raster.with_crs(crs);
    raster.nodata = header.nodata;
    Ok(raster)
}

/// The header fields as read, any of them possibly missing.
#[derive(Default)]
struct HeaderFields {
    ncols: Option<u64>,
    nrows: Option<u64>,
    /// Coordinate, and whether it is a cell centre (`xllcenter`) rather than a corner.
    xll: Option<(f64, bool)>,
    yll: Option<(f64, bool)>,
    cellsize: Option<f64>,
    dx: Option<f64>,
    dy: Option<f64>,
    nodata: Option<f64>,
}

/// A complete header.
struct Header {
    ncols: u64,
    nrows: u64,
    x0: f64,
    x_center: bool,
    y0: f64,
    y_center: bool,
    px: f64,
    py: f64,
    nodata: Option<f64>,
}

/// Reads the header lines (those whose first word is a key); returns the fields, the byte offset
/// of the data and its line number.
fn read_header(bytes: &[u8]) -> Result<(HeaderFields, usize, usize), IoError> {
    let mut fields = HeaderFields::default();
    let mut pos = 0usize;
    let mut line_no = 1usize;
    loop {
        let rest = bytes.get(pos..).unwrap_or_default();
        let end = rest
            .iter()
            .position(|&b| b == b'\n')
            .map_or(rest.len(), |p| p + 1);
        let line = String::from_utf8_lossy(&rest[..end]);
        let mut words = line.split_whitespace();
        let Some(key) = words.next() else {
            if end == 0 {
                break;
            }
            pos += end;
            line_no += 1;
            continue;
        };
        let key_lc = key.to_ascii_lowercase();
        if !key_lc.starts_with(|c: char| c.is_ascii_alphabetic())
            || key_lc == "nan"
            || key_lc.starts_with("inf")
        {
            break; // first data line
        }
        fields.set(key, &key_lc, words.next().unwrap_or(""), line_no)?;
        pos += end;
        line_no += 1;
    }
    Ok((fields, pos, line_no))
}

impl HeaderFields {
    /// Sets the field `key` (lower-cased: `key_lc`) from its text `value` on line `line_no`.
    fn set(&mut self, key: &str, key_lc: &str, value: &str, line_no: usize) -> Result<(), IoError> {
        let at = || format!("line {line_no}, header field {key_lc}");
        let float = || -> Result<f64, IoError> {
            value
                .parse::<f64>()
                .map_err(|_| IoError::malformed(at(), "a number", value))
        };
        let int = || -> Result<u64, IoError> {
            value
                .parse::<u64>()
                .map_err(|_| IoError::malformed(at(), "a positive integer", value))
        };
        match key_lc {
            "ncols" => self.ncols = Some(int()?),
            "nrows" => self.nrows = Some(int()?),
            "xllcorner" => self.xll = Some((float()?, false)),
            "xllcenter" => self.xll = Some((float()?, true)),
            "yllcorner" => self.yll = Some((float()?, false)),
            "yllcenter" => self.yll = Some((float()?, true)),
            "cellsize" => self.cellsize = Some(float()?),
            "dx" => self.dx = Some(float()?),
            "dy" => self.dy = Some(float()?),
            "nodata_value" => self.nodata = Some(float()?),
            _ => return Err(IoError::malformed(
                format!("line {line_no}"),
                "a header key (ncols, nrows, xllcorner, yllcorner, cellsize, nodata_value) or data",
                key,
            )),
        }
        Ok(())
    }

    /// The complete header, or an error naming the first missing or invalid field.
    fn resolve(self) -> Result<Header, IoError> {
        let missing = |f: &str| {
            IoError::malformed(
                format!("header field {f}"),
                "the field to be present",
                "none",
            )
        };
        let ncols = self.ncols.ok_or_else(|| missing("ncols"))?;
        let nrows = self.nrows.ok_or_else(|| missing("nrows"))?;
        let (x0, x_center) = self.xll.ok_or_else(|| missing("xllcorner"))?;
        let (y0, y_center) = self.yll.ok_or_else(|| missing("yllcorner"))?;
        let (px, py) = match (self.cellsize, self.dx, self.dy) {
            (Some(c), _, _) => (c, c),
            (None, Some(x), Some(y)) => (x, y),
            (None, Some(x), None) => (x, x),
            _ => return Err(missing("cellsize")),
        };
        for (field, v) in [("cellsize", px), ("dy", py)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(IoError::malformed(
                    format!("header field {field}"),
                    "a positive cell size",
                    v.to_string(),
                ));
            }
        }
        Ok(Header {
            ncols,
            nrows,
            x0,
            x_center,
            y0,
            y_center,
            px,
            py,
            nodata: self.nodata,
        })
    }
}

/// Reads exactly `cells` values of a `w × h` grid from `data`, which starts on line `line`.
/// Cells equal to `nodata` (in f64 or after rounding to f32), and non-finite values, read as NaN.
fn read_values(
    data: &[u8],
    mut line: usize,
    cells: usize,
    (w, h): (usize, usize),
    nodata: Option<f64>,
) -> Result<Vec<f32>, IoError> {
    let mut values = Vec::with_capacity(cells);
    #[allow(clippy::cast_possible_truncation)]
    let nodata32 = nodata.map(|v| v as f32);
    let mut i = 0usize;
    while i < data.len() {
        let b = data[i];
        if b.is_ascii_whitespace() {
            if b == b'\n' {
                line += 1;
            }
            i += 1;
            continue;
        }
        let start = i;
        while i < data.len() && !data[i].is_ascii_whitespace() {
            i += 1;
        }
        let token = &data[start..i];
        if values.len() == cells {
            return Err(IoError::malformed(
                format!("line {line}"),
                format!("only {cells} values ({w} x {h})"),
                format!("more: {}", String::from_utf8_lossy(token)),
            ));
        }
        let v: f64 = std::str::from_utf8(token)
            .ok()
            .and_then(|s| s.parse().ok())
            .ok_or_else(|| {
                IoError::malformed(
                    format!("line {line}, value {}", values.len() + 1),
                    "a number",
                    String::from_utf8_lossy(token),
                )
            })?;
        #[allow(clippy::cast_possible_truncation)]
        let v32 = v as f32;
        let is_nodata = nodata.is_some_and(|nd| v == nd) || nodata32.is_some_and(|nd| v32 == nd);
        values.push(if is_nodata {
            f32::NAN
        } else {
            finite_or_nan(v32)
        });
    }
    if values.len() < cells {
        return Err(IoError::bytes(crate::IoErrorKind::Truncated {
            at: format!("data section ({w} x {h} values)"),
            expected: cells as u64,
            actual: values.len() as u64,
            unit: "values",
        }));
    }
    Ok(values)
}

/// Reads an `.asc` file and the `.prj` beside it (same stem), if any.
///
/// # Errors
/// [`IoErrorKind::Io`](crate::IoErrorKind::Io) if a file cannot be read; else as [`parse`], naming
/// `path`.
pub fn read(path: &Path, options: &ReadOptions) -> Result<Raster<f32>, IoError> {
    let bytes = read_file_within(path, options.max_cells, 64, "ESRI ASCII")?;
    let prj_path = ["prj", "PRJ"]
        .iter()
        .map(|ext| path.with_extension(ext))
        .find(|p| p.is_file());
    let prj = match prj_path {
        Some(p) => Some(String::from_utf8_lossy(&read_file(&p)?).into_owned()),
        None => None,
    };
    parse(&bytes, prj.as_deref(), options).map_err(|e| e.with_path(path))
}

/// The CRS described by a WKT string (WKT1 or WKT2).
///
/// Geographic if the outermost node is `GEOGCS`, `GEOGCRS` or `GEODCRS`; the EPSG code is an
/// `AUTHORITY["EPSG","code"]` or `ID["EPSG",code]` directly inside the outermost node (not one of
/// a nested datum or unit). Text that is not WKT is kept as `wkt` with no code.
///
/// ```
/// let crs = lstar_io::asc::crs_from_wkt(r#"GEOGCS["WGS 84",DATUM["WGS_1984",SPHEROID["WGS 84",6378137,298.257223563,AUTHORITY["EPSG","7030"]],AUTHORITY["EPSG","6326"]],AUTHORITY["EPSG","4326"]]"#);
/// assert_eq!(crs.epsg, Some(4326));
/// assert!(crs.geographic);
/// ```
#[must_use]
pub fn crs_from_wkt(wkt: &str) -> Crs {
    let text = wkt.trim().trim_start_matches('\u{feff}');
    let head: String = text
        .chars()
        .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
        .collect::<String>()
        .to_ascii_uppercase();
    let geographic = matches!(
        head.as_str(),
        "GEOGCS" | "GEOGCRS" | "GEODCRS" | "GEOGRAPHICCRS"
    );
    Crs {
        epsg: top_level_epsg(text),
        wkt: (!text.is_empty()).then(|| text.to_owned()),
        geographic,
    }
}

/// The EPSG code in an `AUTHORITY`/`ID` node at depth 1 of a WKT string.
fn top_level_epsg(text: &str) -> Option<u32> {
    let bytes = text.as_bytes();
    let mut depth = 0usize;
    let mut in_string = false;
    let mut found = None;
    let mut i = 0usize;
    while i < bytes.len() {
        let b = bytes[i];
        if in_string {
            if b == b'"' {
                in_string = false;
            }
        } else {
            match b {
                b'"' => in_string = true,
                b'[' | b'(' => depth += 1,
                b']' | b')' => depth = depth.saturating_sub(1),
                _ if depth == 1 && b.is_ascii_alphabetic() => {
                    let word_end = bytes[i..]
                        .iter()
                        .position(|c| !c.is_ascii_alphabetic())
                        .map_or(bytes.len(), |p| i + p);
                    let word = text[i..word_end].to_ascii_uppercase();
                    if (word == "AUTHORITY" || word == "ID") && word_end < bytes.len() {
                        let inner = &text[word_end..];
                        if let Some(code) = parse_authority(inner) {
                            found = Some(code);
                        }
                    }
                    i = word_end;
                    continue;
                }
                _ => {}
            }
        }
        i += 1;
    }
    found
}

/// From `["EPSG","4326"]` or `["EPSG",4326]`.
fn parse_authority(inner: &str) -> Option<u32> {
    let inner = inner.trim_start().strip_prefix(['[', '('])?;
    let close = inner.find([']', ')'])?;
    let mut parts = inner[..close].split(',');
    let name = parts.next()?.trim().trim_matches('"');
    if !name.eq_ignore_ascii_case("EPSG") {
        return None;
    }
    parts.next()?.trim().trim_matches('"').parse().ok()
}
