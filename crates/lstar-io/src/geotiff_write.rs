//! GeoTIFF writer: one band of `f64`, `f32`, `u8` or `u32`, aligned with a DEM.
//!
//! - Georeferencing: the raster's [`GeoTransform`] as `ModelPixelScale` + `ModelTiepoint`
//!   (north-up) or `ModelTransformation` (any other sign of the pixel height); the GeoKeys copied
//!   verbatim from the source GeoTIFF when given ([`GeoKeys::from_geotiff`]: EPSG or user-defined
//!   CRS, `PixelIsPoint` kept as read), else made from the raster's EPSG code.
//! - `GDAL_NODATA` (tag 42113) from [`GeoTiffOptions::nodata`]; NaN cells of a float raster are
//!   written as that value.
//! - `GDAL_METADATA` (tag 42112) from [`GeoTiffOptions::metadata`], when given.
//! - DEFLATE (Adobe code 8, as GDAL writes it) per chunk, after the floating-point predictor
//!   (TIFF tag 317 = 3) for float samples, at zlib level [`DEFAULT_LEVEL`] ([`Predictor`] and
//!   [`GeoTiffOptions::level`] choose others); chunks compressed in parallel on the rayon pool,
//!   written in order.
//!   Strips for small rasters, 256 × 256 tiles from [`TILED_FROM_CELLS`] cells on; BigTIFF
//!   when the data may pass 4 GiB.
//! - Written to a temporary file beside the target, then renamed over it: a reader never sees a
//!   half-written file, and a failed write leaves nothing behind.
//!
//! The IFD is written with the `tiff` crate's directory encoder; the chunks are laid out here
//! because the crate's image encoder writes strips only.
//!
//! # Example
//! ```
//! use lstar_io::geotiff_write::{write_geotiff, GeoTiffOptions};
//! use lstar_io::{read_raster, Crs, GeoTransform, Raster, ReadOptions};
//!
//! let dir = tempfile::tempdir().unwrap();
//! let file = dir.path().join("cost.tif");
//! let gt = GeoTransform::from_gdal([500_000.0, 30.0, 0.0, 4_000_090.0, 0.0, -30.0]).unwrap();
//! let cost = Raster::new(3, 2, vec![0.0f64, 1.5, f64::NAN, 2.0, 2.5, 3.0])
//!     .unwrap()
//!     .with_geotransform(gt)
//!     .unwrap()
//!     .with_crs(Crs::epsg(32611, false));
//! let options = GeoTiffOptions { nodata: Some(-1.0), ..GeoTiffOptions::default() };
//! write_geotiff(&file, &cost, &options).unwrap();
//!
//! let back = read_raster(&file, &ReadOptions::default()).unwrap();
//! assert_eq!(back.geotransform, gt);
//! assert_eq!(back.crs.epsg, Some(32611));
//! assert_eq!(back.nodata, Some(-1.0));
//! assert!(back.get(2, 0).unwrap().is_nan());
//! assert_eq!(back.get(1, 0), Some(&1.5));
//! ```

use std::fs::File;
use std::io::{BufWriter, Seek, Write};
use std::path::Path;

use lstar_terrain::{Crs, GeoTransform, Raster};
use rayon::prelude::*;
use tiff::encoder::{DirectoryEncoder, TiffEncoder, TiffKind, TiffKindBig, TiffKindStandard};
use tiff::tags::Tag;

use crate::util::temp_path;
use crate::IoError;

/// Rasters with at least this many cells (1024²) are written in tiles.
pub const TILED_FROM_CELLS: usize = 1 << 20;

/// The tile edge of tiled output, in cells.
pub const TILE: usize = 256;

/// The zlib level of [`GeoTiffOptions::default`]: after the floating-point predictor, level 1
/// makes cost surfaces about a quarter larger than level 6 does, in a third of the time
/// (BENCHMARKS.md, "Cost surfaces: writing the GeoTIFF").
pub const DEFAULT_LEVEL: u32 = 1;

/// Chunks compressed at once (in parallel), then written in order: bounds the memory held.
const BATCH: usize = 64;

