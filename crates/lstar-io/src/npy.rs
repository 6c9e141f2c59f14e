//! NumPy `.npy` arrays (format versions 1–3): 2-D, C order, little- or big-endian
//! `f4`, `f8`, `i1`, `u1`, `i2`, `u2`, `i4`, `u4`.
//!
//! Row 0 is the first (north) row. Non-finite values read as NaN. There is no georeferencing:
//! the cell size is [`ReadOptions::cell_size`] (default 1), origin (0, 0), and heights are
//! multiplied by [`ReadOptions::vertical_scale`]. Fortran-order arrays are refused (save with
//! `np.save(f, np.ascontiguousarray(a))`).

use std::path::Path;

use lstar_terrain::{GeoTransform, Raster};

use crate::error::check_cells;
use crate::util::{finite_or_nan, read_file_within};
use crate::{IoError, ReadOptions};

/// The dtype of an array.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Dtype {
    F4,
    F8,
    I1,
    U1,
    I2,
    U2,
    I4,
    U4,
}

impl Dtype {
    fn size(self) -> usize {
        match self {
            Self::I1 | Self::U1 => 1,
            Self::I2 | Self::U2 => 2,
            Self::F4 | Self::I4 | Self::U4 => 4,
            Self::F8 => 8,
        }
    }
}

/// Finds `'key':` in a Python dict literal and returns the text after it.
fn after_key<'a>(header: &'a str, key: &str) -> Option<&'a str> {
    for quote in ['\'', '"'] {
        let pat = format!("{quote}{key}{quote}");
        if let Some(p) = header.find(&pat) {
            let rest = header[p + pat.len()..].trim_start();
            return rest.strip_prefix(':').map(str::trim_start);
        }
    }
    None
}

/// Parses the bytes of an `.npy` file.
///
/// # Errors
/// [`IoErrorKind::Malformed`](crate::IoErrorKind::Malformed) naming the header field (magic,
/// version, `descr`, `shape`, …), [`IoErrorKind::Unsupported`](crate::IoErrorKind::Unsupported) for
/// Fortran order, a dtype outside the list above, or a shape that is not 2-D,
/// [`IoErrorKind::Truncated`](crate::IoErrorKind::Truncated) if the data is short,
/// [`IoErrorKind::TooLarge`](crate::IoErrorKind::TooLarge) beyond the budget,
/// [`IoErrorKind::Malformed`](crate::IoErrorKind::Malformed) for a vertical scale that is zero or
/// not finite (it would turn every cell into nodata or a flat plane).
pub fn parse(bytes: &[u8], options: &ReadOptions) -> Result<Raster<f32>, IoError> {
    let scale = options.vertical_scale;
    if !(scale.is_finite() && scale != 0.0) {
        return Err(IoError::malformed(
            "option vertical_scale",
            "a finite number other than 0",
            scale.to_string(),
        ));
    }
    let (header, data_start) = header(bytes)?;
    let (dtype, big_endian) = descr(&header)?;
    check_c_order(&header)?;
    let (rows, cols) = shape(&header)?;
    let data = bytes.get(data_start..).unwrap_or_default();
    let size = dtype.size() as u64;
    let cells = check_cells(cols, rows, options.max_cells, data.len() as u64, size, 1)?;
    let values = decode_values(data, cells, dtype, big_endian, scale);
    let w = usize::try_from(cols).unwrap_or(usize::MAX);
    let h = usize::try_from(rows).unwrap_or(usize::MAX);
    Raster::new(w, h, values)
        .and_then(|r| r.with_geotransform(GeoTransform::unit(options.cell_size_or_default())))
        .map_err(IoError::raster)
}

/// The cells of `raster` as a `.npy` file (version 1.0, little-endian `f4`, C order): the form
/// the Python tools read a DEM in. Nodata cells are written as NaN.
///
/// # Example
/// ```
/// use lstar_io::{npy, ReadOptions, Raster};
///
/// let dem = Raster::new(3, 2, vec![1.0f32, 2.0, 3.0, 4.0, f32::NAN, 6.0]).unwrap();
/// let back = npy::parse(&npy::to_npy(&dem), &ReadOptions::default()).unwrap();
/// assert_eq!((back.width(), back.height()), (3, 2));
/// assert_eq!(back.get(2, 1), Some(&6.0));
/// assert!(back.get(1, 1).unwrap().is_nan());
/// ```
#[must_use]
pub fn to_npy(raster: &Raster<f32>) -> Vec<u8> {
    let mut head = format!(
        "{{'descr': '<f4', 'fortran_order': False, 'shape': ({}, {}), }}",
        raster.height(),
        raster.width()
    );
    // Magic, version and length take 10 bytes; the header ends in a newline at a multiple of 64.
    while (10 + head.len() + 1) % 64 != 0 {
        head.push(' ');
    }
    head.push('\n');
    let mut bytes = Vec::with_capacity(10 + head.len() + 4 * raster.len());
    bytes.extend_from_slice(b"\x93NUMPY\x01\x00");
    // Two numbers of at most 20 digits: the header is under 200 bytes.
    #[allow(clippy::cast_possible_truncation)]
    let len = head.len() as u16;
    bytes.extend_from_slice(&len.to_le_bytes());
    bytes.extend_from_slice(head.as_bytes());
    for v in raster.data() {
        bytes.extend_from_slice(&v.to_le_bytes());
    }
    bytes
}

