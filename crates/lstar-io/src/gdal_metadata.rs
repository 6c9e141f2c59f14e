//! GDAL dataset metadata: the `GDAL_METADATA` TIFF tag (42112), an XML list of
//! `<Item name="KEY">value</Item>` that `gdalinfo` prints under "Metadata" and rasterio returns
//! from `tags()`. The cost surfaces say in it which way their costs run.
//!
//! # Example
//! ```
//! use lstar_io::gdal_metadata::{from_xml, to_xml};
//!
//! let items = vec![("LSTAR_TRAVEL".to_owned(), "to_source".to_owned())];
//! let xml = to_xml(&items);
//! assert_eq!(xml, "<GDALMetadata>\n  <Item name=\"LSTAR_TRAVEL\">to_source</Item>\n</GDALMetadata>");
//! assert_eq!(from_xml(&xml), items);
//! ```

use std::fmt::Write as _;
use std::fs::File;
use std::path::Path;

use tiff::tags::Tag;

use crate::IoError;

/// The TIFF tag GDAL keeps its metadata in.
pub const GDAL_METADATA_TAG: u16 = 42112;

/// The item of a cost raster saying which way its costs run: [`travel_name`].
pub const TRAVEL_KEY: &str = "LSTAR_TRAVEL";

/// The value of [`TRAVEL_KEY`]: `to_source` for costs of travelling to the sources, else
/// `from_source`.
#[must_use]
pub fn travel_name(toward: bool) -> &'static str {
    if toward {
        "to_source"
    } else {
        "from_source"
    }
}

/// The item of a cost raster naming the unit of its costs (`s`, `J`, `cost`, …).
pub const UNIT_KEY: &str = "LSTAR_COST_UNIT";

/// The items of an accumulated-cost raster: which way its costs run ([`TRAVEL_KEY`]) and
/// their unit ([`UNIT_KEY`]).
///
/// ```
/// use lstar_io::gdal_metadata::surface_items;
///
/// let items = surface_items(true, "s");
/// assert_eq!(items[0], ("LSTAR_TRAVEL".to_owned(), "to_source".to_owned()));
/// assert_eq!(items[1], ("LSTAR_COST_UNIT".to_owned(), "s".to_owned()));
/// ```
#[must_use]
pub fn surface_items(toward: bool, unit: &str) -> Vec<(String, String)> {
    vec![
        (TRAVEL_KEY.to_owned(), travel_name(toward).to_owned()),
        (UNIT_KEY.to_owned(), unit.to_owned()),
    ]
}

/// The XML of dataset-level `items`, as GDAL writes it.
#[must_use]
pub fn to_xml(items: &[(String, String)]) -> String {
    let mut xml = String::from("<GDALMetadata>\n");
    for (key, value) in items {
        // Writing to a String cannot fail.
        let _ = writeln!(
            xml,
            "  <Item name=\"{}\">{}</Item>",
            escape(key),
            escape(value)
        );
    }
    xml.push_str("</GDALMetadata>");
    xml
}

/// The dataset-level items of a `GDAL_METADATA` XML in the default domain (items of one band,
/// with a `sample` attribute, and of other domains are left out); text that is not such a
/// document gives none.
#[must_use]
pub fn from_xml(xml: &str) -> Vec<(String, String)> {
    let Ok(doc) = roxmltree::Document::parse(xml) else {
        return Vec::new();
    };
    doc.root_element()
        .children()
        .filter(|n| n.has_tag_name("Item"))
        .filter(|n| n.attribute("sample").is_none())
        .filter(|n| n.attribute("domain").is_none_or(str::is_empty))
        .filter_map(|n| {
            let name = n.attribute("name")?;
            Some((name.to_owned(), n.text().unwrap_or("").to_owned()))
        })
        .collect()
}

/// The dataset-level metadata items of the TIFF at `path` (none without the tag).
///
/// # Errors
/// [`IoErrorKind::Io`](crate::IoErrorKind::Io) or
/// [`IoErrorKind::Tiff`](crate::IoErrorKind::Tiff) naming `path`.
pub fn read(path: &Path) -> Result<Vec<(String, String)>, IoError> {
    let file = File::open(path).map_err(|e| IoError::io(path, e))?;
    let tiff = |source| IoError::tiff(source).with_path(path);
    let mut dec = tiff::decoder::Decoder::new(std::io::BufReader::new(file)).map_err(tiff)?;
    match dec
        .find_tag(Tag::Unknown(GDAL_METADATA_TAG))
        .map_err(tiff)?
    {
        Some(value) => Ok(from_xml(&value.into_string().map_err(tiff)?)),
        None => Ok(Vec::new()),
    }
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn band_items_and_other_domains_are_left_out() {
        let xml = "<GDALMetadata>\n  <Item name=\"A\">1 &amp; 2</Item>\n  \
                   <Item name=\"C\" domain=\"IMAGE_STRUCTURE\">x</Item>\n  \
                   <Item name=\"STATISTICS_MEAN\" sample=\"0\">3.5</Item>\n  \
                   <Item role=\"r\" name=\"B\">&lt;b&gt;</Item>\n</GDALMetadata>";
        assert_eq!(
            from_xml(xml),
            vec![
                ("A".to_owned(), "1 & 2".to_owned()),
                ("B".to_owned(), "<b>".to_owned())
            ]
        );
        assert!(from_xml("not xml <Item").is_empty());
    }

    #[test]
    fn escaped_text_round_trips() {
        let items = vec![("K&\"<>".to_owned(), "a < b & \"c\"".to_owned())];
        assert_eq!(from_xml(&to_xml(&items)), items);
    }
}
