//! The chunks of a GeoTIFF as byte ranges of the file, and uncompressed `float32` chunks read
//! from them straight into the heights.
//!
//! Through the `tiff` crate, each chunk of an uncompressed image is copied three times (into a
//! zeroed buffer of its own, out of the file, into the raster): at 4096² that was 198 M
//! instructions, mostly `memset` and `memcpy`. `float32` without compression is what GDAL
//! writes by default, so those chunks are converted from the file's bytes in one pass.

use tiff::decoder::{ChunkType, Decoder};
use tiff::tags::{ByteOrder, Tag};

use crate::geotiff::{tiff_err, Layout, Placer};
use crate::IoError;

/// Where one chunk goes: its top-left cell, the part inside the image (`dw × dh`), and the
/// rows and row length it is stored with (tiles are padded, strips hold just their rows).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Chunk {
    pub(crate) x0: usize,
    pub(crate) y0: usize,
    pub(crate) dw: usize,
    pub(crate) dh: usize,
    pub(crate) rows: usize,
    pub(crate) row_len: usize,
}

/// Calls `each` with the stored bytes of every chunk, in order, and where it goes.
pub(crate) fn for_each_chunk<R: std::io::Read + std::io::Seek>(
    dec: &mut Decoder<R>,
    bytes: &[u8],
    l: &Layout,
    (cw, ch): (usize, usize),
    mut each: impl FnMut(&[u8], Chunk) -> Result<(), IoError>,
) -> Result<(), IoError> {
    let tiled = matches!(dec.get_chunk_type(), ChunkType::Tile);
    let (off_tag, count_tag) = if tiled {
        (Tag::TileOffsets, Tag::TileByteCounts)
    } else {
        (Tag::StripOffsets, Tag::StripByteCounts)
    };
    let offsets = dec.get_tag_u64_vec(off_tag).map_err(tiff_err)?;
    let counts = dec.get_tag_u64_vec(count_tag).map_err(tiff_err)?;
    let (across, down) = (l.width.div_ceil(cw), l.height.div_ceil(ch));
    let n = across * down;
    if offsets.len() < n || counts.len() < n {
        return Err(IoError::malformed(
            "tags 273/279 or 324/325 (chunk offsets)",
            format!("{n} chunk offsets and byte counts"),
            format!("{} and {}", offsets.len(), counts.len()),
        ));
    }
    for i in 0..n {
        let (x0, y0) = ((i % across) * cw, (i / across) * ch);
        let (dw, dh) = (cw.min(l.width - x0), ch.min(l.height - y0));
        let start = usize::try_from(offsets[i]).unwrap_or(usize::MAX);
        let len = usize::try_from(counts[i]).unwrap_or(usize::MAX);
        let data = bytes.get(start..start.saturating_add(len)).ok_or_else(|| {
            IoError::truncated(
                format!("TIFF chunk {i}"),
                offsets[i].saturating_add(counts[i]),
                bytes.len() as u64,
            )
        })?;
        let rows = if tiled { ch } else { dh };
        let chunk = Chunk {
            x0,
            y0,
            dw,
            dh,
            rows,
            row_len: cw,
        };
        each(data, chunk)?;
    }
    Ok(())
}

/// Whether [`read_f32_chunks`] reads an image of this layout: `float32` samples, no
/// compression, no predictor.
pub(crate) fn reads(l: &Layout) -> bool {
    l.compression == 1 && l.predictor == 1 && l.sample_format == 3 && l.sample_bytes == 4
}

/// Converts every chunk of an uncompressed `float32` image ([`reads`]) into `placer`.
pub(crate) fn read_f32_chunks<R: std::io::Read + std::io::Seek>(
    dec: &mut Decoder<R>,
    bytes: &[u8],
    l: &Layout,
    chunk: (usize, usize),
    placer: &mut Placer<'_>,
) -> Result<(), IoError> {
    debug_assert!(reads(l));
    let big = dec.byte_order() == ByteOrder::BigEndian;
    for_each_chunk(dec, bytes, l, chunk, |data, c| {
        // The last strip may be stored with only the rows inside the image.
        let need = ((c.rows.min(c.dh).max(1) - 1) * c.row_len + c.dw) * 4;
        if data.len() < need {
            return Err(IoError::truncated(
                format!("the TIFF chunk at ({}, {})", c.x0, c.y0),
                need as u64,
                data.len() as u64,
            ));
        }
        placer.place_f32_bytes(data, big, c)
    })
}
