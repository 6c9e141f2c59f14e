//! GeoTIFF via the `tiff` crate.
//!
//! Supported: one band of `int8/16/32`, `uint8/16/32`, `float32`, `float64`; strips or tiles;
//! no compression, LZW, deflate (both codes 8 and 32946) or PackBits; horizontal (2) and
//! floating-point (3) predictors; classic TIFF and BigTIFF, either byte order. LZW chunks are
//! decompressed by lstar-io itself (`src/tiff_lzw.rs` says why), and uncompressed `float32`
//! chunks are converted from the file's bytes (`src/tiff_raw.rs`); every other codec goes
//! through the crate.
//!
//! Georeferencing, as GDAL reads it:
//! - `ModelPixelScale` (33550) + one `ModelTiepoint` (33922), or `ModelTransformation` (34264;
//!   a rotated one is refused);
//! - `GTRasterTypeGeoKey` (1025) = PixelIsPoint shifts the origin by half a pixel up-left, as GDAL
//!   does by default (`GTIFF_POINT_GEO_IGNORE=FALSE`);
//! - the EPSG code from `ProjectedCSTypeGeoKey` (3072) or else `GeographicTypeGeoKey` (2048);
//!   geographic when `GTModelTypeGeoKey` (1024) is 2 (or, without it, when only 2048 is given);
//! - nodata from the `GDAL_NODATA` ASCII tag (42113). Cells equal to it (compared in the band's
//!   type, as GDAL does), and non-finite values, read as NaN.
//!
//! Without georeferencing tags the raster gets 1-unit cells ([`ReadOptions::cell_size`]).

use std::io::Cursor;
use std::path::Path;

use lstar_terrain::{Crs, GeoTransform, Raster};
use tiff::decoder::{Decoder, DecodingResult, Limits};
use tiff::tags::Tag;

use crate::error::check_cells;
use crate::util::{finite_or_nan, read_file_within};
use crate::{IoError, ReadOptions};

pub(crate) fn tiff_err(source: tiff::TiffError) -> IoError {
    IoError::tiff(source)
}

/// Georeferencing read from the GeoTIFF tags.
#[derive(Clone, Debug, Default, PartialEq)]
struct GeoInfo {
    geotransform: Option<GeoTransform>,
    crs: Crs,
}

fn tag_name(code: u16) -> &'static str {
    match code {
        33550 => "ModelPixelScale",
        33922 => "ModelTiepoint",
        34264 => "ModelTransformation",
        34735 => "GeoKeyDirectory",
        42113 => "GDAL_NODATA",
        _ => "tag",
    }
}

fn f64_tag<R: std::io::Read + std::io::Seek>(
    dec: &mut Decoder<R>,
    code: u16,
) -> Result<Option<Vec<f64>>, IoError> {
    match dec
        .find_tag(Tag::from_u16_exhaustive(code))
        .map_err(tiff_err)?
    {
        None => Ok(None),
        Some(v) => v.into_f64_vec().map(Some).map_err(|_| {
            IoError::malformed(
                format!("tag {code} ({})", tag_name(code)),
                "DOUBLE values",
                "another type",
            )
        }),
    }
}

/// GeoKeys as (id, value) pairs for the keys stored inline (location 0).
fn geo_keys(dir: &[u16]) -> Result<Vec<(u16, u16)>, IoError> {
    let at = "tag 34735 (GeoKeyDirectory)";
    let header = dir.get(..4).ok_or_else(|| {
        IoError::malformed(at, "a 4-short header", format!("{} shorts", dir.len()))
    })?;
    let n = usize::from(header[3]);
    let body = dir.get(4..).unwrap_or_default();
    if body.len() / 4 < n {
        return Err(IoError::malformed(
            at,
            format!("{n} keys of 4 shorts each"),
            format!("{} shorts", body.len()),
        ));
    }
    Ok(body
        .chunks_exact(4)
        .take(n)
        .filter(|k| k[1] == 0)
        .map(|k| (k[0], k[3]))
        .collect())
}