/// A sample type the writer stores.
pub trait Sample: Copy + Sync {
    /// Bits per sample.
    const BITS: u16;
    /// TIFF SampleFormat: 1 unsigned integer, 3 IEEE float.
    const FORMAT: u16;
    /// Appends the value in the machine's byte order (the file's), NaN replaced by `nodata`.
    fn push(self, nodata: Option<f64>, out: &mut Vec<u8>);
    /// Appends the values of a row as [`Sample::push`] does each.
    fn push_row(row: &[Self], nodata: Option<f64>, out: &mut Vec<u8>) {
        for &v in row {
            v.push(nodata, out);
        }
    }
}

/// [`Sample::push_row`] for floats: the bytes written in place, without a capacity test per
/// value (a cost raster is mostly one row after another of them).
macro_rules! float_rows {
    ($t:ty, $nodata:expr) => {
        #[allow(clippy::cast_possible_truncation)] // `f32` nodata in the band's type, as `push`
        fn push_row(row: &[Self], nodata: Option<f64>, out: &mut Vec<u8>) {
            const BYTES: usize = core::mem::size_of::<$t>();
            let start = out.len();
            out.resize(start + row.len() * BYTES, 0);
            let dst = out[start..].chunks_exact_mut(BYTES).zip(row);
            match nodata {
                Some(nd) => {
                    let nd: $t = $nodata(nd);
                    for (d, &v) in dst {
                        d.copy_from_slice(&if v.is_nan() { nd } else { v }.to_ne_bytes());
                    }
                }
                None => {
                    for (d, &v) in dst {
                        d.copy_from_slice(&v.to_ne_bytes());
                    }
                }
            }
        }
    };
}

impl Sample for f64 {
    const BITS: u16 = 64;
    const FORMAT: u16 = 3;
    fn push(self, nodata: Option<f64>, out: &mut Vec<u8>) {
        let v = match nodata {
            Some(nd) if self.is_nan() => nd,
            _ => self,
        };
        out.extend_from_slice(&v.to_ne_bytes());
    }
    float_rows!(f64, |nd: f64| nd);
}

impl Sample for f32 {
    const BITS: u16 = 32;
    const FORMAT: u16 = 3;
    #[allow(clippy::cast_possible_truncation)]
    fn push(self, nodata: Option<f64>, out: &mut Vec<u8>) {
        let v = match nodata {
            Some(nd) if self.is_nan() => nd as f32,
            _ => self,
        };
        out.extend_from_slice(&v.to_ne_bytes());
    }
    float_rows!(f32, |nd: f64| nd as f32);
}

impl Sample for u8 {
    const BITS: u16 = 8;
    const FORMAT: u16 = 1;
    fn push(self, _: Option<f64>, out: &mut Vec<u8>) {
        out.push(self);
    }
}

impl Sample for u32 {
    const BITS: u16 = 32;
    const FORMAT: u16 = 1;
    fn push(self, _: Option<f64>, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.to_ne_bytes());
    }
}

/// The GeoKey tags of a GeoTIFF, kept as stored so that a CRS GDAL understands is copied whole.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GeoKeys {
    /// `GeoKeyDirectory` (34735).
    pub directory: Vec<u16>,
    /// `GeoDoubleParams` (34736), if any.
    pub doubles: Vec<f64>,
    /// `GeoAsciiParams` (34737), if any.
    pub ascii: Option<String>,
}

impl GeoKeys {
    /// The keys of a north-up CRS known by its EPSG code; none for an unknown CRS.
    #[must_use]
    pub fn from_crs(crs: &Crs) -> Option<Self> {
        let code = u16::try_from(crs.epsg?).ok()?;
        // GTModelType (1024), GTRasterType (1025) = PixelIsArea, then the CRS key.
        let (model, key) = if crs.geographic { (2, 2048) } else { (1, 3072) };
        Some(Self {
            directory: vec![
                1, 1, 0, 3, 1024, 0, 1, model, 1025, 0, 1, 1, key, 0, 1, code,
            ],
            doubles: Vec::new(),
            ascii: None,
        })
    }

