//! Which moves a cell has, and when a move may pass beside an obstacle.

/// The moves from a cell: 4, 8 or 16 neighbours.
///
/// Offsets are `(dcol, drow)` with rows growing southwards. The order is fixed and is the order of
/// the direction index used throughout the crate: the 4 orthogonal moves, then the 4 diagonals,
/// then the 8 knight moves.
///
/// ```
/// use lstar_terrain::Neighbourhood;
///
/// assert_eq!(Neighbourhood::Eight.offsets().len(), 8);
/// assert!(Neighbourhood::Sixteen.offsets().contains(&(2, 1)));
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Neighbourhood {
    /// East, south, west, north.
    Four,
    /// Plus the four diagonals (the Moving AI "octile" grid).
    #[default]
    Eight,
    /// Plus the eight knight moves (±1, ±2) and (±2, ±1).
    Sixteen,
}

/// All sixteen offsets in direction order.
pub(crate) const OFFSETS: [(i32, i32); 16] = [
    (1, 0),
    (0, 1),
    (-1, 0),
    (0, -1),
    (1, 1),
    (-1, 1),
    (-1, -1),
    (1, -1),
    (2, 1),
    (1, 2),
    (-1, 2),
    (-2, 1),
    (-2, -1),
    (-1, -2),
    (1, -2),
    (2, -1),
];

impl Neighbourhood {
    /// The `(dcol, drow)` offsets of the moves, in direction order.
    #[must_use]
    pub fn offsets(self) -> &'static [(i32, i32)] {
        &OFFSETS[..self.len()]
    }

    /// Number of moves: 4, 8 or 16.
    #[must_use]
    pub fn len(self) -> usize {
        match self {
            Self::Four => 4,
            Self::Eight => 8,
            Self::Sixteen => 16,
        }
    }

    /// Always false.
    #[must_use]
    pub fn is_empty(self) -> bool {
        false
    }

    /// The number of neighbours, or `None` for anything but 4, 8 and 16.
    #[must_use]
    pub fn from_count(n: usize) -> Option<Self> {
        match n {
            4 => Some(Self::Four),
            8 => Some(Self::Eight),
            16 => Some(Self::Sixteen),
            _ => None,
        }
    }
}

/// When a diagonal or knight move may pass beside obstacles.
///
/// Each non-orthogonal move passes over two *side cells*:
/// - a diagonal `(dc, dr)` passes between `(c + dc, r)` and `(c, r + dr)`, the two orthogonal
///   cells beside it;
/// - a knight move `(±2, dr)` passes over `(c ± 1, r)` and `(c ± 1, r + dr)`, and a knight move
///   `(dc, ±2)` over `(c, r ± 1)` and `(c + dc, r ± 1)`: the two cells the straight segment
///   between the cell centres crosses. The Moving AI benchmarks do not define 16-neighbour moves;
///   this rule is ours.
///
/// Only obstacles (nodata, masked, too rough) count here; a free side cell that is too steep to
/// enter does not block a move past it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Corners {
    /// Both side cells must be free: the Moving AI rule, and the default.
    #[default]
    NoCutting,
    /// At least one side cell must be free: a move may cut a corner but not squeeze between two
    /// obstacles.
    AllowCutting,
    /// Side cells are ignored; only the target must be free.
    Ignore,
}

/// The two side cells of direction `d` as offsets from the source cell, if it has any.
pub(crate) fn side_cells(d: usize) -> Option<[(i32, i32); 2]> {
    let (dc, dr) = OFFSETS[d];
    match (dc.abs(), dr.abs()) {
        (1, 1) => Some([(dc, 0), (0, dr)]),
        (2, 1) => Some([(dc / 2, 0), (dc / 2, dr)]),
        (1, 2) => Some([(0, dr / 2), (dc, dr / 2)]),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offsets_are_distinct_and_classified() {
        for (i, a) in OFFSETS.iter().enumerate() {
            for b in &OFFSETS[i + 1..] {
                assert_ne!(a, b);
            }
        }
        assert!(side_cells(0).is_none());
        assert_eq!(side_cells(4), Some([(1, 0), (0, 1)]));
        assert_eq!(side_cells(8), Some([(1, 0), (1, 1)]));
        assert_eq!(side_cells(13), Some([(0, -1), (-1, -1)]));
        for (d, &(dc, dr)) in OFFSETS.iter().enumerate().skip(4) {
            // Side cells lie strictly between the source and the target.
            for (sc, sr) in side_cells(d).unwrap() {
                assert!(sc.abs() <= dc.abs() && sr.abs() <= dr.abs());
                assert!(sc * dc >= 0 && sr * dr >= 0);
                assert!((sc, sr) != (0, 0) && (sc, sr) != (dc, dr));
            }
        }
    }
}
