//! The raster formats: one table that [`read_raster`](crate::read_raster), the unknown-format
//! error and the CLI's `--format` all read.

use std::path::Path;

use lstar_terrain::Raster;

use crate::{asc, geotiff, hgt, movingai, npy, pngheight, IoError, ReadOptions};

/// A raster file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Format {
    /// Moving AI `.map` grid: passable cells read as 0.0, blocked as NaN.
    MovingAi,
    /// ESRI ASCII grid (`.asc`), with an optional `.prj` beside it.
    EsriAscii,
    /// GeoTIFF (`.tif`, `.tiff`).
    GeoTiff,
    /// SRTM `.hgt` tile.
    Hgt,
    /// NumPy `.npy` 2-D array.
    Npy,
    /// PNG grayscale heightmap.
    Png,
}

/// One row of [`FORMATS`].
#[derive(Clone, Copy, Debug)]
pub struct FormatInfo {
    /// The format.
    pub format: Format,
    /// Its short name, as `--format` takes it.
    pub name: &'static str,
    /// Its file extensions (lower case, without the dot).
    pub extensions: &'static [&'static str],
    /// What it is, for help texts.
    pub description: &'static str,
    /// Its reader.
    pub read: fn(&Path, &ReadOptions) -> Result<Raster<f32>, IoError>,
}

/// Every format lstar reads.
pub const FORMATS: &[FormatInfo] = &[
    FormatInfo {
        format: Format::MovingAi,
        name: "map",
        extensions: &["map"],
        description: "Moving AI grid",
        read: movingai::read,
    },
    FormatInfo {
        format: Format::EsriAscii,
        name: "asc",
        extensions: &["asc"],
        description: "ESRI ASCII grid (+ .prj)",
        read: asc::read,
    },
    FormatInfo {
        format: Format::GeoTiff,
        name: "tif",
        extensions: &["tif", "tiff"],
        description: "GeoTIFF",
        read: geotiff::read,
    },
    FormatInfo {
        format: Format::Hgt,
        name: "hgt",
        extensions: &["hgt"],
        description: "SRTM tile",
        read: hgt::read,
    },
    FormatInfo {
        format: Format::Npy,
        name: "npy",
        extensions: &["npy"],
        description: "NumPy 2-D array",
        read: npy::read,
    },
    FormatInfo {
        format: Format::Png,
        name: "png",
        extensions: &["png"],
        description: "PNG grayscale heightmap",
        read: pngheight::read,
    },
];

impl Format {
    /// The format named by a path's extension (case-insensitive), if any.
    ///
    /// ```
    /// use lstar_io::Format;
    /// assert_eq!(Format::from_path("dem/N44W072.HGT".as_ref()), Some(Format::Hgt));
    /// assert_eq!(Format::from_path("a.tiff".as_ref()), Some(Format::GeoTiff));
    /// assert_eq!(Format::from_path("a.txt".as_ref()), None);
    /// ```
    #[must_use]
    pub fn from_path(path: &Path) -> Option<Self> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        FORMATS
            .iter()
            .find(|f| f.extensions.contains(&ext.as_str()))
            .map(|f| f.format)
    }

    /// The format of a short name (`tif`, `asc`, …, see [`FORMATS`]).
    ///
    /// ```
    /// assert_eq!(lstar_io::Format::from_name("asc"), Some(lstar_io::Format::EsriAscii));
    /// ```
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        FORMATS.iter().find(|f| f.name == name).map(|f| f.format)
    }

    /// Its row of [`FORMATS`].
    #[must_use]
    pub fn info(self) -> &'static FormatInfo {
        FORMATS
            .iter()
            .find(|f| f.format == self)
            .unwrap_or(&FORMATS[0])
    }
}

/// The known extensions, for messages: `.map .asc .tif .tiff …`.
#[must_use]
pub fn known_extensions() -> String {
    FORMATS
        .iter()
        .flat_map(|f| f.extensions)
        .map(|e| format!(".{e}"))
        .collect::<Vec<_>>()
        .join(" ")
}