    /// The GeoKeys of a GeoTIFF file (`None` if it has none).
    ///
    /// # Errors
    /// [`IoErrorKind::Io`](crate::IoErrorKind::Io) or
    /// [`IoErrorKind::Tiff`](crate::IoErrorKind::Tiff) naming `path`.
    pub fn from_geotiff(path: &Path) -> Result<Option<Self>, IoError> {
        let file = File::open(path).map_err(|e| IoError::io(path, e))?;
        let tiff = |source| IoError::tiff(source).with_path(path);
        let mut dec = tiff::decoder::Decoder::new(std::io::BufReader::new(file)).map_err(tiff)?;
        let Some(dir) = dec.find_tag(Tag::GeoKeyDirectoryTag).map_err(tiff)? else {
            return Ok(None);
        };
        let directory = dir.into_u16_vec().map_err(tiff)?;
        let doubles = match dec.find_tag(Tag::GeoDoubleParamsTag).map_err(tiff)? {
            Some(v) => v.into_f64_vec().map_err(tiff)?,
            None => Vec::new(),
        };
        let ascii = match dec.find_tag(Tag::GeoAsciiParamsTag).map_err(tiff)? {
            Some(v) => Some(v.into_string().map_err(tiff)?),
            None => None,
        };
        Ok(Some(Self {
            directory,
            doubles,
            ascii,
        }))
    }

    /// Whether `GTRasterTypeGeoKey` (1025) says PixelIsPoint: the tie point is a cell centre.
    #[must_use]
    pub fn pixel_is_point(&self) -> bool {
        self.directory
            .get(4..)
            .unwrap_or_default()
            .chunks_exact(4)
            .any(|k| k[0] == 1025 && k[1] == 0 && k[3] == 2)
    }
}

/// How the chunks are laid out.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum Chunking {
    /// Strips below [`TILED_FROM_CELLS`] cells, [`TILE`]² tiles from there on.
    #[default]
    Auto,
    /// Strips of about 64 KiB.
    Strips,
    /// Square tiles of this edge (a multiple of 16, as TIFF requires).
    Tiles(u32),
}

/// What each row of a chunk goes through before DEFLATE (TIFF `Predictor`, tag 317): smooth
/// rows become runs of small bytes, which compress far better and faster.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum Predictor {
    /// [`Predictor::FloatingPoint`] for float samples, none for integers (backlink codes and
    /// source numbers compress better as they are).
    #[default]
    Auto,
    /// The samples as they are (1).
    None,
    /// Each integer sample minus the one before it in the row (2).
    Horizontal,
    /// Floating point (3, TIFF Technical Note 3): the bytes of a row regrouped by significance,
    /// then each byte minus the one before it. Float samples only.
    FloatingPoint,
}

impl Predictor {
    /// The tag value for samples of type `T`.
    fn code<T: Sample>(self) -> Result<u16, IoError> {
        let float = T::FORMAT == 3;
        match (self, float) {
            (Self::None, _) | (Self::Auto, false) => Ok(1),
            (Self::Horizontal, false) => Ok(2),
            (Self::FloatingPoint | Self::Auto, true) => Ok(3),
            (Self::Horizontal, true) => Err(IoError::invalid(
                "the horizontal predictor is for integer samples; floats take FloatingPoint",
            )),
            (Self::FloatingPoint, false) => Err(IoError::invalid(
                "the floating-point predictor is for float samples; integers take Horizontal",
            )),
        }
    }
}

/// How to write a GeoTIFF.
#[derive(Clone, Debug, PartialEq)]
pub struct GeoTiffOptions {
    /// The `GDAL_NODATA` value; NaN cells of float rasters are written as it. `None`: the
    /// raster's [`Raster::nodata`].
    pub nodata: Option<f64>,
    /// GeoKeys to write; `None`: made from the raster's CRS ([`GeoKeys::from_crs`]).
    pub geokeys: Option<GeoKeys>,
    /// DEFLATE (the default) or no compression.
    pub deflate: bool,
    /// The zlib level, 1 (fastest) to 9 (smallest); [`DEFAULT_LEVEL`] by default.
    pub level: u32,
    /// The predictor applied before DEFLATE (none without DEFLATE).
    pub predictor: Predictor,
    /// Strips or tiles.
    pub chunking: Chunking,
    /// Dataset metadata items (key, value), written as `GDAL_METADATA` (tag 42112) when any
    /// are given; see [`crate::gdal_metadata`].
    pub metadata: Vec<(String, String)>,
}

