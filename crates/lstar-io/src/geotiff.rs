//! GeoTIFF via the `tiff` crate.
//!
//! Supported: one band of `int8/16/32`, `uint8/16/32`, `float32`, `float64`; strips or tiles;
//! no compression, LZW, deflate (both codes 8 and 32946) or PackBits; horizontal (2) and
//! floating-point (3) predictors; classic TIFF and BigTIFF, either byte order.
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
use tiff::decoder::{ChunkType, Decoder, DecodingResult, Limits};
use tiff::tags::Tag;

use crate::error::{check_cells, NO_PATH};
use crate::util::{finite_or_nan, read_file_within};
use crate::{IoError, ReadOptions};

fn tiff_err(source: tiff::TiffError) -> IoError {
    IoError::Tiff {
        path: NO_PATH.into(),
        source,
    }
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
    let pixel_is_point = key(1025) == Some(2);
    let model = key(1024);
    let projected = key(3072).filter(|&c| c != 0 && c != 32767);
    let geographic_code = key(2048).filter(|&c| c != 0 && c != 32767);
    let geographic = match model {
        Some(2) => true,
        Some(_) => false,
        None => key(3072).is_none() && key(2048).is_some(),
    };
    let epsg = if geographic {
        geographic_code.or(projected)
    } else {
        projected.or(None)
    };
    let crs = Crs {
        epsg: epsg.map(u32::from),
        wkt: None,
        geographic,
    };

    let scale = f64_tag(dec, 33550)?;
    let tie = f64_tag(dec, 33922)?;
    let transform = f64_tag(dec, 34264)?;
    let mut gdal = if let Some(m) = transform {
        if m.len() < 16 {
            return Err(IoError::malformed(
                "tag 34264 (ModelTransformation)",
                "16 doubles",
                format!("{} values", m.len()),
            ));
        }
        Some([m[3], m[0], m[1], m[7], m[4], m[5]])
    } else if let (Some(s), Some(t)) = (scale, tie) {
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
        Some([
            t[3] - t[0] * s[0],
            s[0],
            0.0,
            t[4] + t[1] * s[1],
            0.0,
            -s[1],
        ])
    } else {
        None
    };
    if let (Some(g), true) = (gdal.as_mut(), pixel_is_point) {
        g[0] -= g[1] * 0.5 + g[2] * 0.5;
        g[3] -= g[4] * 0.5 + g[5] * 0.5;
    }
    let geotransform = match gdal {
        Some(g) => Some(GeoTransform::from_gdal(g).map_err(IoError::raster)?),
        None => None,
    };
    Ok(GeoInfo { geotransform, crs })
}

/// Appends the converted samples of one decoded chunk row range into `out`.
struct Placer<'a> {
    out: &'a mut [f32],
    width: usize,
    nodata: Option<f64>,
}

impl Placer<'_> {
    /// Copies a `dw × dh` chunk at (`x0`, `y0`).
    #[allow(clippy::cast_possible_truncation, clippy::cast_precision_loss)]
    fn place(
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
        }
        Ok(())
    }
}