fn read_geo<R: std::io::Read + std::io::Seek>(dec: &mut Decoder<R>) -> Result<GeoInfo, IoError> {
    let keys = match dec.find_tag(Tag::GeoKeyDirectoryTag).map_err(tiff_err)? {
        Some(v) => geo_keys(&v.into_u16_vec().map_err(|_| {
            IoError::malformed(
                "tag 34735 (GeoKeyDirectory)",
                "SHORT values",
                "another type",
            )
        })?)?,
        None => Vec::new(),
    };
    let key = |id: u16| keys.iter().find(|k| k.0 == id).map(|k| k.1);
    let mut gdal = model_transform(dec)?;
    // GTRasterTypeGeoKey (1025) = PixelIsPoint: the tie point is a cell centre.
    if let (Some(g), Some(2)) = (gdal.as_mut(), key(1025)) {
        g[0] -= g[1] * 0.5 + g[2] * 0.5;
        g[3] -= g[4] * 0.5 + g[5] * 0.5;
    }
    let geotransform = match gdal {
        Some(g) => Some(GeoTransform::from_gdal(g).map_err(IoError::raster)?),
        None => None,
    };
    Ok(GeoInfo {
        geotransform,
        crs: crs_of(key),
    })
}

/// The CRS the GeoKeys name: the EPSG code of ProjectedCSTypeGeoKey (3072) or else
/// GeographicTypeGeoKey (2048), geographic when GTModelTypeGeoKey (1024) is 2 (or, without it,
/// when only 2048 is given).
fn crs_of(key: impl Fn(u16) -> Option<u16>) -> Crs {
    let projected = key(3072).filter(|&c| c != 0 && c != 32767);
    let geographic_code = key(2048).filter(|&c| c != 0 && c != 32767);
    let geographic = match key(1024) {
        Some(2) => true,
        Some(_) => false,
        None => key(3072).is_none() && key(2048).is_some(),
    };
    let epsg = if geographic {
        geographic_code.or(projected)
    } else {
        projected
    };
    Crs {
        epsg: epsg.map(u32::from),
        wkt: None,
        geographic,
    }
}

/// GDAL's six coefficients from ModelTransformation, or ModelPixelScale + one ModelTiepoint.
fn model_transform<R: std::io::Read + std::io::Seek>(
    dec: &mut Decoder<R>,
) -> Result<Option<[f64; 6]>, IoError> {
    if let Some(m) = f64_tag(dec, 34264)? {
        if m.len() < 16 {
            return Err(IoError::malformed(
                "tag 34264 (ModelTransformation)",
                "16 doubles",
                format!("{} values", m.len()),
            ));
        }
        return Ok(Some([m[3], m[0], m[1], m[7], m[4], m[5]]));
    }
    let (Some(s), Some(t)) = (f64_tag(dec, 33550)?, f64_tag(dec, 33922)?) else {
        return Ok(None);
    };
    if s.len() < 2 {
        return Err(IoError::malformed(
            "tag 33550 (ModelPixelScale)",
            "3 doubles (sx, sy, sz)",
            format!("{} values", s.len()),
        ));
    }
    if t.len() < 6 {
        return Err(IoError::malformed(
            "tag 33922 (ModelTiepoint)",
            "6 doubles (i, j, k, x, y, z)",
            format!("{} values", t.len()),
        ));
    }
    if t.len() > 6 {
        return Err(IoError::unsupported(
            "georeferencing by several tie points (GCPs)",
            "warp the raster to a north-up grid first (gdalwarp)",
        ));
    }
    Ok(Some([
        t[3] - t[0] * s[0],
        s[0],
        0.0,
        t[4] + t[1] * s[1],
        0.0,
        -s[1],
    ]))
}

/// Appends the converted samples of one decoded chunk row range into `out`.
pub(crate) struct Placer<'a> {
    out: &'a mut [f32],
    width: usize,
    nodata: Option<f64>,
}

