//! Cost surfaces: accumulated cost from many sources, backlinks, allocation and corridors, each
//! a plain raster aligned with the DEM (row-major, one value per cell).
//!
//! # Backlink codes
//! One byte per cell, the move taken to reach the cell:
//!
//! | code | meaning |
//! |---|---|
//! | 0 | a source |
//! | 1–16 | reached by move `code − 1` of [`Neighbourhood::offsets`](crate::Neighbourhood::offsets) order (`(dcol, drow)`, rows growing southwards): 1 E, 2 S, 3 W, 4 N, 5 SE, 6 SW, 7 NW, 8 NE, 9–16 the knight moves `(2,1) (1,2) (−1,2) (−2,1) (−2,−1) (−1,−2) (1,−2) (2,−1)` |
//! | 255 | not reached (unreachable, or beyond the cost limit) |
//!
//! The cell a code points back to is `(col − dcol, row − drow)`. The table does not depend on
//! the neighbourhood, so a backlink raster can be walked without knowing it.
//!
//! On a surface of travel *to* the sources ([`CostSurface::compute_toward`]) the search runs
//! over reversed moves, so a code is the move from the cell's successor into it: the cell it
//! points back to is the next one on the way to the destination, and walking the codes from a
//! cell follows its path in travel order.
//!
//! The search writes these codes itself ([`lstar_core::MoveCodes`], one byte per cell) when
//! the raster is at least 5 cells wide, so that every move has its own id difference; narrower
//! rasters keep the parents' ids and convert them.

use std::borrow::Cow;

use lstar_core::{CostField, Field, FieldError, MoveCodes, NodeId, Reversed, NO_PARENT};

use crate::move_cost::MoveCost;
use crate::neighbourhood::OFFSETS;
use crate::space::TerrainSpace;

/// The backlink code of a source.
pub const BACKLINK_SOURCE: u8 = 0;
/// The backlink code of a cell that was not reached.
pub const BACKLINK_NONE: u8 = 255;
// The search writes these codes itself.
const _: () =
    assert!(BACKLINK_SOURCE == lstar_core::CODE_SOURCE && BACKLINK_NONE == lstar_core::CODE_NONE);

/// Why a surface could not be computed or walked. Sources are numbered from 1 in the order given.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SurfaceError {
    /// No source was given.
    #[error("no source given")]
    NoSource,
    /// A source lies outside the raster.
    #[error("source {number} ({col}, {row}) is outside the {width} x {height} raster")]
    OutsideRaster {
        /// 1-based source number.
        number: usize,
        /// Column.
        col: i64,
        /// Row.
        row: i64,
        /// Raster width.
        width: usize,
        /// Raster height.
        height: usize,
    },
    /// A source is an obstacle (nodata or masked).
    #[error("source {number} ({col}, {row}) is an obstacle (nodata or masked)")]
    OnObstacle {
        /// 1-based source number.
        number: usize,
        /// Column.
        col: usize,
        /// Row.
        row: usize,
    },
    /// Two sources are the same cell.
    #[error("sources {first} and {second} are the same cell ({col}, {row})")]
    Duplicate {
        /// 1-based number of the first.
        first: usize,
        /// 1-based number of the second.
        second: usize,
        /// Column.
        col: usize,
        /// Row.
        row: usize,
    },
    /// The search refused to start.
    #[error("{0}")]
    Search(FieldError),
    /// A backlink raster does not describe a path from this cell.
    #[error("backlinks: {0}")]
    Backlinks(String),
}

/// An accumulated-cost surface and what the search kept per cell.
#[derive(Clone, Debug)]
pub struct CostSurface {
    width: usize,
    height: usize,
    field: Field,
    sources: Vec<NodeId>,
    toward: bool,
}

