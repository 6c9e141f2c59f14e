//! [`Replanner`]: a terrain, a goal and a moving start, replanned as cells change.

use std::sync::atomic::AtomicBool;
use std::sync::Arc;

use lstar_core::{DStarError, DStarLite, FreshSearch, NodeId, Stats};

mod height_free;
use height_free::HeightFree;

use crate::cost::SlopeCost;
use crate::move_cost::MoveCost;
use crate::space::update::{CellChange, UpdateError};
use crate::space::TerrainSpace;

/// Why a [`Replanner`] call was refused. The replanner is unchanged and usable after one.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ReplanError {
    /// A cell change was refused.
    #[error(transparent)]
    Update(#[from] UpdateError),
    /// The start or the goal is outside the raster.
    #[error("{what} cell ({col}, {row}) is outside the {width} x {height} raster")]
    OutsideRaster {
        /// `"start"` or `"goal"`.
        what: &'static str,
        /// Its column.
        col: usize,
        /// Its row.
        row: usize,
        /// Raster columns.
        width: usize,
        /// Raster rows.
        height: usize,
    },
    /// The start or the goal is an obstacle.
    #[error("{what} cell ({col}, {row}) is an obstacle (nodata or blocked)")]
    Obstacle {
        /// `"start"` or `"goal"`.
        what: &'static str,
        /// Its column.
        col: usize,
        /// Its row.
        row: usize,
    },
    /// The cancel flag ([`Replanner::with_cancel`]) was set during the replan. The replanner
    /// keeps the work done; the next replan (the flag cleared) gives the exact answer.
    #[error("the replan was cancelled")]
    Cancelled,
}

/// One replan's answer.
#[derive(Clone, Debug, PartialEq)]
pub struct ReplanStep {
    /// The nodes from the current start to the goal, `None` if the goal is unreachable now.
    pub path: Option<Vec<NodeId>>,
    /// The path's cost: what a fresh search on the changed terrain gives.
    pub cost: Option<f64>,
    /// The work of this replan (`expansions`: nodes touched), including the notification of
    /// changed cells since the last replan.
    pub stats: Stats,
    /// Whether this replan started from scratch (see [`Replanner::with_restart_share`]).
    pub fresh: bool,
}

/// A terrain, a goal and a moving start: after cells change ([`update_cells`]) and the robot
/// advances ([`move_start`]), [`replan`] gives the new least-cost path, exact, repairing the
/// previous search with D\* Lite ([`DStarLite`]) instead of searching again. Any cost function,
/// slope limit, neighbourhood, corner rule and friction raster of [`TerrainSpace`] (no
/// roughness term).
///
/// **Fallback**: when the cells changed since the last replan have more nodes with changed
/// moves than `restart_share` (default 0.25) times the nodes the last full search touched, the
/// replan starts from scratch: such a change near the goal invalidates most of what is known,
/// and a repair then visits nodes twice. It also starts from scratch when a friction change
/// lowered the space's lower bounds ([`TerrainSpace::lower_bound_factor`]): the keys D\* Lite
/// queued were computed with a heuristic that is no longer a lower bound. Searches from
/// scratch run L\* over the reversed moves ([`FreshSearch`]), not D\* Lite's own loop.
///
/// **Memory**: the space (2 bytes per cell plus heights, and a bit per cell for the obstacle
/// marks with a friction raster), plus 20 bytes per cell for D\* Lite and 24 per queued cell;
/// a search from scratch holds 8 more bytes per cell while it runs (see [`DStarLite`]).
///
/// [`update_cells`]: Replanner::update_cells
/// [`move_start`]: Replanner::move_start
/// [`replan`]: Replanner::replan
///
/// # Example
/// ```
/// use lstar_core::{LStar, Search};
/// use lstar_terrain::{CellChange, Change, CostModel, Neighbourhood, Raster, Replanner, TerrainSpace};
///
/// let dem = Raster::new(5, 3, vec![0.0f32; 15]).unwrap();
/// let space = TerrainSpace::new(&dem, Neighbourhood::Eight, CostModel::slope_rule()).unwrap();
/// let mut planner = Replanner::new(space, (0, 1), (4, 1)).unwrap();
/// assert_eq!(planner.replan().unwrap().cost, Some(4.0));
///
/// // A wall appears at column 2, except at the top row.
/// let wall = [1, 2].map(|row| CellChange { col: 2, row, change: Change::Obstacle(true) });
/// planner.update_cells(&wall).unwrap();
/// planner.move_start((1, 1)).unwrap();
/// let step = planner.replan().unwrap();
/// let fresh = LStar::default().search(planner.space(), step.path.as_ref().unwrap()[0],
///                                     planner.space().node(4, 1).unwrap()).unwrap();
/// assert_eq!(step.cost, fresh.cost());
/// ```
#[derive(Clone, Debug)]
pub struct Replanner<'a, C: MoveCost = SlopeCost> {
    space: TerrainSpace<'a, C>,
    dstar: DStarLite,
    /// Nodes touched by the last search from scratch.
    full_work: u64,
    /// Nodes notified since the last replan.
    pending: usize,
    /// The lower bounds changed since the last replan: start from scratch.
    bounds_changed: bool,
    restart_share: f64,
}