/// Parses the bytes of a GeoTIFF (the first image).
///
/// # Errors
/// [`IoError::Tiff`] from the decoder (bad structure, unsupported compression),
/// [`IoError::Unsupported`] for several bands or an unusual sample type,
/// [`IoError::Malformed`] naming a GeoTIFF tag with a bad value, [`IoError::TooLarge`] if the
/// image is beyond the cell budget or the file size (at the compression's best ratio),
/// [`IoError::Raster`] for a rotated or degenerate transform.
#[allow(clippy::too_many_lines)]
pub fn parse(bytes: &[u8], options: &ReadOptions) -> Result<Raster<f32>, IoError> {
    let mut limits = Limits::default();
    limits.ifd_value_size = 16 << 20;
    let mut dec = Decoder::new(Cursor::new(bytes))
        .map_err(tiff_err)?
        .with_limits(limits.clone());
    let (w, h) = dec.dimensions().map_err(tiff_err)?;
    let spp = dec
        .find_tag_unsigned::<u16>(Tag::SamplesPerPixel)
        .map_err(tiff_err)?
        .unwrap_or(1);
    if spp != 1 {
        return Err(IoError::unsupported(
            format!("{spp}-band image"),
            "extract the elevation band first: gdal_translate -b 1 in.tif out.tif",
        ));
    }
    let bits = dec
        .find_tag_unsigned_vec::<u16>(Tag::BitsPerSample)
        .map_err(tiff_err)?
        .and_then(|v| v.first().copied())
        .unwrap_or(1);
    let sample_format = dec
        .find_tag_unsigned_vec::<u16>(Tag::SampleFormat)
        .map_err(tiff_err)?
        .and_then(|v| v.first().copied())
        .unwrap_or(1);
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
    let compression = dec
        .find_tag_unsigned::<u16>(Tag::Compression)
        .map_err(tiff_err)?
        .unwrap_or(1);
    // The best ratio a codec can reach bounds the cells a file of this size can hold.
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
    let sample_bytes = u64::from(bits / 8);
    let cells = check_cells(
        u64::from(w),
        u64::from(h),
        options.max_cells,
        bytes.len() as u64,
        sample_bytes,
        ratio,
    )?;
    let nodata = match dec.find_tag(Tag::GdalNodata).map_err(tiff_err)? {
        None => None,
        Some(v) => {
            let s = v.into_string().map_err(|_| {
                IoError::malformed("tag 42113 (GDAL_NODATA)", "an ASCII number", "another type")
            })?;
            let t = s.trim_matches(|c: char| c == '\0' || c.is_whitespace());
            Some(
                t.parse::<f64>()
                    .map_err(|_| IoError::malformed("tag 42113 (GDAL_NODATA)", "a number", t))?,
            )
        }
    };
    let geo = read_geo(&mut dec)?;

    let (wu, hu) = (w as usize, h as usize);
    let (cw, ch) = match dec.get_chunk_type() {
        ChunkType::Strip => {
            let rps = dec
                .find_tag_unsigned::<u32>(Tag::RowsPerStrip)
                .map_err(tiff_err)?
                .unwrap_or(h)
                .clamp(1, h.max(1));
            (w, rps)
        }
        ChunkType::Tile => {
            let tw = dec
                .find_tag_unsigned::<u32>(Tag::TileWidth)
                .map_err(tiff_err)?;
            let th = dec
                .find_tag_unsigned::<u32>(Tag::TileLength)
                .map_err(tiff_err)?;
            match (tw, th) {
                (Some(tw), Some(th)) if tw > 0 && th > 0 => (tw, th),
                _ => {
                    return Err(IoError::malformed(
                        "tags 322/323 (TileWidth/TileLength)",
                        "positive tile dimensions",
                        format!("{tw:?} x {th:?}"),
                    ))
                }
            }
        }
    };
    // A chunk is decoded into a buffer of its full size: bound it by the file too.
    let chunk_cells = u64::from(cw) * u64::from(ch);
    if chunk_cells.saturating_mul(sample_bytes)
        > (bytes.len() as u64).saturating_mul(ratio).max(1 << 20)
        && chunk_cells > cells as u64
    {
        return Err(IoError::malformed(
            "tags 322/323/278 (chunk size)",
            "chunks no larger than the image",
            format!("{cw} x {ch}"),
        ));
    }
    let (cw, ch) = (cw as usize, ch as usize);
    let across = wu.div_ceil(cw);
    let down = hu.div_ceil(ch);
    let predictor = dec
        .find_tag_unsigned::<u16>(Tag::Predictor)
        .map_err(tiff_err)?
        .unwrap_or(1);
    let mut out = vec![f32::NAN; cells];
    let mut placer = Placer {
        out: &mut out,
        width: wu,
        nodata,
    };
    if (predictor == 2 && sample_format == 3) || compression == 5 {
        // tiff 0.9 refuses the horizontal predictor on floats; libtiff (and so GDAL) applies it
        // to the raw 32/64-bit words. And tiff 0.9.1's LZW reader panics on some LZW streams
        // that end without an end code (an `assert_eq!` in `LZWReader::read`, found by the
        // `geotiff` fuzz target, fuzz/regressions/geotiff/). Decode those chunks here.
        let layout = ManualLayout {
            compression,
            bits,
            cw,
            ch,
            across,
            down,
            wu,
            hu,
        };
        manual_chunks(
            &mut dec,
            bytes,
            &layout,
            (sample_format, predictor),
            &mut placer,
        )?;
    } else {
        for ty in 0..down {
            for tx in 0..across {
                let index = ty * across + tx;
                let index_u32 = u32::try_from(index).map_err(|_| {
                    IoError::malformed("chunk count", "fewer than 2^32 chunks", index.to_string())
                })?;
                let (x0, y0) = (tx * cw, ty * ch);
                let dw = cw.min(wu - x0);
                let dh = ch.min(hu - y0);
                let chunk = dec.read_chunk(index_u32).map_err(tiff_err)?;
                placer.place(&chunk, x0, y0, dw, dh)?;
            }
        }
    }
    let gt = geo
        .geotransform
        .unwrap_or_else(|| GeoTransform::unit(options.cell_size_or_default()));
    let mut raster = Raster::new(wu, hu, out)
        .and_then(|r| r.with_geotransform(gt))
        .map_err(IoError::raster)?
        .with_crs(geo.crs);
    raster.nodata = nodata;
    Ok(raster)
}