/// Checks the magic and version; returns the header text and where the data starts.
fn header(bytes: &[u8]) -> Result<(String, usize), IoError> {
    if bytes.get(..6) != Some(b"\x93NUMPY".as_slice()) {
        return Err(IoError::malformed(
            "magic (bytes 0-5)",
            "\\x93NUMPY",
            String::from_utf8_lossy(bytes.get(..6).unwrap_or(bytes)),
        ));
    }
    let major = *bytes
        .get(6)
        .ok_or_else(|| IoError::truncated("version", 8, bytes.len() as u64))?;
    let (header_len, header_start) = match major {
        1 => {
            let b = bytes
                .get(8..10)
                .ok_or_else(|| IoError::truncated("header length", 10, bytes.len() as u64))?;
            (usize::from(u16::from_le_bytes([b[0], b[1]])), 10usize)
        }
        2 | 3 => {
            let b = bytes
                .get(8..12)
                .ok_or_else(|| IoError::truncated("header length", 12, bytes.len() as u64))?;
            let len = u32::from_le_bytes([b[0], b[1], b[2], b[3]]);
            (usize::try_from(len).unwrap_or(usize::MAX), 12usize)
        }
        v => {
            return Err(IoError::malformed(
                "version (byte 6)",
                "major version 1, 2 or 3",
                v.to_string(),
            ))
        }
    };
    let data_start = header_start.saturating_add(header_len);
    let header_bytes = bytes
        .get(header_start..data_start)
        .ok_or_else(|| IoError::truncated("header", data_start as u64, bytes.len() as u64))?;
    Ok((
        String::from_utf8_lossy(header_bytes).into_owned(),
        data_start,
    ))
}

/// The header's `descr`: the dtype and whether it is big-endian.
fn descr(header: &str) -> Result<(Dtype, bool), IoError> {
    let descr_text = after_key(header, "descr")
        .ok_or_else(|| IoError::malformed("header field descr", "a 'descr' entry", header))?;
    let quote = descr_text
        .chars()
        .next()
        .filter(|c| *c == '\'' || *c == '"')
        .ok_or_else(|| {
            IoError::malformed(
                "header field descr",
                "a quoted dtype string like '<f4'",
                descr_text,
            )
        })?;
    let descr = descr_text[1..]
        .split(quote)
        .next()
        .ok_or_else(|| IoError::malformed("header field descr", "a closing quote", descr_text))?;
    let (endian, code) = match descr.as_bytes().first() {
        Some(b'<' | b'>' | b'|' | b'=') => (descr.as_bytes()[0], &descr[1..]),
        _ => (b'=', descr),
    };
    let dtype = match code {
        "f4" => Dtype::F4,
        "f8" => Dtype::F8,
        "i1" | "b" => Dtype::I1,
        "u1" | "B" => Dtype::U1,
        "i2" => Dtype::I2,
        "u2" => Dtype::U2,
        "i4" => Dtype::I4,
        "u4" => Dtype::U4,
        _ => {
            return Err(IoError::unsupported(
                format!("dtype {descr:?}"),
                "convert the array to float32, float64, int8/16/32 or uint8/16/32",
            ))
        }
    };
    Ok((dtype, endian == b'>'))
}

/// Refuses a Fortran-order array (or a header whose `fortran_order` is not a boolean).
fn check_c_order(header: &str) -> Result<(), IoError> {
    let fortran = after_key(header, "fortran_order").ok_or_else(|| {
        IoError::malformed(
            "header field fortran_order",
            "a 'fortran_order' entry",
            header,
        )
    })?;
    if fortran.starts_with("True") {
        return Err(IoError::unsupported(
            "Fortran-order array",
            "save a C-order copy: np.save(path, np.ascontiguousarray(a))",
        ));
    } else if !fortran.starts_with("False") {
        return Err(IoError::malformed(
            "header field fortran_order",
            "True or False",
            fortran,
        ));
    }
    Ok(())
}