impl<'a, C: MoveCost> Replanner<'a, C> {
    /// A replanner from `start` to `goal` (each `(col, row)`); the first [`replan`] searches
    /// from scratch.
    ///
    /// # Errors
    /// [`ReplanError::OutsideRaster`] or [`ReplanError::Obstacle`] for the start or the goal.
    ///
    /// [`replan`]: Replanner::replan
    ///
    /// # Panics
    /// Never: the planner's nodes and space are its own and keep their size.
    pub fn new(
        space: TerrainSpace<'a, C>,
        start: (usize, usize),
        goal: (usize, usize),
    ) -> Result<Self, ReplanError> {
        let s = free_node(&space, "start", start)?;
        let g = free_node(&space, "goal", goal)?;
        let dstar = DStarLite::new(&HeightFree(&space), s, g).expect("checked nodes");
        Ok(Self {
            space,
            dstar,
            full_work: 0,
            pending: 0,
            bounds_changed: false,
            restart_share: 0.25,
        })
    }

    /// Sets the fallback share (see the type's docs); `0` replans from scratch after every
    /// change, `f64::INFINITY` never does.
    #[must_use]
    pub fn with_restart_share(mut self, share: f64) -> Self {
        self.restart_share = share;
        self
    }

    /// Sets how the searches from scratch (the first replan and each fallback) are done; the
    /// default, [`FreshSearch::ToStart`], is an L\* search from the goal stopped at the start.
    #[must_use]
    pub fn with_fresh_search(mut self, how: FreshSearch) -> Self {
        self.dstar = self.dstar.with_fresh_search(&HeightFree(&self.space), how);
        self.full_work = 0;
        self.pending = 0;
        self
    }

    /// Stops replans with [`ReplanError::Cancelled`] soon after `flag` is set (see
    /// [`DStarLite::with_cancel`]: read when a replan starts and every 1,024 expansions).
    ///
    /// # Example
    /// ```
    /// use std::sync::atomic::{AtomicBool, Ordering};
    /// use std::sync::Arc;
    /// use lstar_terrain::{CostModel, Neighbourhood, Raster, ReplanError, Replanner, TerrainSpace};
    ///
    /// let dem = Raster::new(5, 3, vec![0.0f32; 15]).unwrap();
    /// let space = TerrainSpace::new(&dem, Neighbourhood::Eight, CostModel::slope_rule()).unwrap();
    /// let flag = Arc::new(AtomicBool::new(true)); // Ctrl-C came
    /// let mut planner = Replanner::new(space, (0, 1), (4, 1)).unwrap().with_cancel(Arc::clone(&flag));
    /// assert_eq!(planner.replan(), Err(ReplanError::Cancelled));
    /// flag.store(false, Ordering::Relaxed);
    /// assert_eq!(planner.replan().unwrap().cost, Some(4.0));
    /// ```
    #[must_use]
    pub fn with_cancel(mut self, flag: Arc<AtomicBool>) -> Self {
        self.dstar.set_cancel(Some(flag));
        self
    }

    /// Replaces the cancel flag (`None`: never cancelled); see [`with_cancel`].
    ///
    /// [`with_cancel`]: Replanner::with_cancel
    pub fn set_cancel(&mut self, flag: Option<Arc<AtomicBool>>) {
        self.dstar.set_cancel(flag);
    }

