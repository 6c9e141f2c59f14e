//! The one error type of the library.

use std::fmt;

use lstar_core::SearchError;
use lstar_io::IoError;
use lstar_terrain::TerrainError;

/// Which end of a query.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Endpoint {
    /// The start cell.
    Start,
    /// The goal cell.
    Goal,
}

impl fmt::Display for Endpoint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Start => "start",
            Self::Goal => "goal",
        })
    }
}

/// Why a start or goal cell cannot be planned from or to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum CellProblem {
    /// The cell is not inside the raster.
    Outside {
        /// Columns of the raster.
        width: usize,
        /// Rows of the raster.
        height: usize,
    },
    /// The cell is an obstacle: nodata, masked, or rougher than the roughness limit.
    Obstacle,
    /// No allowed move leaves the start (or enters the goal): every neighbour is an obstacle,
    /// outside the raster, cut off by the corner rule, or too steep for the slope rule. No path
    /// can exist, so no search is run.
    NoMove,
}

/// Every way the library can fail: reading a file, building a terrain, starting a search, or a
/// start or goal cell that cannot be used. Each message names the file, field or cell.
///
/// ```
/// use lstar::{CellProblem, Endpoint, Error, Planner, Raster, Scratch};
///
/// let dem = Raster::new(2, 1, vec![0.0f32, f32::NAN]).unwrap();
/// let planner = Planner::builder().build(dem).unwrap();
/// let err = planner.plan((0, 0), (1, 0), &mut Scratch::new()).unwrap_err();
/// assert!(matches!(
///     err,
///     Error::Cell { endpoint: Endpoint::Goal, col: 1, row: 0, problem: CellProblem::Obstacle }
/// ));
/// assert!(err.to_string().starts_with("goal cell (1, 0) is an obstacle"));
/// ```
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A raster could not be read: [`IoError::path`] is the file, [`IoError::kind`] what went
    /// wrong.
    ///
    /// ```
    /// use lstar::{Error, IoErrorKind, Planner};
    ///
    /// let Err(Error::Io(e)) = Planner::from_file("no/such/dem.tif") else { panic!() };
    /// assert!(e.path().ends_with("dem.tif"));
    /// assert!(matches!(e.kind(), IoErrorKind::Io { .. }));
    /// ```
    #[error(transparent)]
    Io(#[from] IoError),
    /// A raster, cost model or terrain could not be built.
    #[error(transparent)]
    Terrain(#[from] TerrainError),
    /// A search could not start (its parameters do not suit this terrain).
    #[error(transparent)]
    Search(#[from] SearchError),
    /// The start or goal cell cannot be used.
    #[error("{endpoint} cell ({col}, {row}) {}", describe(*endpoint, *problem))]
    Cell {
        /// Start or goal.
        endpoint: Endpoint,
        /// Its column.
        col: usize,
        /// Its row.
        row: usize,
        /// What is wrong with it.
        problem: CellProblem,
    },
}

fn describe(endpoint: Endpoint, problem: CellProblem) -> String {
    match problem {
        CellProblem::Outside { width, height } => format!(
            "is outside the {width} x {height} raster (columns 0..{width}, rows 0..{height})"
        ),
        CellProblem::Obstacle => {
            "is an obstacle (nodata, blocked or masked); choose a free cell".to_owned()
        }
        CellProblem::NoMove => format!(
            "has no allowed move {}: its neighbours are obstacles, outside the raster, or too \
             steep under the slope rule",
            match endpoint {
                Endpoint::Start => "out of it",
                Endpoint::Goal => "into it",
            }
        ),
    }
}