/// The header's `shape`, which must be 2-D: `(rows, cols)`.
fn shape(header: &str) -> Result<(u64, u64), IoError> {
    let shape_text = after_key(header, "shape")
        .ok_or_else(|| IoError::malformed("header field shape", "a 'shape' entry", header))?;
    let inner = shape_text
        .strip_prefix('(')
        .and_then(|s| s.split(')').next())
        .ok_or_else(|| {
            IoError::malformed(
                "header field shape",
                "a tuple like (rows, cols)",
                shape_text,
            )
        })?;
    let dims: Vec<u64> = inner
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| s.trim_end_matches('L').parse::<u64>())
        .collect::<Result<_, _>>()
        .map_err(|_| IoError::malformed("header field shape", "non-negative integers", inner))?;
    let [rows, cols] = dims[..] else {
        return Err(IoError::unsupported(
            format!("{}-D array (shape ({inner}))", dims.len()),
            "pass a 2-D array of shape (rows, cols)",
        ));
    };
    Ok((rows, cols))
}

/// The first `cells` values of `data` as heights times `scale` (non-finite ones as NaN).
fn decode_values(
    data: &[u8],
    cells: usize,
    dtype: Dtype,
    big_endian: bool,
    scale: f64,
) -> Vec<f32> {
    let unscaled = scale == 1.0;
    #[allow(clippy::cast_possible_truncation)]
    let convert = move |v: f64| -> f32 {
        if unscaled {
            finite_or_nan(v as f32)
        } else {
            finite_or_nan((v * scale) as f32)
        }
    };
    // One monomorphic loop per dtype (the endianness test is the only branch per value).
    macro_rules! decode {
        ($t:ty) => {
            decode(data, cells, convert, |b| {
                f64::from(if big_endian {
                    <$t>::from_be_bytes(b)
                } else {
                    <$t>::from_le_bytes(b)
                })
            })
        };
    }
    match dtype {
        Dtype::F4 => decode!(f32),
        Dtype::F8 => decode!(f64),
        Dtype::I1 => decode!(i8),
        Dtype::U1 => decode!(u8),
        Dtype::I2 => decode!(i16),
        Dtype::U2 => decode!(u16),
        Dtype::I4 => decode!(i32),
        Dtype::U4 => decode!(u32),
    }
}

/// `convert(read(chunk))` for the first `cells` chunks of `N` bytes.
fn decode<const N: usize>(
    data: &[u8],
    cells: usize,
    convert: impl Fn(f64) -> f32,
    read: impl Fn([u8; N]) -> f64,
) -> Vec<f32> {
    data.chunks_exact(N)
        .take(cells)
        .map(|c| {
            let mut b = [0u8; N];
            b.copy_from_slice(c);
            convert(read(b))
        })
        .collect()
}

/// Reads an `.npy` file.
///
/// # Errors
/// [`IoErrorKind::Io`](crate::IoErrorKind::Io), or as [`parse`] naming `path`.
pub fn read(path: &Path, options: &ReadOptions) -> Result<Raster<f32>, IoError> {
    let bytes = read_file_within(path, options.max_cells, 8, ".npy")?;
    parse(&bytes, options).map_err(|e| e.with_path(path))
}

#[cfg(test)]
mod tests {
    use super::parse;
    use crate::ReadOptions;

    /// A 1 × 2 `<f4` array holding 1.0 and 2.0.
    fn tiny() -> Vec<u8> {
        let mut header = b"{'descr': '<f4', 'fortran_order': False, 'shape': (1, 2), }".to_vec();
        while (10 + header.len() + 1) % 64 != 0 {
            header.push(b' ');
        }
        header.push(b'\n');
        let mut bytes = b"\x93NUMPY\x01\x00".to_vec();
        bytes.extend(u16::try_from(header.len()).unwrap().to_le_bytes());
        bytes.extend(header);
        for v in [1.0f32, 2.0] {
            bytes.extend(v.to_le_bytes());
        }
        bytes
    }

    #[test]
    fn a_zero_or_non_finite_vertical_scale_is_refused() {
        for scale in [0.0, -0.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let options = ReadOptions {
                vertical_scale: scale,
                ..ReadOptions::default()
            };
            let err = parse(&tiny(), &options).unwrap_err().to_string();
            assert!(err.contains("vertical_scale"), "{scale}: {err}");
        }
        let options = ReadOptions {
            vertical_scale: -2.0,
            ..ReadOptions::default()
        };
        let raster = parse(&tiny(), &options).unwrap();
        assert_eq!(raster.data(), &[-2.0, -4.0]);
    }
}