/// Chunk geometry for the manual decoder.
struct ManualLayout {
    compression: u16,
    bits: u16,
    cw: usize,
    ch: usize,
    across: usize,
    down: usize,
    wu: usize,
    hu: usize,
}

/// Decompresses one chunk into exactly `expected` bytes (or fewer if the data ends early).
fn decompress(compression: u16, data: &[u8], expected: usize) -> Result<Vec<u8>, IoError> {
    use std::io::Read as _;
    let mut out = vec![0u8; expected];
    let produced = match compression {
        1 => {
            let n = data.len().min(expected);
            out[..n].copy_from_slice(&data[..n]);
            n
        }
        5 => {
            let mut lzw = weezl::decode::Decoder::with_tiff_size_switch(weezl::BitOrder::Msb, 8);
            let (mut read, mut written) = (0usize, 0usize);
            while written < expected {
                let r = lzw.decode_bytes(&data[read..], &mut out[written..]);
                read += r.consumed_in;
                written += r.consumed_out;
                match r.status {
                    Ok(weezl::LzwStatus::Ok) if r.consumed_in + r.consumed_out > 0 => {}
                    Ok(_) => break,
                    Err(e) => {
                        return Err(IoError::malformed(
                            "LZW chunk",
                            "valid LZW data",
                            e.to_string(),
                        ))
                    }
                }
            }
            written
        }
        8 | 32946 => {
            let mut z = flate2::read::ZlibDecoder::new(data).take(expected as u64);
            let mut buf = Vec::with_capacity(expected);
            z.read_to_end(&mut buf).map_err(|e| {
                IoError::malformed("deflate chunk", "valid zlib data", e.to_string())
            })?;
            let n = buf.len();
            out[..n].copy_from_slice(&buf);
            n
        }
        32773 => {
            let (mut i, mut o) = (0usize, 0usize);
            while i < data.len() && o < expected {
                let n = i8::from_ne_bytes([data[i]]);
                i += 1;
                if n >= 0 {
                    let len = (n as usize + 1).min(expected - o).min(data.len() - i);
                    out[o..o + len].copy_from_slice(&data[i..i + len]);
                    i += len;
                    o += len;
                } else if n != -128 {
                    let len = ((1 - i32::from(n)) as usize).min(expected - o);
                    let Some(&b) = data.get(i) else { break };
                    out[o..o + len].fill(b);
                    i += 1;
                    o += len;
                }
            }
            o
        }
        other => {
            return Err(IoError::unsupported(
                format!("compression {other}"),
                "re-encode with DEFLATE or LZW",
            ))
        }
    };
    if produced < expected {
        return Err(IoError::truncated(
            "a chunk, once decompressed,",
            expected as u64,
            produced as u64,
        ));
    }
    Ok(out)
}

fn manual_chunks<R: std::io::Read + std::io::Seek>(
    dec: &mut Decoder<R>,
    bytes: &[u8],
    l: &ManualLayout,
    format: (u16, u16),
    placer: &mut Placer<'_>,
) -> Result<(), IoError> {
    let tiled = matches!(dec.get_chunk_type(), ChunkType::Tile);
    let (off_tag, count_tag) = if tiled {
        (Tag::TileOffsets, Tag::TileByteCounts)
    } else {
        (Tag::StripOffsets, Tag::StripByteCounts)
    };
    let offsets = dec.get_tag_u64_vec(off_tag).map_err(tiff_err)?;
    let counts = dec.get_tag_u64_vec(count_tag).map_err(tiff_err)?;
    let n = l.across * l.down;
    if offsets.len() < n || counts.len() < n {
        return Err(IoError::malformed(
            "tags 273/279 or 324/325 (chunk offsets)",
            format!("{n} chunk offsets and byte counts"),
            format!("{} and {}", offsets.len(), counts.len()),
        ));
    }
    let big = bytes.starts_with(b"MM");
    let word = usize::from(l.bits / 8);
    for ty in 0..l.down {
        for tx in 0..l.across {
            let i = ty * l.across + tx;
            let (x0, y0) = (tx * l.cw, ty * l.ch);
            let dw = l.cw.min(l.wu - x0);
            let dh = l.ch.min(l.hu - y0);
            // Tiles are stored padded; strips hold just their rows.
            let (row_len, rows) = if tiled { (l.cw, l.ch) } else { (l.cw, dh) };
            let expected = row_len * rows * word;
            let start = usize::try_from(offsets[i]).unwrap_or(usize::MAX);
            let len = usize::try_from(counts[i]).unwrap_or(usize::MAX);
            let data = bytes.get(start..start.saturating_add(len)).ok_or_else(|| {
                IoError::truncated(
                    format!("chunk {i}"),
                    offsets[i].saturating_add(counts[i]),
                    bytes.len() as u64,
                )
            })?;
            let raw = decompress(l.compression, data, expected)?;
            let result = decode_raw(raw, big, l.bits, format, row_len, (dw, dh))?;
            placer.place(&result, x0, y0, dw, dh)?;
        }
    }
    Ok(())
}

