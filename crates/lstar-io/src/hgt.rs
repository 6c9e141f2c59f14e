//! SRTM `.hgt` tiles: raw big-endian `i16`, square, 1201² (3″) or 3601² (1″), judged by size.
//!
//! The file name gives the tile's south-west corner (`N44W072.hgt` → 44° N, 72° W). Cell centres
//! fall on whole multiples of the spacing, so the outer cells straddle the tile edges; as in
//! GDAL's SRTMHGT driver the geotransform origin is `(lon − ½·px, lat + 1 + ½·px)` with
//! `px = 1/(n − 1)` degrees. Voids (−32768) read as NaN; the CRS is WGS 84 (EPSG:4326).

use std::path::Path;

use lstar_terrain::{Crs, GeoTransform, Raster};

use crate::error::check_cells;
use crate::util::{f64_of, read_file_within};
use crate::{IoError, ReadOptions};

/// The void value of SRTM tiles.
pub const VOID: i16 = -32768;

/// The south-west corner `(lat, lon)` in whole degrees named by an SRTM file name such as
/// `N44W072.hgt` or `s03e017.SRTMGL1.hgt`.
///
/// ```
/// assert_eq!(lstar_io::hgt::corner_from_name("N44W072.hgt"), Some((44, -72)));
/// assert_eq!(lstar_io::hgt::corner_from_name("s03e017.SRTMGL1.hgt"), Some((-3, 17)));
/// assert_eq!(lstar_io::hgt::corner_from_name("tile.hgt"), None);
/// ```
#[must_use]
pub fn corner_from_name(name: &str) -> Option<(i32, i32)> {
    let b = name.as_bytes();
    if b.len() < 7 {
        return None;
    }
    let digits = |s: &[u8]| -> Option<i32> {
        s.iter().try_fold(0i32, |acc, &c| {
            c.is_ascii_digit().then(|| acc * 10 + i32::from(c - b'0'))
        })
    };
    let lat = digits(&b[1..3])?;
    let lon = digits(&b[4..7])?;
    let lat = match b[0].to_ascii_uppercase() {
        b'N' => lat,
        b'S' => -lat,
        _ => return None,
    };
    let lon = match b[3].to_ascii_uppercase() {
        b'E' => lon,
        b'W' => -lon,
        _ => return None,
    };
    (lat.abs() <= 90 && lon.abs() <= 180).then_some((lat, lon))
}

/// Parses the bytes of an `.hgt` tile whose south-west corner is `corner = (lat, lon)`.
///
/// # Errors
/// [`IoErrorKind::Malformed`](crate::IoErrorKind::Malformed) if the size is not 2·n² bytes for a
/// square tile with n ≥ 2 (1201 and 3601 are the SRTM sizes; other squares are accepted),
/// [`IoErrorKind::TooLarge`](crate::IoErrorKind::TooLarge) beyond the budget.
pub fn parse(
    bytes: &[u8],
    corner: (i32, i32),
    options: &ReadOptions,
) -> Result<Raster<f32>, IoError> {
    let len = bytes.len() as u64;
    #[allow(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        clippy::cast_precision_loss
    )]
    let n = ((len / 2) as f64).sqrt().round() as u64;
    if len % 2 != 0 || n < 2 || n.checked_mul(n).and_then(|c| c.checked_mul(2)) != Some(len) {
        return Err(IoError::malformed(
            "file size",
            "2·n² bytes of a square tile (2 884 802 for 1201² 3″, 25 934 402 for 3601² 1″)",
            format!("{len} bytes"),
        ));
    }
    let cells = check_cells(n, n, options.max_cells, len, 2, 1)?;
    let n = usize::try_from(n).unwrap_or(usize::MAX);
    let data: Vec<f32> = bytes
        .chunks_exact(2)
        .take(cells)
        .map(|c| {
            let v = i16::from_be_bytes([c[0], c[1]]);
            if v == VOID {
                f32::NAN
            } else {
                f32::from(v)
            }
        })
        .collect();
    let px = 1.0 / f64_of(n - 1);
    let gt = GeoTransform {
        origin_x: f64::from(corner.1) - px / 2.0,
        origin_y: f64::from(corner.0) + 1.0 + px / 2.0,
        pixel_x: px,
        pixel_y: -px,
    };
    let mut raster = Raster::new(n, n, data)
        .and_then(|r| r.with_geotransform(gt))
        .map_err(IoError::raster)?
        .with_crs(Crs::wgs84());
    raster.nodata = Some(f64::from(VOID));
    Ok(raster)
}

/// Reads an `.hgt` tile, taking its position from the file name.
///
/// # Errors
/// [`IoErrorKind::Malformed`](crate::IoErrorKind::Malformed) if the name does not start like
/// `N44W072`; else as [`parse`].
pub fn read(path: &Path, options: &ReadOptions) -> Result<Raster<f32>, IoError> {
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
    let corner = corner_from_name(name).ok_or_else(|| {
        IoError::malformed(
            "file name",
            "an SRTM tile name giving the south-west corner, like N44W072.hgt",
            name,
        )
        .with_path(path)
    })?;
    // Check the size before reading the whole file.
    let meta = std::fs::metadata(path).map_err(|e| IoError::io(path, e))?;
    if meta.len() / 2 > options.max_cells.saturating_mul(1) {
        #[allow(
            clippy::cast_possible_truncation,
            clippy::cast_sign_loss,
            clippy::cast_precision_loss
        )]
        let side = ((meta.len() / 2) as f64).sqrt() as u64;
        let limit = format!("the cell budget of {} cells", options.max_cells);
        return Err(IoError::new(
            path,
            crate::IoErrorKind::TooLarge {
                width: side,
                height: side,
                limit,
            },
        ));
    }
    let bytes = read_file_within(path, options.max_cells, 2, "SRTM .hgt")?;
    parse(&bytes, corner, options).map_err(|e| e.with_path(path))
}