impl Placer<'_> {
    /// Copies a `dw × dh` chunk at (`x0`, `y0`).
    #[allow(clippy::cast_possible_truncation, clippy::cast_precision_loss)]
    pub(crate) fn place(
        &mut self,
        chunk: &DecodingResult,
        x0: usize,
        y0: usize,
        dw: usize,
        dh: usize,
    ) -> Result<(), IoError> {
        let nd = self.nodata;
        let nd32 = nd.map(|v| v as f32);
        macro_rules! copy {
            ($v:expr, $conv:expr) => {{
                let v = $v;
                if v.len() < dw * dh {
                    return Err(IoError::malformed(
                        format!("chunk at ({x0}, {y0})"),
                        format!("{} samples", dw * dh),
                        format!("{}", v.len()),
                    ));
                }
                for r in 0..dh {
                    let start = (y0 + r) * self.width + x0;
                    let dst = self.out.get_mut(start..start + dw).ok_or_else(|| {
                        IoError::malformed(
                            "chunk layout",
                            "chunks inside the image",
                            format!("row {}", y0 + r),
                        )
                    })?;
                    let src = &v[r * dw..(r + 1) * dw];
                    for (d, s) in dst.iter_mut().zip(src) {
                        *d = $conv(*s);
                    }
                }
            }};
        }
        let int = |x: f64| -> f32 {
            if nd == Some(x) {
                f32::NAN
            } else {
                x as f32
            }
        };
        match chunk {
            DecodingResult::U8(v) => copy!(v, |s: u8| int(f64::from(s))),
            DecodingResult::I8(v) => copy!(v, |s: i8| int(f64::from(s))),
            DecodingResult::U16(v) => copy!(v, |s: u16| int(f64::from(s))),
            DecodingResult::I16(v) => copy!(v, |s: i16| int(f64::from(s))),
            DecodingResult::U32(v) => copy!(v, |s: u32| int(f64::from(s))),
            DecodingResult::I32(v) => copy!(v, |s: i32| int(f64::from(s))),
            DecodingResult::U64(v) => copy!(v, |s: u64| int(s as f64)),
            DecodingResult::I64(v) => copy!(v, |s: i64| int(s as f64)),
            DecodingResult::F32(v) => copy!(v, |s: f32| if nd32 == Some(s) {
                f32::NAN
            } else {
                finite_or_nan(s)
            }),
            DecodingResult::F64(v) => copy!(v, |s: f64| if nd == Some(s) {
                f32::NAN
            } else {
                finite_or_nan(s as f32)
            }),
            // `layout` admits no 16-bit float.
            DecodingResult::F16(_) => {
                return Err(IoError::unsupported(
                    "sample type",
                    "convert to Int16, UInt16, Int32 or Float32: gdal_translate -ot Float32",
                ))
            }
        }
        Ok(())
    }
}

impl Placer<'_> {
    /// Converts the stored `float32` samples of chunk `c` (`data` holds at least its rows
    /// inside the image), as [`Placer::place`] converts decoded ones.
    pub(crate) fn place_f32_bytes(
        &mut self,
        data: &[u8],
        big: bool,
        c: crate::tiff_raw::Chunk,
    ) -> Result<(), IoError> {
        #[allow(clippy::cast_possible_truncation)] // GDAL compares in the band's type
        let nd32 = self.nodata.map(|v| v as f32);
        for r in 0..c.dh {
            let start = (c.y0 + r) * self.width + c.x0;
            let dst = self.out.get_mut(start..start + c.dw).ok_or_else(|| {
                IoError::malformed(
                    "chunk layout",
                    "chunks inside the image",
                    format!("row {}", c.y0 + r),
                )
            })?;
            let from = r * c.row_len * 4;
            let src = &data[from..from + c.dw * 4];
            // NaN equals nothing: without nodata, only non-finite values become NaN.
            let nd = nd32.unwrap_or(f32::NAN);
            if big {
                f32_row::<true>(dst, src, nd);
            } else {
                f32_row::<false>(dst, src, nd);
            }
        }
        Ok(())
    }
}

/// Stored `float32` samples (big-endian when `BIG`) into heights: `nodata` and non-finite
/// values as NaN. Without branches, so that it compiles to vector instructions.
fn f32_row<const BIG: bool>(dst: &mut [f32], src: &[u8], nodata: f32) {
    for (d, s) in dst.iter_mut().zip(src.chunks_exact(4)) {
        let b = [s[0], s[1], s[2], s[3]];
        let v = f32::from_bits(if BIG {
            u32::from_be_bytes(b)
        } else {
            u32::from_le_bytes(b)
        });
        #[allow(clippy::needless_bitwise_bool)] // both tests, no branch
        let keep = v.is_finite() & (v != nodata);
        *d = if keep { v } else { f32::NAN };
    }
}

/// The sample layout and codec of the first image, checked.
pub(crate) struct Layout {
    pub(crate) width: usize,
    pub(crate) height: usize,
    /// Bytes per sample.
    pub(crate) sample_bytes: u64,
    /// SampleFormat: 1 unsigned, 2 signed, 3 float.
    pub(crate) sample_format: u16,
    /// Compression code (1, 5, 8, 32773 or 32946).
    pub(crate) compression: u16,
    /// Predictor: 1 none, 2 horizontal, 3 floating point.
    pub(crate) predictor: u16,
    /// The best ratio the codec can reach: bounds the cells a file of a given size can hold.
    ratio: u64,
}