impl Default for GeoTiffOptions {
    fn default() -> Self {
        Self {
            nodata: None,
            geokeys: None,
            deflate: true,
            level: DEFAULT_LEVEL,
            predictor: Predictor::Auto,
            chunking: Chunking::Auto,
            metadata: Vec::new(),
        }
    }
}

impl GeoTiffOptions {
    /// Options that copy the GeoKeys of `source` when it is a GeoTIFF (by extension), so the
    /// output carries the same CRS as the DEM it was computed from.
    ///
    /// # Errors
    /// As [`GeoKeys::from_geotiff`].
    pub fn like(source: &Path) -> Result<Self, IoError> {
        let geokeys = match crate::Format::from_path(source) {
            Some(crate::Format::GeoTiff) => GeoKeys::from_geotiff(source)?,
            _ => None,
        };
        Ok(Self {
            geokeys,
            ..Self::default()
        })
    }
}

/// Writes `raster` as a one-band GeoTIFF at `path`, atomically.
///
/// # Errors
/// [`IoErrorKind::InvalidInput`](crate::IoErrorKind::InvalidInput) for a tile size that is not a
/// positive multiple of 16, a zlib level above 9 or a predictor that does not suit the sample
/// type, [`IoErrorKind::Tiff`](crate::IoErrorKind::Tiff) from the encoder,
/// [`IoErrorKind::Io`](crate::IoErrorKind::Io) if the file cannot be written; in every case
/// nothing is left at `path` (an existing file there is kept).
pub fn write_geotiff<T: Sample>(
    path: &Path,
    raster: &Raster<T>,
    options: &GeoTiffOptions,
) -> Result<(), IoError> {
    let layout = ChunkLayout::of(raster, options).map_err(|e| e.with_path(path))?;
    let tmp = temp_path(path);
    let result = write_to(&tmp, raster, options, &layout)
        .and_then(|()| std::fs::rename(&tmp, path).map_err(|e| IoError::io(path, e)));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(|e| e.with_path(path))
}

/// Chunk geometry (`cw × ch` cells per chunk) and encoding.
struct ChunkLayout {
    tiled: bool,
    cw: usize,
    ch: usize,
    /// The TIFF predictor code: 1 none, 2 horizontal, 3 floating point.
    predictor: u16,
    /// The zlib level; `None`: uncompressed.
    level: Option<u32>,
}

impl ChunkLayout {
    fn of<T: Sample>(raster: &Raster<T>, options: &GeoTiffOptions) -> Result<Self, IoError> {
        let (w, h) = (raster.width(), raster.height());
        let (tiled, cw, ch) = match options.chunking {
            Chunking::Auto if raster.len() >= TILED_FROM_CELLS => (true, TILE, TILE),
            Chunking::Auto | Chunking::Strips => {
                let row_bytes = (w * usize::from(T::BITS) / 8).max(1);
                (false, w, (65_536 / row_bytes).clamp(1, h))
            }
            Chunking::Tiles(t) if t > 0 && t % 16 == 0 => (true, t as usize, t as usize),
            Chunking::Tiles(t) => {
                return Err(IoError::invalid(format!(
                    "tile size {t}: TIFF tiles are a positive multiple of 16"
                )))
            }
        };
        if options.level > 9 {
            return Err(IoError::invalid(format!(
                "zlib level {}: expected 0 to 9",
                options.level
            )));
        }
        let predictor = options.predictor.code::<T>()?;
        Ok(Self {
            tiled,
            cw,
            ch,
            predictor: if options.deflate { predictor } else { 1 },
            level: options.deflate.then_some(options.level),
        })
    }

    fn across(&self, width: usize) -> usize {
        width.div_ceil(self.cw)
    }
}