/// Checks sources given as `(col, row)` (signed, so that negatives can be reported) and turns
/// them into node ids.
///
/// # Errors
/// [`SurfaceError`] naming the first bad source.
pub fn source_nodes<C: MoveCost>(
    space: &TerrainSpace<'_, C>,
    cells: &[(i64, i64)],
) -> Result<Vec<NodeId>, SurfaceError> {
    if cells.is_empty() {
        return Err(SurfaceError::NoSource);
    }
    let (width, height) = (space.width(), space.height());
    let mut nodes: Vec<NodeId> = Vec::with_capacity(cells.len());
    // The first number of each node, so that a raster of many sources is checked in one pass.
    let mut seen = std::collections::HashMap::with_capacity(cells.len());
    for (i, &(col, row)) in cells.iter().enumerate() {
        let number = i + 1;
        let inside = usize::try_from(col).ok().zip(usize::try_from(row).ok());
        let Some(node) = inside.and_then(|(c, r)| space.node(c, r)) else {
            return Err(SurfaceError::OutsideRaster {
                number,
                col,
                row,
                width,
                height,
            });
        };
        let (c, r) = space.cell(node);
        if !space.is_free_node(node) {
            return Err(SurfaceError::OnObstacle {
                number,
                col: c,
                row: r,
            });
        }
        if let Some(&first) = seen.get(&node) {
            return Err(SurfaceError::Duplicate {
                first,
                second: number,
                col: c,
                row: r,
            });
        }
        seen.insert(node, number);
        nodes.push(node);
    }
    Ok(nodes)
}

impl CostSurface {
    /// Accumulated cost from `sources` (checked with [`source_nodes`]) with the search `search`.
    ///
    /// # Example
    /// ```
    /// use lstar_core::CostField;
    /// use lstar_terrain::{CostModel, CostSurface, Neighbourhood, Raster, TerrainSpace};
    ///
    /// let dem = Raster::new(4, 1, vec![0.0f32; 4]).unwrap();
    /// let space = TerrainSpace::new(&dem, Neighbourhood::Eight, CostModel::distance()).unwrap();
    /// let surface = CostSurface::compute(&space, &[(0, 0), (3, 0)], &CostField::new()).unwrap();
    /// assert_eq!(surface.cost(), &[0.0, 1.0, 1.0, 0.0]);
    /// assert_eq!(surface.allocation(), vec![1, 1, 2, 2]);
    /// assert_eq!(surface.backlinks(), vec![0, 1, 3, 0]); // east from source 1, west from 2
    /// assert_eq!(surface.walk(1, 0).unwrap(), vec![(0, 0), (1, 0)]);
    /// ```
    ///
    /// # Errors
    /// [`SurfaceError`] for bad sources or a search that cannot start.
    pub fn compute<C: MoveCost>(
        space: &TerrainSpace<'_, C>,
        sources: &[(i64, i64)],
        search: &CostField,
    ) -> Result<Self, SurfaceError> {
        let nodes = source_nodes(space, sources)?;
        let field = links_as_codes(search, space.width())
            .run(space, &nodes)
            .map_err(SurfaceError::Search)?;
        Ok(Self::from_field(space, field, nodes))
    }

    /// The cost of travelling from every cell to the nearest of `destinations` (checked as
    /// sources), over reversed moves: what direction-dependent models (climbing ≠ descending)
    /// need for "cost to reach B", `ArcGIS`'s *travel to source*. The backlink of a cell then
    /// points to the next cell on its way to a destination, the allocation names the
    /// destination reached, and [`CostSurface::walk`] returns the path in travel order, from
    /// the cell to its destination.
    ///
    /// # Example
    /// ```
    /// use lstar_core::CostField;
    /// use lstar_terrain::{CostModel, CostSurface, Neighbourhood, Raster, TerrainSpace};
    ///
    /// // A ramp rising eastwards, climbing weighs 2: reaching the top costs more than leaving it.
    /// let dem = Raster::new(3, 1, vec![0.0f32, 0.5, 1.0]).unwrap();
    /// let model = CostModel::slope_rule().with_up_weight(2.0).unwrap();
    /// let space = TerrainSpace::new(&dem, Neighbourhood::Eight, model).unwrap();
    /// let to_top = CostSurface::compute_toward(&space, &[(2, 0)], &CostField::new()).unwrap();
    /// let from_top = CostSurface::compute(&space, &[(2, 0)], &CostField::new()).unwrap();
    /// assert_eq!(to_top.cost()[0], 4.0); // two moves of length 1 climbing 0.5: 2·(1 + 2·0.5)
    /// assert_eq!(from_top.cost()[0], 2.0);
    /// assert_eq!(to_top.walk(0, 0).unwrap(), vec![(0, 0), (1, 0), (2, 0)]);
    /// ```
    ///
    /// # Errors
    /// As [`CostSurface::compute`].
    pub fn compute_toward<C: MoveCost>(
        space: &TerrainSpace<'_, C>,
        destinations: &[(i64, i64)],
        search: &CostField,
    ) -> Result<Self, SurfaceError> {
        let nodes = source_nodes(space, destinations)?;
        let field = links_as_codes(search, space.width())
            .run(&Reversed(space), &nodes)
            .map_err(SurfaceError::Search)?;
        let mut surface = Self::from_field(space, field, nodes);
        surface.toward = true;
        Ok(surface)
    }