fn first_u16<R: std::io::Read + std::io::Seek>(
    dec: &mut Decoder<R>,
    tag: Tag,
    default: u16,
) -> Result<u16, IoError> {
    Ok(dec
        .find_tag_unsigned_vec::<u16>(tag)
        .map_err(tiff_err)?
        .and_then(|v| v.first().copied())
        .unwrap_or(default))
}

fn layout<R: std::io::Read + std::io::Seek>(dec: &mut Decoder<R>) -> Result<Layout, IoError> {
    let (w, h) = dec.dimensions().map_err(tiff_err)?;
    let spp = first_u16(dec, Tag::SamplesPerPixel, 1)?;
    if spp != 1 {
        return Err(IoError::unsupported(
            format!("{spp}-band image"),
            "extract the elevation band first: gdal_translate -b 1 in.tif out.tif",
        ));
    }
    let bits = first_u16(dec, Tag::BitsPerSample, 1)?;
    let sample_format = first_u16(dec, Tag::SampleFormat, 1)?;
    let ok = match sample_format {
        1 | 2 => matches!(bits, 8 | 16 | 32),
        3 => matches!(bits, 32 | 64),
        _ => false,
    };
    if !ok {
        return Err(IoError::unsupported(
            format!("sample type (SampleFormat {sample_format}, {bits} bits)"),
            "convert to Int16, UInt16, Int32 or Float32: gdal_translate -ot Float32",
        ));
    }
    let compression = first_u16(dec, Tag::Compression, 1)?;
    let ratio: u64 = match compression {
        1 => 1,
        32773 => 64,
        5 | 8 | 32946 => 4096,
        other => {
            return Err(IoError::unsupported(
                format!("compression {other}"),
                "re-encode with gdal_translate -co COMPRESS=DEFLATE (or LZW, PACKBITS, NONE)",
            ))
        }
    };
    let predictor = first_u16(dec, Tag::Predictor, 1)?;
    match predictor {
        1..=3 => {}
        other => {
            return Err(IoError::unsupported(
                format!("predictor {other}"),
                "re-encode with gdal_translate -co PREDICTOR=1 (or 2, 3)",
            ))
        }
    }
    Ok(Layout {
        width: w as usize,
        height: h as usize,
        sample_bytes: u64::from(bits / 8),
        sample_format,
        compression,
        predictor,
        ratio,
    })
}

fn gdal_nodata<R: std::io::Read + std::io::Seek>(
    dec: &mut Decoder<R>,
) -> Result<Option<f64>, IoError> {
    let Some(v) = dec.find_tag(Tag::GdalNodata).map_err(tiff_err)? else {
        return Ok(None);
    };
    let s = v.into_string().map_err(|_| {
        IoError::malformed("tag 42113 (GDAL_NODATA)", "an ASCII number", "another type")
    })?;
    let t = s.trim_matches(|c: char| c == '\0' || c.is_whitespace());
    t.parse::<f64>()
        .map(Some)
        .map_err(|_| IoError::malformed("tag 42113 (GDAL_NODATA)", "a number", t))
}

/// The chunk (strip or tile) size, refused when a chunk alone is larger than the file could
/// hold: each chunk is decoded into a buffer of its full size.
fn chunk_size<R: std::io::Read + std::io::Seek>(
    dec: &mut Decoder<R>,
    l: &Layout,
    cells: usize,
    file_len: u64,
) -> Result<(usize, usize), IoError> {
    let (cw, ch) = dec.chunk_dimensions();
    if cw == 0 || ch == 0 {
        return Err(IoError::malformed(
            "tags 322/323/278 (chunk size)",
            "positive chunk dimensions",
            format!("{cw} x {ch}"),
        ));
    }
    let chunk_cells = u64::from(cw) * u64::from(ch);
    if chunk_cells.saturating_mul(l.sample_bytes) > file_len.saturating_mul(l.ratio).max(1 << 20)
        && chunk_cells > cells as u64
    {
        return Err(IoError::malformed(
            "tags 322/323/278 (chunk size)",
            "chunks no larger than the image",
            format!("{cw} x {ch}"),
        ));
    }
    Ok((cw as usize, ch as usize))
}

