//! The facade's [`Planner`] for any cost function, behind one object-safe trait, so that the
//! Python class is not generic: one virtual call per search, monomorphised moves inside.

use lstar::{Builder, Config, Endpoint, Error, Plan, Planner, Raster, Scratch};
use lstar_core::{CostField, NodeId};
use lstar_terrain::functions::{CostFunction, CostVisitor};
use lstar_terrain::{CostSurface, CostUnit, MoveCost, SurfaceError};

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
    /// The node of an inside cell.
    fn node(&self, col: usize, row: usize) -> Option<NodeId>;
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

    fn node(&self, col: usize, row: usize) -> Option<NodeId> {
        self.space().node(col, row)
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
