//! PNG grayscale heightmaps: 8- or 16-bit gray (1/2/4-bit gray is expanded to 8), optionally with
//! alpha (alpha 0 reads as nodata).
//!
//! PNG carries no georeferencing: height = stored value × [`ReadOptions::vertical_scale`], square
//! cells of [`ReadOptions::cell_size`] (default 1), origin (0, 0), row 0 at the top.

use std::path::Path;

use lstar_terrain::{GeoTransform, Raster};
use png::{BitDepth, ColorType, Transformations};

use crate::error::check_cells;
use crate::util::{finite_or_nan, read_file_within};
use crate::{IoError, ReadOptions};

fn png_err(e: &impl std::fmt::Display) -> IoError {
    IoError::png(e)
}

/// Parses the bytes of a PNG heightmap.
///
/// # Errors
/// [`IoErrorKind::Png`](crate::IoErrorKind::Png) from the decoder,
/// [`IoErrorKind::Unsupported`](crate::IoErrorKind::Unsupported) for colour images,
/// [`IoErrorKind::TooLarge`](crate::IoErrorKind::TooLarge) if the header claims more cells than the
/// budget or than the file can hold at deflate's best ratio,
/// [`IoErrorKind::Malformed`](crate::IoErrorKind::Malformed) for a bad vertical scale.
pub fn parse(bytes: &[u8], options: &ReadOptions) -> Result<Raster<f32>, IoError> {
    if !options.vertical_scale.is_finite() {
        return Err(IoError::malformed(
            "option vertical_scale",
            "a finite number",
            options.vertical_scale.to_string(),
        ));
    }
    let mut decoder = png::Decoder::new(Cursor::new(bytes));
    decoder.set_transformations(Transformations::EXPAND);
    let info = decoder.read_header_info().map_err(|e| png_err(&e))?;
    let (w, h) = (info.width, info.height);
    let color = info.color_type;
    let depth = info.bit_depth;
    let bpp: u64 = if depth == BitDepth::Sixteen { 2 } else { 1 };
    // Deflate expands at most ~1032:1.
    check_cells(
        u64::from(w),
        u64::from(h),
        options.max_cells,
        bytes.len() as u64,
        bpp,
        1032,
    )?;
    if !matches!(color, ColorType::Grayscale | ColorType::GrayscaleAlpha) {
        return Err(IoError::unsupported(
            format!("{color:?} PNG"),
            "save the heightmap as 8- or 16-bit grayscale",
        ));
    }
    let limits = png::Limits {
        bytes: usize::try_from(
            u64::from(w)
                .saturating_mul(u64::from(h))
                .saturating_mul(bpp * 2)
                .saturating_add(1 << 16),
        )
        .unwrap_or(usize::MAX),
    };
    let mut decoder = png::Decoder::new_with_limits(Cursor::new(bytes), limits);
    decoder.set_transformations(Transformations::EXPAND);
    let mut reader = decoder.read_info().map_err(|e| png_err(&e))?;
    let size = reader
        .output_buffer_size()
        .ok_or_else(|| IoError::unsupported("PNG frame size", "an image that fits in memory"))?;
    let mut buf = vec![0u8; size];
    let frame = reader.next_frame(&mut buf).map_err(|e| png_err(&e))?;
    let (out_color, out_depth) = reader.output_color_type();
    let channels = match out_color {
        ColorType::Grayscale => 1usize,
        ColorType::GrayscaleAlpha => 2,
        other => {
            return Err(IoError::unsupported(
                format!("{other:?} PNG"),
                "use grayscale",
            ));
        }
    };
    let sample = if out_depth == BitDepth::Sixteen {
        2usize
    } else {
        1
    };
    let (wu, hu) = (w as usize, h as usize);
    let data = heights(
        &buf,
        (wu, hu),
        frame.line_size,
        (channels, sample),
        options.vertical_scale,
    )?;
    Raster::new(wu, hu, data)
        .and_then(|r| r.with_geotransform(GeoTransform::unit(options.cell_size_or_default())))
        .map_err(IoError::raster)
}

/// Heights from decoded rows of `line` bytes holding `(channels, sample bytes)` pixels; a zero
/// alpha is nodata.
fn heights(
    buf: &[u8],
    (wu, hu): (usize, usize),
    line: usize,
    (channels, sample): (usize, usize),
    scale: f64,
) -> Result<Vec<f32>, IoError> {
    let mut data = Vec::with_capacity(wu * hu);
    for row in 0..hu {
        let start = row * line;
        let row_bytes = buf
            .get(start..start + wu * channels * sample)
            .ok_or_else(|| {
                IoError::truncated(
                    format!("row {row}"),
                    (start + line) as u64,
                    buf.len() as u64,
                )
            })?;
        for px in row_bytes.chunks_exact(channels * sample) {
            let (v, a) = if sample == 2 {
                let v = u16::from_be_bytes([px[0], px[1]]);
                let a = if channels == 2 {
                    u16::from_be_bytes([px[2], px[3]])
                } else {
                    1
                };
                (f64::from(v), a)
            } else {
                (
                    f64::from(px[0]),
                    if channels == 2 { u16::from(px[1]) } else { 1 },
                )
            };
            #[allow(clippy::cast_possible_truncation)]
            data.push(if a == 0 {
                f32::NAN
            } else {
                finite_or_nan((v * scale) as f32)
            });
        }
    }
    Ok(data)
}

use std::io::Cursor;

/// Reads a PNG heightmap.
///
/// # Errors
/// [`IoErrorKind::Io`](crate::IoErrorKind::Io), or as [`parse`] naming `path`.
pub fn read(path: &Path, options: &ReadOptions) -> Result<Raster<f32>, IoError> {
    let bytes = read_file_within(path, options.max_cells, 8, "PNG")?;
    parse(&bytes, options).map_err(|e| e.with_path(path))
}