fn write_to<T: Sample>(
    tmp: &Path,
    raster: &Raster<T>,
    options: &GeoTiffOptions,
    layout: &ChunkLayout,
) -> Result<(), IoError> {
    let file = File::create(tmp).map_err(|e| IoError::io(tmp, e))?;
    let mut out = BufWriter::new(file);
    let raw = raster.len() as u64 * u64::from(T::BITS / 8);
    // Chunks (even uncompressed, with tile padding) stay well inside 4 GiB below this size.
    if raw < 3 << 30 {
        let mut enc = TiffEncoder::new(&mut out).map_err(tiff_err)?;
        write_image::<_, _, TiffKindStandard>(&mut enc, raster, options, layout)?;
    } else {
        let mut enc = TiffEncoder::new_big(&mut out).map_err(tiff_err)?;
        write_image::<_, _, TiffKindBig>(&mut enc, raster, options, layout)?;
    }
    out.flush().map_err(|e| IoError::io(tmp, e))?;
    out.get_ref().sync_all().map_err(|e| IoError::io(tmp, e))
}

fn tiff_err(source: tiff::TiffError) -> IoError {
    IoError::tiff(source)
}

fn write_image<W: Write + Seek, T: Sample, K: TiffKind>(
    enc: &mut TiffEncoder<W, K>,
    raster: &Raster<T>,
    options: &GeoTiffOptions,
    layout: &ChunkLayout,
) -> Result<(), IoError> {
    let nodata = options.nodata.or(raster.nodata);
    let mut dir = enc.image_directory().map_err(tiff_err)?;
    let (offsets, counts) = write_chunks(&mut dir, raster, nodata, layout)?;
    let e = tiff_err;
    let to_u32 = |n: usize| u32::try_from(n).map_err(|_| IoError::invalid("raster too large"));
    dir.write_tag(Tag::ImageWidth, to_u32(raster.width())?)
        .map_err(e)?;
    dir.write_tag(Tag::ImageLength, to_u32(raster.height())?)
        .map_err(e)?;
    dir.write_tag(Tag::BitsPerSample, T::BITS).map_err(e)?;
    let compression = if layout.level.is_some() { 8u16 } else { 1 };
    dir.write_tag(Tag::Compression, compression).map_err(e)?;
    dir.write_tag(Tag::PhotometricInterpretation, 1u16)
        .map_err(e)?;
    dir.write_tag(Tag::SamplesPerPixel, 1u16).map_err(e)?;
    dir.write_tag(Tag::PlanarConfiguration, 1u16).map_err(e)?;
    if layout.predictor != 1 {
        dir.write_tag(Tag::Predictor, layout.predictor).map_err(e)?;
    }
    dir.write_tag(Tag::SampleFormat, T::FORMAT).map_err(e)?;
    let offsets: Vec<K::OffsetType> = offsets
        .into_iter()
        .map(K::convert_offset)
        .collect::<Result<_, _>>()
        .map_err(e)?;
    let counts: Vec<K::OffsetType> = counts
        .into_iter()
        .map(K::convert_offset)
        .collect::<Result<_, _>>()
        .map_err(e)?;
    let (off_tag, count_tag) = if layout.tiled {
        dir.write_tag(Tag::TileWidth, to_u32(layout.cw)?)
            .map_err(e)?;
        dir.write_tag(Tag::TileLength, to_u32(layout.ch)?)
            .map_err(e)?;
        (Tag::TileOffsets, Tag::TileByteCounts)
    } else {
        dir.write_tag(Tag::RowsPerStrip, to_u32(layout.ch)?)
            .map_err(e)?;
        (Tag::StripOffsets, Tag::StripByteCounts)
    };
    dir.write_tag(off_tag, K::convert_slice(&offsets))
        .map_err(e)?;
    dir.write_tag(count_tag, K::convert_slice(&counts))
        .map_err(e)?;
    write_georeferencing(&mut dir, raster, options)?;
    if let Some(nd) = nodata {
        dir.write_tag(Tag::GdalNodata, nodata_text(nd).as_str())
            .map_err(e)?;
    }
    if !options.metadata.is_empty() {
        let xml = crate::gdal_metadata::to_xml(&options.metadata);
        dir.write_tag(
            Tag::Unknown(crate::gdal_metadata::GDAL_METADATA_TAG),
            xml.as_str(),
        )
        .map_err(e)?;
    }
    dir.finish().map_err(e)
}

