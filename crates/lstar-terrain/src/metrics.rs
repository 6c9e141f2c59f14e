//! What a found path measures: lengths, climbs, slopes and a per-step record for writers.

use lstar_core::NodeId;

use crate::error::TerrainError;
use crate::move_cost::MoveCost;
use crate::space::TerrainSpace;

/// One cell of a path, with the move that reached it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathStep {
    /// The node.
    pub node: NodeId,
    /// Column.
    pub col: usize,
    /// Row.
    pub row: usize,
    /// Map x of the cell centre.
    pub x: f64,
    /// Map y of the cell centre.
    pub y: f64,
    /// Height as stored in the raster (not scaled).
    pub z: f64,
    /// Planar length of the move into this cell (0 for the first cell), in the model's units.
    pub ds: f64,
    /// Scaled height change of that move.
    pub dh: f64,
    /// `dh / ds` of that move (0 for the first cell).
    pub slope: f64,
    /// Planar length from the start to this cell.
    pub distance: f64,
    /// Cost from the start to this cell.
    pub cost: f64,
}

/// Measures of a path on a [`TerrainSpace`].
///
/// Lengths are in the model's [`DsUnits`](crate::DsUnits), heights scaled by its vertical scale.
///
/// # Example
/// ```
/// use lstar_core::LStar;
/// use lstar_terrain::{CostModel, Neighbourhood, PathMetrics, Raster, TerrainSpace};
///
/// let dem = Raster::new(3, 1, vec![0.0f32, 0.5, 0.25]).unwrap();
/// let space = TerrainSpace::new(&dem, Neighbourhood::Four, CostModel::slope_rule()).unwrap();
/// let found = LStar::default().search(&space, 0, 2).unwrap();
/// let metrics = PathMetrics::compute(&space, &found.path().unwrap().nodes).unwrap();
/// assert_eq!(metrics.planar_length, 2.0);
/// assert_eq!((metrics.ascent, metrics.descent), (0.5, 0.25));
/// assert_eq!(metrics.max_slope, 0.5);
/// assert_eq!(metrics.cost, 2.5); // 2 + 1·0.5 climbed
/// assert_eq!(metrics.cost, found.cost().unwrap());
/// assert_eq!(metrics.steps[1].cost, 1.5);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct PathMetrics {
    /// Sum of the planar move lengths.
    pub planar_length: f64,
    /// Sum of the 3-D move lengths `sqrt(ds² + dh²)`.
    pub surface_length: f64,
    /// Sum of the height gained.
    pub ascent: f64,
    /// Sum of the height lost (positive).
    pub descent: f64,
    /// Largest `|dh/ds|` of any move.
    pub max_slope: f64,
    /// Sum of the move costs, summed in path order: equal to the search's cost.
    pub cost: f64,
    /// Every cell, start first.
    pub steps: Vec<PathStep>,
}

impl PathMetrics {
    /// Measures the path `nodes` (start first). An empty slice gives zeros and no steps.
    ///
    /// # Errors
    /// [`TerrainError::InvalidPath`] if a node is out of range or two consecutive nodes are not
    /// an accepted move of the space.
    pub fn compute<C: MoveCost>(
        space: &TerrainSpace<'_, C>,
        nodes: &[NodeId],
    ) -> Result<Self, TerrainError> {
        let mut m = Self {
            planar_length: 0.0,
            surface_length: 0.0,
            ascent: 0.0,
            descent: 0.0,
            max_slope: 0.0,
            cost: 0.0,
            steps: Vec::with_capacity(nodes.len()),
        };
        let raster = space.raster();
        for (index, &node) in nodes.iter().enumerate() {
            if node as usize >= raster.len() {
                return Err(TerrainError::InvalidPath {
                    index,
                    from: node,
                    to: node,
                });
            }
            let (ds, dh) = if index == 0 {
                (0.0, 0.0)
            } else {
                let from = nodes[index - 1];
                let invalid = TerrainError::InvalidPath {
                    index,
                    from,
                    to: node,
                };
                let cost = space.move_cost(from, node).ok_or(invalid.clone())?;
                let (ds, dh) = space.move_geometry(from, node).ok_or(invalid)?;
                m.cost += cost;
                m.planar_length += ds;
                m.surface_length += (ds * ds + dh * dh).sqrt();
                m.ascent += dh.max(0.0);
                m.descent += (-dh).max(0.0);
                m.max_slope = m.max_slope.max((dh / ds).abs());
                (ds, dh)
            };
            let (col, row) = space.cell(node);
            let (x, y) = raster.cell_to_map(col, row);
            m.steps.push(PathStep {
                node,
                col,
                row,
                x,
                y,
                z: f64::from(space.z(node)),
                ds,
                dh,
                slope: if ds > 0.0 { dh / ds } else { 0.0 },
                distance: m.planar_length,
                cost: m.cost,
            });
        }
        Ok(m)
    }
}