/// Decodes every chunk into `placer`.
fn read_chunks<R: std::io::Read + std::io::Seek>(
    dec: &mut Decoder<R>,
    l: &Layout,
    (cw, ch): (usize, usize),
    placer: &mut Placer<'_>,
) -> Result<(), IoError> {
    let across = l.width.div_ceil(cw);
    let down = l.height.div_ceil(ch);
    for ty in 0..down {
        for tx in 0..across {
            let index = ty * across + tx;
            let index_u32 = u32::try_from(index).map_err(|_| {
                IoError::malformed("chunk count", "fewer than 2^32 chunks", index.to_string())
            })?;
            let (x0, y0) = (tx * cw, ty * ch);
            let dw = cw.min(l.width - x0);
            let dh = ch.min(l.height - y0);
            let chunk = dec.read_chunk(index_u32).map_err(tiff_err)?;
            placer.place(&chunk, x0, y0, dw, dh)?;
        }
    }
    Ok(())
}

/// Parses the bytes of a GeoTIFF (the first image).
///
/// # Errors
/// [`IoErrorKind::Tiff`](crate::IoErrorKind::Tiff) from the decoder (bad structure, unsupported
/// compression), [`IoErrorKind::Unsupported`](crate::IoErrorKind::Unsupported) for several bands or
/// an unusual sample type, [`IoErrorKind::Malformed`](crate::IoErrorKind::Malformed) naming a
/// GeoTIFF tag with a bad value, [`IoErrorKind::TooLarge`](crate::IoErrorKind::TooLarge) if the
/// image is beyond the cell budget or the file size (at the compression's best ratio),
/// [`IoErrorKind::Raster`](crate::IoErrorKind::Raster) for a rotated or degenerate transform.
pub fn parse(bytes: &[u8], options: &ReadOptions) -> Result<Raster<f32>, IoError> {
    parse_with(bytes, options, true)
}

/// [`parse`], with uncompressed `float32` chunks converted from the bytes (`direct`) or
/// decoded by the crate (the tests compare the two).
fn parse_with(bytes: &[u8], options: &ReadOptions, direct: bool) -> Result<Raster<f32>, IoError> {
    let mut limits = Limits::default();
    limits.ifd_value_size = 16 << 20;
    let mut dec = Decoder::new(Cursor::new(bytes))
        .map_err(tiff_err)?
        .with_limits(limits);
    let l = layout(&mut dec)?;
    let file_len = bytes.len() as u64;
    let cells = check_cells(
        l.width as u64,
        l.height as u64,
        options.max_cells,
        file_len,
        l.sample_bytes,
        l.ratio,
    )?;
    let nodata = gdal_nodata(&mut dec)?;
    let geo = read_geo(&mut dec)?;
    let chunk = chunk_size(&mut dec, &l, cells, file_len)?;
    let mut out = lstar_core::mem::filled(cells, f32::NAN);
    let mut placer = Placer {
        out: &mut out,
        width: l.width,
        nodata,
    };
    if l.compression == 5 {
        crate::tiff_lzw::read_chunks(&mut dec, bytes, &l, chunk, &mut placer)?;
    } else if direct && crate::tiff_raw::reads(&l) {
        crate::tiff_raw::read_f32_chunks(&mut dec, bytes, &l, chunk, &mut placer)?;
    } else {
        read_chunks(&mut dec, &l, chunk, &mut placer)?;
    }
    let gt = geo
        .geotransform
        .unwrap_or_else(|| GeoTransform::unit(options.cell_size_or_default()));
    let mut raster = Raster::new(l.width, l.height, out)
        .and_then(|r| r.with_geotransform(gt))
        .map_err(IoError::raster)?
        .with_crs(geo.crs);
    raster.nodata = nodata;
    Ok(raster)
}

/// Reads a GeoTIFF file.
///
/// # Errors
/// [`IoErrorKind::Io`](crate::IoErrorKind::Io), or as [`parse`] naming `path`.
pub fn read(path: &Path, options: &ReadOptions) -> Result<Raster<f32>, IoError> {
    let bytes = read_file_within(path, options.max_cells, 16, "GeoTIFF")?;
    parse(&bytes, options).map_err(|e| e.with_path(path))
}

#[cfg(test)]
mod tests {
    use std::io::Cursor;

    use lstar_terrain::Raster;
    use proptest::prelude::*;
    use tiff::encoder::{colortype::Gray32Float, TiffEncoder};
    use tiff::tags::Tag;