    fn from_field<C: MoveCost>(
        space: &TerrainSpace<'_, C>,
        field: Field,
        sources: Vec<NodeId>,
    ) -> Self {
        Self {
            width: space.width(),
            height: space.height(),
            field,
            sources,
            toward: false,
        }
    }

    /// Whether the costs are of travelling to the sources ([`CostSurface::compute_toward`])
    /// rather than from them.
    pub fn is_toward(&self) -> bool {
        self.toward
    }

    /// Raster width.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Raster height.
    pub fn height(&self) -> usize {
        self.height
    }

    /// The accumulated cost per cell; `+∞` where not reached.
    pub fn cost(&self) -> &[f64] {
        &self.field.g
    }

    /// The costs, to move them out (`std::mem::take`) when the surface is written.
    pub fn cost_mut(&mut self) -> &mut Vec<f64> {
        &mut self.field.g
    }

    /// The field the search left (cost, parent, source per node, counters).
    pub fn field(&self) -> &Field {
        &self.field
    }

    /// The source nodes, in the order given.
    pub fn sources(&self) -> &[NodeId] {
        &self.sources
    }

    /// The search's per-node parents, given up to save memory once the backlinks are made.
    pub fn take_parents(&mut self) -> Vec<u32> {
        core::mem::take(&mut self.field.parent)
    }

    /// Backlink codes (see the module docs).
    ///
    /// # Panics
    /// If the parents were not kept ([`CostField::with_parents`]) or were taken with
    /// [`CostSurface::take_parents`] or [`CostSurface::take_backlinks`].
    pub fn backlinks(&self) -> Vec<u8> {
        self.backlink_codes().into_owned()
    }

    /// The backlink codes, moved out of the surface when the search wrote them (no copy), else
    /// made from the parents, which are then dropped.
    ///
    /// # Panics
    /// As [`CostSurface::backlinks`].
    pub fn take_backlinks(&mut self) -> Vec<u8> {
        if self.field.moves.is_empty() {
            let codes = self.backlinks();
            drop(self.take_parents());
            codes
        } else {
            core::mem::take(&mut self.field.moves)
        }
    }

