//! Rasters of sources, as GRASS r.cost's `start_raster`: on the DEM's grid, every cell whose
//! value is neither 0 nor nodata (NaN) is a source, and its value is its zone, which an
//! allocation gives each cell instead of the number of its nearest source.
//!
//! ```
//! use lstar_terrain::source_raster::{marked_cells, relabel, zone_of};
//!
//! // A 3 x 2 raster: zone 7 at (1, 0), zone 3 at (2, 1), NaN (nodata) at (0, 1).
//! let values = [0.0, 7.0, 0.0, f64::NAN, 0.0, 3.0];
//! let marked = marked_cells(values, 3);
//! let cells: Vec<_> = marked.iter().map(|m| m.cell).collect();
//! assert_eq!(cells, [(1, 0), (2, 1)]);
//! let zones: Vec<u32> = marked.iter().map(|m| zone_of(m.value).unwrap()).collect();
//! // An allocation by source number (0: not reached) becomes one by zone.
//! let mut allocation = vec![1, 1, 2, 0, 2, 2];
//! relabel(&mut allocation, &zones);
//! assert_eq!(allocation, [7, 7, 3, 0, 3, 3]);
//! ```

use std::fmt;

use crate::move_cost::MoveCost;
use crate::space::TerrainSpace;

/// A source cell of a raster of sources.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MarkedCell {
    /// Column and row.
    pub cell: (usize, usize),
    /// The cell's value: its zone.
    pub value: f64,
}

/// The source cells of a raster of sources given as row-major `values`, `width` cells wide:
/// those whose value is neither 0 nor NaN (nodata), in row-major order.
pub fn marked_cells(values: impl IntoIterator<Item = f64>, width: usize) -> Vec<MarkedCell> {
    values
        .into_iter()
        .enumerate()
        .filter(|&(_, v)| v != 0.0 && !v.is_nan())
        .map(|(i, value)| MarkedCell {
            cell: (i % width.max(1), i / width.max(1)),
            value,
        })
        .collect()
}

/// The zone a source cell's value names: a whole number from 1 to `u32::MAX` (an allocation
/// raster's band is uint32, 0 meaning "not reached"); `None` for any other value.
#[must_use]
pub fn zone_of(value: f64) -> Option<u32> {
    if value.fract() == 0.0 && (1.0..=f64::from(u32::MAX)).contains(&value) {
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let zone = value as u32;
        Some(zone)
    } else {
        None
    }
}

/// What [`zone_of`] expects, for messages about a value that is no zone.
pub const ZONE_EXPECTED: &str = "a whole number from 1 to 4294967295";

/// Turns an allocation by 1-based source number (0: not reached) into one by zone, `zones`
/// holding the zone of each source in order.
///
/// # Panics
/// A number beyond `zones`.
pub fn relabel(allocation: &mut [u32], zones: &[u32]) {
    for a in allocation.iter_mut().filter(|a| **a > 0) {
        *a = zones[*a as usize - 1];
    }
}

/// Removes, in one pass, the items for which `unwanted` gives a key; how many went and the
/// first one's key (`None`: none went).
pub fn drop_where<T, K>(
    items: &mut Vec<T>,
    unwanted: impl Fn(&T) -> Option<K>,
) -> Option<(usize, K)> {
    let (mut dropped, mut first) = (0, None);
    items.retain(|item| match unwanted(item) {
        Some(key) => {
            dropped += 1;
            first.get_or_insert(key);
            false
        }
        None => true,
    });
    first.map(|key| (dropped, key))
}

/// Source cells of a raster that were dropped because they are obstacles of the space.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Skipped {
    /// How many were dropped.
    pub count: usize,
    /// How many source cells the raster had.
    pub of: usize,
    /// The first dropped, in row-major order.
    pub first: (usize, usize),
}

impl Skipped {
    /// Whether every source cell was dropped, which leaves nothing to search from.
    #[must_use]
    pub fn all(&self) -> bool {
        self.count == self.of
    }
}

impl fmt::Display for Skipped {
    /// "all its N source cells are obstacles …, the first at cell (c, r)", or "K of its N …
    /// start nothing; the first at …": the words after the raster's name.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let what = "obstacles (nodata, masked or a barrier)";
        let (c, r) = self.first;
        if self.all() {
            write!(
                f,
                "all its {} source cells are {what}, the first at cell ({c}, {r})",
                self.count
            )
        } else {
            write!(
                f,
                "{} of its {} source cells are {what} and start nothing; the first at cell \
                 ({c}, {r})",
                self.count, self.of
            )
        }
    }
}

/// Drops the source cells of a raster that are obstacles of `space` (nodata, masked or a
/// barrier): a road network burnt into a raster often crosses a hole or a barrier, and such a
/// cell starts no path. `cell` gives an item's cell when it came from the raster (`None`: an
/// item given one by one, kept for [`source_nodes`](crate::source_nodes) to refuse, as its
/// user named it); `of` is how many the raster had.
pub fn drop_blocked<C: MoveCost, T>(
    space: &TerrainSpace<'_, C>,
    items: &mut Vec<T>,
    of: usize,
    cell: impl Fn(&T) -> Option<(usize, usize)>,
) -> Option<Skipped> {
    let blocked = |item: &T| {
        let (c, r) = cell(item)?;
        let node = space.node(c, r)?;
        (!space.is_free_node(node)).then_some((c, r))
    };
    drop_where(items, blocked).map(|(count, first)| Skipped { count, of, first })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zones_are_whole_numbers_within_u32() {
        assert_eq!(zone_of(1.0), Some(1));
        assert_eq!(zone_of(f64::from(u32::MAX)), Some(u32::MAX));
        for bad in [0.0, -1.0, 0.5, 4_294_967_296.0, f64::INFINITY, f64::NAN] {
            assert_eq!(zone_of(bad), None, "{bad}");
        }
    }

    #[test]
    fn drop_where_counts_and_names_the_first() {
        let mut items = vec![1, 2, 3, 4, 6];
        assert_eq!(
            drop_where(&mut items, |&i| (i % 2 == 0).then_some(i)),
            Some((3, 2))
        );
        assert_eq!(items, [1, 3]);
        assert_eq!(drop_where(&mut items, |_| None::<()>), None);
    }

    #[test]
    fn skipped_says_how_many_and_the_first() {
        let some = Skipped {
            count: 2,
            of: 5,
            first: (5, 0),
        };
        assert_eq!(
            some.to_string(),
            "2 of its 5 source cells are obstacles (nodata, masked or a barrier) and start \
             nothing; the first at cell (5, 0)"
        );
        let all = Skipped {
            count: 2,
            of: 2,
            ..some
        };
        assert!(all
            .to_string()
            .starts_with("all its 2 source cells are obstacles"));
    }
}