/// GDAL's spelling of a nodata value.
fn nodata_text(v: f64) -> String {
    if v.is_nan() {
        "nan".to_owned()
    } else {
        format!("{v}")
    }
}

/// Writes every chunk and returns their offsets and byte counts. Chunks are encoded
/// [`BATCH`] at a time in parallel and written in order.
fn write_chunks<W: Write + Seek, T: Sample, K: TiffKind>(
    dir: &mut DirectoryEncoder<'_, W, K>,
    raster: &Raster<T>,
    nodata: Option<f64>,
    layout: &ChunkLayout,
) -> Result<(Vec<u64>, Vec<u64>), IoError> {
    let chunks = layout.across(raster.width()) * raster.height().div_ceil(layout.ch);
    let (mut offsets, mut counts) = (Vec::with_capacity(chunks), Vec::with_capacity(chunks));
    for start in (0..chunks).step_by(BATCH) {
        let encoded: Vec<Vec<u8>> = (start..chunks.min(start + BATCH))
            .into_par_iter()
            .map(|i| encode_chunk(raster, i, layout, nodata))
            .collect::<Result<_, _>>()?;
        for bytes in encoded {
            offsets.push(dir.write_data(bytes.as_slice()).map_err(tiff_err)?);
            counts.push(bytes.len() as u64);
        }
    }
    Ok((offsets, counts))
}

/// Buffers each writer thread keeps from chunk to chunk. A fresh compressor (about 270 KB of
/// tables) and a fresh sample buffer per chunk mapped and zeroed new pages every time, seven of
/// every eight page faults of a whole `lstar cost` once its big arrays were prefaulted
/// (BENCHMARKS.md, "Cost surfaces: pages mapped in one call").
#[derive(Default)]
struct Scratch {
    /// The chunk's samples, then their differences.
    raw: Vec<u8>,
    /// The floating-point predictor's byte planes of one row.
    planes: Vec<u8>,
    /// The compressor and its level.
    deflate: Option<(u32, flate2::Compress)>,
}

thread_local! {
    static SCRATCH: std::cell::RefCell<Scratch> = std::cell::RefCell::default();
}

/// Chunk `i` (row-major over the chunk grid) as stored: samples, predictor, DEFLATE.
fn encode_chunk<T: Sample>(
    raster: &Raster<T>,
    i: usize,
    layout: &ChunkLayout,
    nodata: Option<f64>,
) -> Result<Vec<u8>, IoError> {
    SCRATCH.with_borrow_mut(|scratch| encode_chunk_in(raster, i, layout, nodata, scratch))
}

/// [`encode_chunk`] with the thread's buffers.
fn encode_chunk_in<T: Sample>(
    raster: &Raster<T>,
    i: usize,
    layout: &ChunkLayout,
    nodata: Option<f64>,
    scratch: &mut Scratch,
) -> Result<Vec<u8>, IoError> {
    let across = layout.across(raster.width());
    let (x0, y0) = ((i % across) * layout.cw, (i / across) * layout.ch);
    let bps = usize::from(T::BITS / 8);
    let raw = &mut scratch.raw;
    raw.clear();
    raw.reserve(layout.cw * layout.ch * bps);
    chunk_bytes(raster, (x0, y0), layout, nodata, raw);
    let row = layout.cw * bps;
    match layout.predictor {
        2 => raw
            .chunks_exact_mut(row)
            .for_each(|r| horizontal_difference(r, bps)),
        3 => {
            scratch.planes.resize(row, 0);
            for r in raw.chunks_exact_mut(row) {
                floating_point_difference(r, bps, &mut scratch.planes);
            }
        }
        _ => {}
    }
    match layout.level {
        Some(level) => {
            let z = match &mut scratch.deflate {
                Some((kept, z)) if *kept == level => z,
                slot => &mut slot.insert((level, compressor(level))).1,
            };
            zlib(raw, z)
        }
        // Handed over whole: the next chunk allocates its own.
        None => Ok(std::mem::take(raw)),
    }
}

