//! The facade's [`Planner`] for any cost function, behind one object-safe trait, so that the
//! Python class is not generic: one virtual call per search, monomorphised moves inside.

use std::sync::atomic::AtomicBool;
use std::sync::Arc;

use lstar::{Builder, Config, Endpoint, Error, Plan, Planner, Raster, Scratch};
use lstar_core::{CostField, NodeId};
use lstar_terrain::functions::{CostFunction, CostVisitor};
use lstar_terrain::source_raster::{drop_blocked, MarkedCell, Skipped};
use lstar_terrain::{
    CellChange, Corridor, CostSurface, CostUnit, MoveCost, PathMetrics, ReplanError, ReplanStep,
    Replanner, SurfaceError, TerrainError,
};

/// A planner with its cost function erased.
pub trait Prepared: Send + Sync {
    /// As [`Planner::plan`].
    fn plan(
        &self,
        from: (usize, usize),
        to: (usize, usize),
        s: &mut Scratch,
    ) -> Result<Plan, Error>;
    /// As [`Planner::node`], for checking a batch before it starts.
    fn check(&self, endpoint: Endpoint, cell: (usize, usize)) -> Result<(), Error>;
    /// The elevation raster.
    fn raster(&self) -> &Raster<f32>;
    /// The unit of the costs.
    fn unit(&self) -> CostUnit;
    /// The search's name.
    fn algorithm(&self) -> &'static str;
    /// As [`CostSurface::compute`] on this terrain, or [`CostSurface::compute_toward`] if
    /// `toward`.
    fn surface(
        &self,
        sources: &[(i64, i64)],
        field: &CostField,
        toward: bool,
    ) -> Result<CostSurface, SurfaceError>;
    /// As [`drop_blocked`] on this terrain, for the cells of a raster of sources.
    fn drop_blocked(&self, cells: &mut Vec<MarkedCell>, of: usize) -> Option<Skipped>;
    /// As [`Corridor::compute`] on this terrain.
    fn corridor(
        &self,
        a: (i64, i64),
        b: (i64, i64),
        field: &CostField,
    ) -> Result<Corridor, SurfaceError>;
    /// A D\* Lite replanner from `start` to `goal` on a copy of this terrain.
    ///
    /// # Errors
    /// As [`Replanner::new`].
    fn replanner(
        &self,
        start: (usize, usize),
        goal: (usize, usize),
    ) -> Result<Box<dyn Replanning>, ReplanError>;
    /// The node of an inside cell.
    fn node(&self, col: usize, row: usize) -> Option<NodeId>;
    /// As [`PathMetrics::compute`] on this terrain, for the path through `cells`.
    ///
    /// # Errors
    /// A cell outside the raster or on an obstacle, or two consecutive cells that are not an
    /// accepted move, as text.
    fn measure(&self, cells: &[(usize, usize)]) -> Result<PathMetrics, String>;
}

impl<C: MoveCost + 'static> Prepared for Planner<'static, C> {
    fn plan(
        &self,
        from: (usize, usize),
        to: (usize, usize),
        s: &mut Scratch,
    ) -> Result<Plan, Error> {
        Planner::plan(self, from, to, s)
    }

    fn check(&self, endpoint: Endpoint, cell: (usize, usize)) -> Result<(), Error> {
        self.node(endpoint, cell).map(drop)
    }

    fn raster(&self) -> &Raster<f32> {
        Planner::raster(self)
    }

    fn unit(&self) -> CostUnit {
        self.space().cost_function().unit()
    }