    /// The backlink codes, borrowed when the search wrote them.
    fn backlink_codes(&self) -> Cow<'_, [u8]> {
        if self.field.moves.len() == self.field.g.len() {
            return Cow::Borrowed(&self.field.moves);
        }
        assert_eq!(self.field.parent.len(), self.field.g.len(), "parents taken");
        let w = self.width;
        self.field
            .parent
            .iter()
            .zip(&self.field.g)
            .enumerate()
            .map(|(v, (&p, g))| {
                if !g.is_finite() {
                    BACKLINK_NONE
                } else if p == NO_PARENT {
                    BACKLINK_SOURCE
                } else {
                    code_of(p as usize, v, w)
                }
            })
            .collect::<Vec<u8>>()
            .into()
    }

    /// The 1-based number of the source each cell was reached from, 0 where not reached.
    ///
    /// # Panics
    /// For more than one source, if the search did not keep them
    /// ([`CostField::with_sources`]); one source needs none.
    pub fn allocation(&self) -> Vec<u32> {
        if self.field.source.is_empty() {
            assert_eq!(self.sources.len(), 1, "sources not kept");
            return self
                .field
                .g
                .iter()
                .map(|g| u32::from(g.is_finite()))
                .collect();
        }
        self.field
            .source
            .iter()
            .map(|&s| s.checked_add(1).unwrap_or(0))
            .collect()
    }

    /// The allocation (as [`CostSurface::allocation`]) made in place of the search's sources,
    /// which are given up: no second array of 4 bytes per cell.
    ///
    /// # Panics
    /// As [`CostSurface::allocation`].
    pub fn take_allocation(&mut self) -> Vec<u32> {
        if self.field.source.is_empty() {
            return self.allocation();
        }
        let mut numbers = core::mem::take(&mut self.field.source);
        // `NO_SOURCE` (u32::MAX) wraps to 0, "not reached".
        for s in &mut numbers {
            *s = s.wrapping_add(1);
        }
        numbers
    }

    /// Cells reached from each source, in source order.
    pub fn per_source(&self) -> Vec<u64> {
        self.field.per_source(self.sources.len())
    }

    /// The least-cost path of `(col, row)`, following the backlinks of this surface, in travel
    /// order: from its source to the cell, or, on a surface made with
    /// [`CostSurface::compute_toward`], from the cell to its destination.
    ///
    /// # Errors
    /// As [`walk_backlinks`].
    pub fn walk(&self, col: usize, row: usize) -> Result<Vec<(usize, usize)>, SurfaceError> {
        let mut cells = walk_backlinks(&self.backlink_codes(), self.width, self.height, col, row)?;
        if self.toward {
            cells.reverse();
        }
        Ok(cells)
    }
}

/// The search with its links kept as the backlink codes themselves, where the raster is wide
/// enough for every move of [`OFFSETS`] to have its own id difference; else unchanged.
fn links_as_codes(search: &CostField, width: usize) -> Cow<'_, CostField> {
    let Ok(w) = isize::try_from(width) else {
        return Cow::Borrowed(search);
    };
    let deltas: Vec<isize> = OFFSETS
        .iter()
        .map(|&(dc, dr)| dr as isize * w + dc as isize)
        .collect();
    match MoveCodes::new(&deltas) {
        Ok(codes) if search.keeps_links() => Cow::Owned(search.clone().with_move_codes(codes)),
        _ => Cow::Borrowed(search),
    }
}

/// The backlink code of the move `p → v` on a raster `w` cells wide.
fn code_of(p: usize, v: usize, w: usize) -> u8 {
    #[allow(clippy::cast_possible_wrap)]
    let (dc, dr) = (
        (v % w) as i64 - (p % w) as i64,
        (v / w) as i64 - (p / w) as i64,
    );
    OFFSETS
        .iter()
        .position(|&(c, r)| i64::from(c) == dc && i64::from(r) == dr)
        .and_then(|d| u8::try_from(d + 1).ok())
        .expect("a parent is a neighbour")
}

/// Walks a backlink raster from `(col, row)` back to its source: the cells from the source to
/// `(col, row)`, both included.
///
/// # Errors
/// [`SurfaceError::Backlinks`] if the raster has the wrong size, the cell is outside it or not
/// reached (code 255), a code is not in the table, a link leaves the raster or the links loop.
pub fn walk_backlinks(
    codes: &[u8],
    width: usize,
    height: usize,
    col: usize,
    row: usize,
) -> Result<Vec<(usize, usize)>, SurfaceError> {
    let bad = |m: String| Err(SurfaceError::Backlinks(m));
    if codes.len() != width * height {
        return bad(format!(
            "{} codes for a {width} x {height} raster",
            codes.len()
        ));
    }
    if col >= width || row >= height {
        return bad(format!(
            "cell ({col}, {row}) is outside the {width} x {height} raster"
        ));
    }
    let (mut c, mut r) = (col, row);
    let mut cells = vec![(c, r)];
    loop {
        let code = codes[r * width + c];
        match code {
            BACKLINK_SOURCE => break,
            BACKLINK_NONE if cells.len() == 1 => {
                return bad(format!("cell ({col}, {row}) was not reached"));
            }
            1..=16 => {
                let (dc, dr) = OFFSETS[usize::from(code - 1)];
                let pc = c.checked_add_signed(-dc as isize).filter(|&x| x < width);
                let pr = r.checked_add_signed(-dr as isize).filter(|&y| y < height);
                let (Some(pc), Some(pr)) = (pc, pr) else {
                    return bad(format!("the link at ({c}, {r}) leaves the raster"));
                };
                (c, r) = (pc, pr);
                cells.push((c, r));
                if cells.len() > codes.len() {
                    return bad(format!("the links from ({col}, {row}) loop"));
                }
            }
            _ => {
                return bad(format!(
                    "code {code} at ({c}, {r}) is not a backlink code (0-16 or 255)"
                ));
            }
        }
    }
    cells.reverse();
    Ok(cells)
}