/// The samples of the chunk at (`x0`, `y0`). Tiles are padded to full size (with the nodata
/// zeros); the last strip holds just its rows.
fn chunk_bytes<T: Sample>(
    raster: &Raster<T>,
    (x0, y0): (usize, usize),
    layout: &ChunkLayout,
    nodata: Option<f64>,
    out: &mut Vec<u8>,
) {
    let (w, h) = (raster.width(), raster.height());
    let rows = if layout.tiled {
        layout.ch
    } else {
        layout.ch.min(h - y0)
    };
    let data = raster.data();
    // Padding cells are never read; zeros.
    let pad = vec![0u8; usize::from(T::BITS / 8)];
    for r in 0..rows {
        let y = y0 + r;
        let used = if y < h { layout.cw.min(w - x0) } else { 0 };
        if used > 0 {
            T::push_row(&data[y * w + x0..][..used], nodata, out);
        }
        for _ in used..layout.cw {
            out.extend_from_slice(&pad);
        }
    }
}

/// TIFF predictor 2 over one row of `bps`-byte unsigned samples in the machine's byte order:
/// each sample becomes itself minus the one before it (wrapping).
fn horizontal_difference(row: &mut [u8], bps: usize) {
    let load = |s: &[u8]| {
        let mut word = [0u8; 8];
        if cfg!(target_endian = "little") {
            word[..bps].copy_from_slice(s);
            u64::from_le_bytes(word)
        } else {
            word[8 - bps..].copy_from_slice(s);
            u64::from_be_bytes(word)
        }
    };
    let mut prev = 0u64;
    for sample in row.chunks_exact_mut(bps) {
        let value = load(sample);
        let delta = value.wrapping_sub(prev);
        prev = value;
        if cfg!(target_endian = "little") {
            sample.copy_from_slice(&delta.to_le_bytes()[..bps]);
        } else {
            sample.copy_from_slice(&delta.to_be_bytes()[8 - bps..]);
        }
    }
}

/// TIFF predictor 3 over one row of `bps`-byte floats in the machine's byte order: byte `b`
/// (0 the most significant) of sample `k` goes to `b × n + k`, then each byte becomes itself
/// minus the one before it. `planes` is scratch space of the row's length.
fn floating_point_difference(row: &mut [u8], bps: usize, planes: &mut [u8]) {
    match bps {
        4 => byte_planes::<4>(row, planes),
        8 => byte_planes::<8>(row, planes),
        _ => byte_planes_of(row, bps, planes),
    }
    let Some((&first, _)) = planes.split_first() else {
        return;
    };
    // Each byte less the one before it, from the planes: no carried value, so it vectorises.
    row[0] = first;
    for ((out, &byte), &before) in row[1..].iter_mut().zip(&planes[1..]).zip(&planes[..]) {
        *out = byte.wrapping_sub(before);
    }
}

/// [`byte_planes`] for a sample size known only at run time.
fn byte_planes_of(row: &[u8], bps: usize, planes: &mut [u8]) {
    let n = row.len() / bps;
    for (k, sample) in row.chunks_exact(bps).enumerate() {
        for (b, &byte) in sample.iter().enumerate() {
            let significance = if cfg!(target_endian = "little") {
                bps - 1 - b
            } else {
                b
            };
            planes[significance * n + k] = byte;
        }
    }
}

/// The byte planes of a row of `BPS`-byte samples, most significant plane first.
fn byte_planes<const BPS: usize>(row: &[u8], planes: &mut [u8]) {
    debug_assert!(row.len() % BPS == 0 && planes.len() == row.len());
    let n = row.len() / BPS;
    if n == 0 {
        return;
    }
    for (significance, plane) in planes.chunks_exact_mut(n).enumerate() {
        let byte = if cfg!(target_endian = "little") {
            BPS - 1 - significance
        } else {
            significance
        };
        for (p, sample) in plane.iter_mut().zip(row.chunks_exact(BPS)) {
            *p = sample[byte];
        }
    }
}