    use super::parse_with;
    use crate::ReadOptions;

    /// An uncompressed float32 TIFF of `z` in strips of `rows` rows, with GDAL_NODATA if given.
    fn strips(w: u32, h: u32, rows: u32, z: &[f32], nodata: Option<&str>) -> Vec<u8> {
        let mut out = Cursor::new(Vec::new());
        let mut enc = TiffEncoder::new(&mut out).unwrap();
        let mut img = enc.new_image::<Gray32Float>(w, h).unwrap();
        img.rows_per_strip(rows).unwrap();
        if let Some(nd) = nodata {
            img.encoder().write_tag(Tag::Unknown(42113), nd).unwrap();
        }
        img.write_data(z).unwrap();
        out.into_inner()
    }

    /// Lowers the last StripByteCounts (279) entry of a little-endian classic TIFF by `by`.
    fn shorten_last_strip(file: &mut [u8], by: u32) {
        let u16_at = |f: &[u8], at: usize| u16::from_le_bytes([f[at], f[at + 1]]);
        let u32_at = |f: &[u8], at: usize| u32::from_le_bytes(f[at..at + 4].try_into().unwrap());
        let ifd = u32_at(file, 4) as usize;
        for k in 0..usize::from(u16_at(file, ifd)) {
            let entry = ifd + 2 + 12 * k;
            if u16_at(file, entry) != 279 {
                continue;
            }
            let (kind, count) = (u16_at(file, entry + 2), u32_at(file, entry + 4) as usize);
            assert_eq!(kind, 4, "LONG strip byte counts");
            let values = if count == 1 {
                entry + 8
            } else {
                u32_at(file, entry + 8) as usize
            };
            let last = values + 4 * (count - 1);
            let v = u32_at(file, last) - by;
            file[last..last + 4].copy_from_slice(&v.to_le_bytes());
            return;
        }
        panic!("no StripByteCounts");
    }

    fn bits(r: &Raster<f32>) -> Vec<u32> {
        r.data().iter().map(|v| v.to_bits()).collect()
    }

    proptest! {
        /// The direct conversion of uncompressed float32 chunks gives the crate's decoding to
        /// the bit: nodata, NaN and infinities read as NaN, every other value kept.
        #[test]
        fn direct_float32_matches_the_crate(
            (w, h) in (1u32..40, 1u32..40),
            rows in 1u32..50,
            picks in proptest::collection::vec((0u8..8, -1e6f32..1e6), 1600),
            nodata in proptest::option::of(-9999.0f32..-9998.0),
        ) {
            let nd = nodata.map(|v| format!("{v}"));
            let z: Vec<f32> = (0..(w * h) as usize)
                .map(|i| match picks[i].0 {
                    0 => f32::NAN,
                    1 => f32::INFINITY,
                    2 => f32::NEG_INFINITY,
                    3 => nd.as_deref().map_or(-0.0, |s| s.parse().unwrap()),
                    _ => picks[i].1,
                })
                .collect();
            let file = strips(w, h, rows, &z, nd.as_deref());
            let options = ReadOptions::default();
            let direct = parse_with(&file, &options, true).unwrap();
            let crate_read = parse_with(&file, &options, false).unwrap();
            prop_assert_eq!(bits(&direct), bits(&crate_read));
            prop_assert_eq!(direct.nodata, crate_read.nodata);
            for (got, want) in direct.data().iter().zip(&z) {
                let nodata_cell = nd.as_deref().is_some_and(|s| s.parse::<f32>().unwrap() == *want);
                if want.is_finite() && !nodata_cell {
                    prop_assert_eq!(got.to_bits(), want.to_bits());
                } else {
                    prop_assert!(got.is_nan());
                }
            }
        }

        /// A last strip whose byte count is too short for its rows is refused, naming it, as
        /// libtiff refuses it (the crate's decoder accepts it).
        #[test]
        fn a_short_strip_is_refused(cut in 1u32..16) {
            let (w, h) = (8u32, 6u32);
            let z: Vec<f32> = (0..w * h).map(|i| i as f32).collect();
            let mut file = strips(w, h, 4, &z, None);
            shorten_last_strip(&mut file, cut);
            let e = parse_with(&file, &ReadOptions::default(), true).unwrap_err();
            prop_assert!(e.to_string().contains("the TIFF chunk at (0, 4)"), "{}", e);
        }
    }
}