/// The corridor between `a` and `b`: per cell `cost(a → u) + cost(u → b) − cost(a → b)`, the
/// extra cost of the best route from `a` to `b` through `u` (`+∞` where there is none).
#[derive(Clone, Debug)]
pub struct Corridor {
    /// The extra cost per cell (0 on least-cost paths).
    pub excess: Vec<f64>,
    /// The least cost from `a` to `b`; `+∞` if `b` cannot be reached.
    pub optimum: f64,
}

impl Corridor {
    /// Bytes per cell a corridor holds at its peak, at most: heights and moves (6.1), two
    /// fields of cost and parent (24), the excess (8).
    pub const BYTES_PER_CELL: f64 = 38.4;

    /// Searches forward from `a` and over reversed moves from `b`, so direction-dependent
    /// models get the true cost of each half.
    ///
    /// # Example
    /// ```
    /// use lstar_core::CostField;
    /// use lstar_terrain::{CostModel, Corridor, Neighbourhood, Raster, TerrainSpace};
    ///
    /// let dem = Raster::new(3, 2, vec![0.0f32; 6]).unwrap();
    /// let space = TerrainSpace::new(&dem, Neighbourhood::Four, CostModel::distance()).unwrap();
    /// let corridor = Corridor::compute(&space, (0, 0), (2, 0), &CostField::new()).unwrap();
    /// assert_eq!(corridor.optimum, 2.0);
    /// assert_eq!(corridor.excess, vec![0.0, 0.0, 0.0, 2.0, 2.0, 2.0]);
    /// assert_eq!(corridor.within(50.0), vec![true, true, true, false, false, false]);
    /// ```
    ///
    /// # Errors
    /// As [`CostSurface::compute`], for either end.
    pub fn compute<C: MoveCost>(
        space: &TerrainSpace<'_, C>,
        a: (i64, i64),
        b: (i64, i64),
        search: &CostField,
    ) -> Result<Self, SurfaceError> {
        let search = search.clone().with_sources(false).with_parents(false);
        let from_a = CostSurface::compute(space, &[a], &search)?;
        let to_b = CostSurface::compute_toward(space, &[b], &search)?;
        let b_node = to_b.sources[0] as usize;
        let optimum = from_a.cost()[b_node];
        let excess = from_a
            .cost()
            .iter()
            .zip(to_b.cost())
            .map(|(&x, &y)| {
                let through = x + y;
                if through.is_finite() && optimum.is_finite() {
                    (through - optimum).max(0.0)
                } else {
                    f64::INFINITY
                }
            })
            .collect();
        Ok(Self { excess, optimum })
    }

    /// The cells whose best route through them costs at most `percent` % more than the optimum
    /// (none when `b` cannot be reached).
    pub fn within(&self, percent: f64) -> Vec<bool> {
        let slack = self.optimum * percent / 100.0;
        // A relative tolerance so that cells on optimal paths never drop out by rounding.
        let tol = 1e-9 * self.optimum;
        // Without a route the excess is +∞ everywhere, and so is the slack.
        self.excess
            .iter()
            .map(|&e| e.is_finite() && e <= slack + tol)
            .collect()
    }
}

/// Bytes per cell `lstar cost` holds at its peak, at most: the heights (4), the move masks (2)
/// and obstacle bits of the terrain, the field (cost 8, the backlink code 1, source 4 with
/// allocation), for rasters at least 5 cells wide (narrower ones keep 4-byte parents, a few
/// bytes in all). A barrier mask or a friction raster adds its own bytes on top.
pub fn bytes_per_cell(allocation: bool) -> f64 {
    4.0 + 2.0 + 0.125 + 8.0 + 1.0 + if allocation { 4.0 } else { 0.0 }
}