    /// The terrain as it is now.
    pub fn space(&self) -> &TerrainSpace<'a, C> {
        &self.space
    }

    /// The current start node.
    pub fn start(&self) -> NodeId {
        self.dstar.start()
    }

    /// The goal node.
    pub fn goal(&self) -> NodeId {
        self.dstar.goal()
    }

    /// Changes cells (see [`TerrainSpace::update_cells`]) and returns how many nodes' moves
    /// changed.
    ///
    /// # Errors
    /// [`ReplanError::Update`]; nothing changed then.
    ///
    /// # Panics
    /// Never: the planner's nodes and space are its own and keep their size.
    pub fn update_cells(&mut self, changes: &[CellChange]) -> Result<usize, ReplanError> {
        let factor = self.space.lower_bound_factor();
        let edited = self.space.update_cells(changes)?;
        // Exact: the factor is only ever replaced by a smaller value.
        #[allow(clippy::float_cmp)]
        if self.space.lower_bound_factor() != factor {
            self.bounds_changed = true;
        }
        self.pending += edited.len();
        if !self.restarts() {
            // D* Lite counts this work into the next replan's stats.
            self.dstar
                .notify(&HeightFree(&self.space), &edited)
                .expect("nodes of the planner's own space");
        }
        Ok(edited.len())
    }

    /// Whether the pending changes make a fresh search cheaper.
    fn restarts(&self) -> bool {
        #[allow(clippy::cast_precision_loss)]
        let (pending, full) = (self.pending as f64, self.full_work as f64);
        self.full_work == 0 || self.bounds_changed || pending > self.restart_share * full
    }

    /// Moves the start to cell (`col`, `row`) as the robot advances.
    ///
    /// # Errors
    /// [`ReplanError::OutsideRaster`] or [`ReplanError::Obstacle`]; the start is unchanged.
    ///
    /// # Panics
    /// Never: the planner's nodes and space are its own and keep their size.
    pub fn move_start(&mut self, cell: (usize, usize)) -> Result<(), ReplanError> {
        let node = free_node(&self.space, "start", cell)?;
        self.dstar
            .move_start(&HeightFree(&self.space), node)
            .expect("a node of the planner's own space");
        Ok(())
    }

    /// The least-cost path from the current start to the goal on the terrain as it is now.
    ///
    /// # Errors
    /// [`ReplanError::Cancelled`] if the cancel flag ([`with_cancel`]) is set: the changes
    /// since the last finished replan stay pending, and the next replan (the flag cleared)
    /// decides again whether to start from scratch and gives the exact answer.
    ///
    /// [`with_cancel`]: Replanner::with_cancel
    ///
    /// # Panics
    /// Never: the planner's nodes and space are its own and keep their size.
    pub fn replan(&mut self) -> Result<ReplanStep, ReplanError> {
        let fresh = self.restarts();
        if fresh {
            self.dstar.reset(&HeightFree(&self.space));
        }
        let done = match self.dstar.replan(&HeightFree(&self.space)) {
            Ok(done) => done,
            Err(DStarError::Cancelled) => return Err(ReplanError::Cancelled),
            Err(e) => panic!("the planner's own space: {e}"),
        };
        let stats = done.stats;
        if fresh {
            self.full_work = done.stats.expansions.max(1);
        }
        self.pending = 0;
        self.bounds_changed = false;
        Ok(ReplanStep {
            path: done
                .cost
                .and_then(|_| self.dstar.path(&HeightFree(&self.space))),
            cost: done.cost,
            stats,
            fresh,
        })
    }
}

fn free_node<C: MoveCost>(
    space: &TerrainSpace<'_, C>,
    what: &'static str,
    (col, row): (usize, usize),
) -> Result<NodeId, ReplanError> {
    let Some(node) = space.node(col, row) else {
        return Err(ReplanError::OutsideRaster {
            what,
            col,
            row,
            width: space.width(),
            height: space.height(),
        });
    };
    if space.is_free_node(node) {
        Ok(node)
    } else {
        Err(ReplanError::Obstacle { what, col, row })
    }
}