/// `raw` as one zlib stream from `z`, reset first (the same bytes as a fresh compressor's).
fn zlib(raw: &[u8], z: &mut flate2::Compress) -> Result<Vec<u8>, IoError> {
    use flate2::{FlushCompress, Status};
    z.reset();
    let mut out = Vec::with_capacity(raw.len() / 2 + 64);
    // All input first, then the end, as a streaming encoder gives them: the same bytes.
    let mut flush = FlushCompress::None;
    loop {
        let read = usize::try_from(z.total_in()).unwrap_or(raw.len());
        if read == raw.len() {
            flush = FlushCompress::Finish;
        }
        let status = z
            .compress_vec(&raw[read..], &mut out, flush)
            .map_err(|e| IoError::invalid(format!("deflate: {e}")))?;
        if status == Status::StreamEnd {
            return Ok(out);
        }
        // Out of room: the data did not shrink enough.
        out.reserve(out.capacity().max(4096));
    }
}

/// A zlib-wrapped DEFLATE compressor at `level`.
fn compressor(level: u32) -> flate2::Compress {
    flate2::Compress::new(flate2::Compression::new(level), true)
}

/// `ModelPixelScale` + `ModelTiepoint` for a north-up transform, `ModelTransformation`
/// otherwise, then the GeoKeys.
fn write_georeferencing<W: Write + Seek, T, K: TiffKind>(
    dir: &mut DirectoryEncoder<'_, W, K>,
    raster: &Raster<T>,
    options: &GeoTiffOptions,
) -> Result<(), IoError> {
    let keys = options
        .geokeys
        .clone()
        .or_else(|| GeoKeys::from_crs(&raster.crs));
    let gt: GeoTransform = raster.geotransform;
    // The reader moves a PixelIsPoint tie point half a cell up-left; move it back.
    let half = if keys.as_ref().is_some_and(GeoKeys::pixel_is_point) {
        0.5
    } else {
        0.0
    };
    let (x0, y0) = (
        gt.origin_x + half * gt.pixel_x,
        gt.origin_y + half * gt.pixel_y,
    );
    let e = tiff_err;
    if gt.pixel_y < 0.0 {
        dir.write_tag(Tag::ModelPixelScaleTag, &[gt.pixel_x, -gt.pixel_y, 0.0][..])
            .map_err(e)?;
        dir.write_tag(Tag::ModelTiepointTag, &[0.0, 0.0, 0.0, x0, y0, 0.0][..])
            .map_err(e)?;
    } else {
        let m = [
            gt.pixel_x, 0.0, 0.0, x0, 0.0, gt.pixel_y, 0.0, y0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
            1.0,
        ];
        dir.write_tag(Tag::ModelTransformationTag, &m[..])
            .map_err(e)?;
    }
    if let Some(k) = keys {
        dir.write_tag(Tag::GeoKeyDirectoryTag, k.directory.as_slice())
            .map_err(e)?;
        if !k.doubles.is_empty() {
            dir.write_tag(Tag::GeoDoubleParamsTag, k.doubles.as_slice())
                .map_err(e)?;
        }
        if let Some(a) = &k.ascii {
            dir.write_tag(Tag::GeoAsciiParamsTag, a.as_str())
                .map_err(e)?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod predictor_tests {
    use lstar_core::rng::SplitMix64;

    use super::{byte_planes, byte_planes_of, floating_point_difference};

    /// The planes of the 4- and 8-byte specialisations equal the run-time loop's, and the
    /// differences undo to them, on random rows of every length up to 300 samples.
    #[test]
    fn byte_planes_match_the_generic_loop() {
        let mut rng = SplitMix64::new(0x9E37);
        for bps in [4usize, 8] {
            for n in 0..300 {
                #[allow(clippy::cast_possible_truncation)] // a byte
                let row: Vec<u8> = (0..n * bps).map(|_| rng.below(256) as u8).collect();
                let (mut want, mut got) = (vec![0u8; row.len()], vec![0u8; row.len()]);
                byte_planes_of(&row, bps, &mut want);
                match bps {
                    4 => byte_planes::<4>(&row, &mut got),
                    _ => byte_planes::<8>(&row, &mut got),
                }
                assert_eq!(got, want, "{bps}-byte samples, {n} of them");
                let mut diff = row.clone();
                floating_point_difference(&mut diff, bps, &mut got);
                let mut sum = 0u8;
                let undone: Vec<u8> = diff
                    .iter()
                    .map(|&d| {
                        sum = sum.wrapping_add(d);
                        sum
                    })
                    .collect();
                assert_eq!(undone, want, "differences of {n} samples");
            }
        }
    }
}