/// Turns the decompressed bytes of one chunk (rows of `row_len` samples of `bits`, in the
/// file's byte order) into samples, undoing the predictor (`format` = (SampleFormat,
/// Predictor)), cropped to `dw × dh`.
#[allow(clippy::cast_possible_wrap)] // signed samples are stored as two's complement
fn decode_raw(
    mut raw: Vec<u8>,
    big: bool,
    bits: u16,
    format: (u16, u16),
    row_len: usize,
    (dw, dh): (usize, usize),
) -> Result<DecodingResult, IoError> {
    let (sample_format, predictor) = format;
    let word = usize::from(bits / 8);
    let mut big = big;
    if predictor == 3 {
        // Floating-point predictor: per row, bytes differenced, then stored as byte planes
        // (most significant first).
        let row_bytes = row_len * word;
        for row in raw.chunks_exact_mut(row_bytes) {
            for k in 1..row.len() {
                row[k] = row[k].wrapping_add(row[k - 1]);
            }
            let planes = row.to_vec();
            for i in 0..row_len {
                for b in 0..word {
                    row[i * word + b] = planes[b * row_len + i];
                }
            }
        }
        big = true;
    } else if predictor != 1 && predictor != 2 {
        return Err(IoError::unsupported(
            format!("predictor {predictor}"),
            "re-encode with gdal_translate -co PREDICTOR=1 (or 2, 3)",
        ));
    }
    let mut v: Vec<u64> = raw
        .chunks_exact(word)
        .map(|c| {
            let fold = |acc: u64, b: &u8| acc << 8 | u64::from(*b);
            if big {
                c.iter().fold(0, fold)
            } else {
                c.iter().rev().fold(0, fold)
            }
        })
        .collect();
    if predictor == 2 {
        let mask = if word == 8 {
            u64::MAX
        } else {
            (1u64 << (8 * word)) - 1
        };
        for row in v.chunks_exact_mut(row_len) {
            for k in 1..row.len() {
                row[k] = row[k].wrapping_add(row[k - 1]) & mask;
            }
        }
    }
    let v = crop(&v, row_len, dw, dh);
    Ok(match (sample_format, bits) {
        (1, 8) => DecodingResult::U8(v.iter().map(|&x| x as u8).collect()),
        (2, 8) => DecodingResult::I8(v.iter().map(|&x| x as u8 as i8).collect()),
        (1, 16) => DecodingResult::U16(v.iter().map(|&x| x as u16).collect()),
        (2, 16) => DecodingResult::I16(v.iter().map(|&x| x as u16 as i16).collect()),
        (1, 32) => DecodingResult::U32(v.iter().map(|&x| x as u32).collect()),
        (2, 32) => DecodingResult::I32(v.iter().map(|&x| x as u32 as i32).collect()),
        (3, 32) => DecodingResult::F32(v.iter().map(|&x| f32::from_bits(x as u32)).collect()),
        (3, 64) => DecodingResult::F64(v.into_iter().map(f64::from_bits).collect()),
        _ => {
            return Err(IoError::unsupported(
                format!("sample type (SampleFormat {sample_format}, {bits} bits)"),
                "convert to Int16, UInt16, Int32 or Float32: gdal_translate -ot Float32",
            ))
        }
    })
}

/// The top-left `dw × dh` of rows of `row_len`.
fn crop<T: Copy>(v: &[T], row_len: usize, dw: usize, dh: usize) -> Vec<T> {
    v.chunks(row_len)
        .take(dh)
        .flat_map(|r| r.iter().take(dw).copied())
        .collect()
}

/// Reads a GeoTIFF file.
///
/// # Errors
/// [`IoError::Io`], or as [`parse`] naming `path`.
pub fn read(path: &Path, options: &ReadOptions) -> Result<Raster<f32>, IoError> {
    let bytes = read_file_within(path, options.max_cells, 16, "GeoTIFF")?;
    parse(&bytes, options).map_err(|e| e.with_path(path))
}