    fn algorithm(&self) -> &'static str {
        Planner::algorithm(self).name()
    }

    fn surface(
        &self,
        sources: &[(i64, i64)],
        field: &CostField,
        toward: bool,
    ) -> Result<CostSurface, SurfaceError> {
        if toward {
            CostSurface::compute_toward(self.space(), sources, field)
        } else {
            CostSurface::compute(self.space(), sources, field)
        }
    }

    fn drop_blocked(&self, cells: &mut Vec<MarkedCell>, of: usize) -> Option<Skipped> {
        drop_blocked(self.space(), cells, of, |m| Some(m.cell))
    }

    fn corridor(
        &self,
        a: (i64, i64),
        b: (i64, i64),
        field: &CostField,
    ) -> Result<Corridor, SurfaceError> {
        Corridor::compute(self.space(), a, b, field)
    }

    fn replanner(
        &self,
        start: (usize, usize),
        goal: (usize, usize),
    ) -> Result<Box<dyn Replanning>, ReplanError> {
        // The replanner changes its terrain: a copy, so that this one stays as it is.
        let planner = Replanner::new(self.space().clone(), start, goal)?;
        Ok(Box::new(planner))
    }

    fn node(&self, col: usize, row: usize) -> Option<NodeId> {
        self.space().node(col, row)
    }

    fn measure(&self, cells: &[(usize, usize)]) -> Result<PathMetrics, String> {
        let space = self.space();
        let nodes = cells
            .iter()
            .enumerate()
            .map(|(i, &(c, r))| {
                space
                    .node(c, r)
                    .filter(|&n| space.is_free_node(n))
                    .ok_or_else(|| {
                        format!("cell {i} ({c}, {r}) is outside the raster or an obstacle")
                    })
            })
            .collect::<Result<Vec<_>, _>>()?;
        PathMetrics::compute(space, &nodes).map_err(|e| match e {
            // Name the cells: node ids mean nothing to the caller.
            TerrainError::InvalidPath { index, .. } if index > 0 && index < cells.len() => {
                let ((c0, r0), (c1, r1)) = (cells[index - 1], cells[index]);
                format!(
                    "cells {} ({c0}, {r0}) and {index} ({c1}, {r1}) are not a move this cost model accepts",
                    index - 1
                )
            }
            other => other.to_string(),
        })
    }
}

/// A [`Replanner`] with its cost function erased.
pub trait Replanning: Send {
    /// As [`Replanner::update_cells`].
    ///
    /// # Errors
    /// As [`Replanner::update_cells`].
    fn update(&mut self, changes: &[CellChange]) -> Result<usize, ReplanError>;
    /// As [`Replanner::move_start`].
    ///
    /// # Errors
    /// As [`Replanner::move_start`].
    fn move_start(&mut self, cell: (usize, usize)) -> Result<(), ReplanError>;
    /// As [`Replanner::replan`] with `cancel` as its cancel flag, the path measured on the
    /// terrain as it is now; `None` if `cancel` was set.
    ///
    /// # Errors
    /// The path does not follow accepted moves of the terrain (a defect, never expected).
    fn replan(&mut self, cancel: &Arc<AtomicBool>) -> Result<Option<Replanned>, TerrainError>;
}

/// A replan's answer and its path's measures.
pub type Replanned = (ReplanStep, Option<PathMetrics>);

impl<C: MoveCost + 'static> Replanning for Replanner<'static, C> {
    fn update(&mut self, changes: &[CellChange]) -> Result<usize, ReplanError> {
        self.update_cells(changes)
    }

    fn move_start(&mut self, cell: (usize, usize)) -> Result<(), ReplanError> {
        Replanner::move_start(self, cell)
    }

    fn replan(&mut self, cancel: &Arc<AtomicBool>) -> Result<Option<Replanned>, TerrainError> {
        self.set_cancel(Some(Arc::clone(cancel)));
        let step = Replanner::replan(self);
        self.set_cancel(None);
        let step = match step {
            Ok(step) => step,
            Err(ReplanError::Cancelled) => return Ok(None),
            Err(e) => unreachable!("a replan refuses nothing, it is only cancelled: {e}"),
        };
        let metrics = step
            .path
            .as_ref()
            .map(|nodes| PathMetrics::compute(self.space(), nodes))
            .transpose()?;
        Ok(Some((step, metrics)))
    }
}

/// Builds the planner of `config` over `raster` with the concrete function of `cost`, or the
/// model's own slope cost when `cost` is None.
///
/// # Errors
/// As [`Builder::build`].
pub fn build(
    cost: Option<&CostFunction>,
    config: Config,
    raster: Raster<f32>,
) -> Result<Box<dyn Prepared>, Error> {
    struct Build {
        config: Config,
        raster: Raster<f32>,
    }
    impl CostVisitor<Result<Box<dyn Prepared>, Error>> for Build {
        fn visit<C: MoveCost + 'static>(self, cost: C) -> Result<Box<dyn Prepared>, Error> {
            let planner = Builder::new()
                .configure(self.config)
                .cost(cost)
                .build(self.raster)?;
            Ok(Box::new(planner))
        }
    }
    match cost {
        None => Ok(Box::new(Builder::new().configure(config).build(raster)?)),
        Some(cost) => cost.with_cost(Build { config, raster }),
    }
}
