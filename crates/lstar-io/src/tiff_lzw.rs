//! LZW chunks of a GeoTIFF, decoded here rather than by the `tiff` crate.
//!
//! tiff 0.11.3 refuses some LZW chunks that libtiff (and so GDAL) writes and reads: when the
//! last bytes of a chunk come from the LZW decoder's internal buffer after the input is used up,
//! `weezl` reports `NoProgress` together with the bytes, and the crate's reader turns that into
//! "no lzw end code found" (seen on edge tiles of GDAL's tiled Int32 LZW files; the fixture
//! `tests/fixtures/lzw_edge_tile_int32.tif` and the test `tiff_crate_still_refuses_lzw_edge_tile`
//! show it). tiff 0.9 panicked on an LZW stream without end code
//! (`fuzz/regressions/geotiff/`). So LZW chunks are decompressed with `weezl` directly and the
//! predictor undone here; every other codec goes through the crate.

use tiff::decoder::{Decoder, DecodingResult};

use crate::geotiff::{Layout, Placer};
use crate::tiff_raw::for_each_chunk;
use crate::IoError;

/// Decodes every chunk of an LZW image into `placer`.
pub(crate) fn read_chunks<R: std::io::Read + std::io::Seek>(
    dec: &mut Decoder<R>,
    bytes: &[u8],
    l: &Layout,
    chunk: (usize, usize),
    placer: &mut Placer<'_>,
) -> Result<(), IoError> {
    let word = l.sample_bytes as usize;
    let big = dec.byte_order() == tiff::tags::ByteOrder::BigEndian;
    for_each_chunk(dec, bytes, l, chunk, |data, c| {
        let raw = decompress(data, c.row_len * c.rows * word)?;
        let samples = samples(raw, big, l, c.row_len);
        placer.place(
            &crop(&samples, l, c.row_len, (c.dw, c.dh))?,
            c.x0,
            c.y0,
            c.dw,
            c.dh,
        )
    })
}

/// Decompresses one LZW chunk into exactly `expected` bytes.
fn decompress(data: &[u8], expected: usize) -> Result<Vec<u8>, IoError> {
    let mut out = vec![0u8; expected];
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
    if written < expected {
        return Err(IoError::truncated(
            "an LZW chunk, once decompressed,",
            expected as u64,
            written as u64,
        ));
    }
    Ok(out)
}

/// The samples of decompressed rows of `row_len` words as raw bits, the predictor undone:
/// horizontal (2) adds each word to the one before it, as libtiff does for floats too;
/// floating point (3) adds bytes, then regroups the byte planes (most significant first).
fn samples(mut raw: Vec<u8>, mut big: bool, l: &Layout, row_len: usize) -> Vec<u64> {
    let word = l.sample_bytes as usize;
    if l.predictor == 3 {
        for row in raw.chunks_exact_mut(row_len * word) {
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
    }
    let fold = |acc: u64, b: &u8| acc << 8 | u64::from(*b);
    let mut v: Vec<u64> = raw
        .chunks_exact(word)
        .map(|c| {
            if big {
                c.iter().fold(0, fold)
            } else {
                c.iter().rev().fold(0, fold)
            }
        })
        .collect();
    if l.predictor == 2 {
        let mask = u64::MAX >> (64 - 8 * word);
        for row in v.chunks_exact_mut(row_len) {
            for k in 1..row.len() {
                row[k] = row[k].wrapping_add(row[k - 1]) & mask;
            }
        }
    }
    v
}

/// The top-left `dw × dh` of rows of `row_len` raw samples, as the sample type.
#[allow(clippy::cast_possible_wrap)] // signed samples are stored as two's complement
fn crop(
    v: &[u64],
    l: &Layout,
    row_len: usize,
    (dw, dh): (usize, usize),
) -> Result<DecodingResult, IoError> {
    let v: Vec<u64> = v
        .chunks(row_len)
        .take(dh)
        .flat_map(|r| r.iter().take(dw).copied())
        .collect();
    Ok(match (l.sample_format, l.sample_bytes) {
        (1, 1) => DecodingResult::U8(v.iter().map(|&x| x as u8).collect()),
        (2, 1) => DecodingResult::I8(v.iter().map(|&x| x as u8 as i8).collect()),
        (1, 2) => DecodingResult::U16(v.iter().map(|&x| x as u16).collect()),
        (2, 2) => DecodingResult::I16(v.iter().map(|&x| x as u16 as i16).collect()),
        (1, 4) => DecodingResult::U32(v.iter().map(|&x| x as u32).collect()),
        (2, 4) => DecodingResult::I32(v.iter().map(|&x| x as u32 as i32).collect()),
        (3, 4) => DecodingResult::F32(v.iter().map(|&x| f32::from_bits(x as u32)).collect()),
        (3, 8) => DecodingResult::F64(v.iter().map(|&x| f64::from_bits(x)).collect()),
        _ => {
            return Err(IoError::unsupported(
                "sample type",
                "convert to Int16, UInt16, Int32 or Float32: gdal_translate -ot Float32",
            ))
        }
    })
}
