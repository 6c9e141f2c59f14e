//! Settings → builder → planner: one terrain, checked queries, paths with their metrics.

use std::borrow::Cow;
use std::path::Path as FsPath;

use lstar_core::{Algorithm, Limits, NodeId, Outcome, Path, Scratch, Stats};
use lstar_io::ReadOptions;
use lstar_terrain::{
    CostModel, MoveCost, Neighbourhood, PathMetrics, Raster, SlopeCost, TerrainOptions,
    TerrainSpace,
};

use crate::error::{CellProblem, Endpoint, Error};

/// The settings of a [`Planner`]: the neighbourhood, the cost model, the terrain options, the
/// search and its limits. Plain data with chainable setters.
///
/// Defaults: 8 neighbours, [`CostModel::slope_rule`] (slope ≤ 0.85 both ways, cost
/// `ds + max(dh, 0)`), no corner cutting, L\* with its default `w`, no limits, metrics computed.
#[derive(Clone, Debug)]
pub struct Config {
    neighbourhood: Neighbourhood,
    model: CostModel,
    options: TerrainOptions,
    algorithm: Algorithm,
    limits: Limits,
    metrics: bool,
}

impl Default for Config {
    fn default() -> Self {
        Self {
            neighbourhood: Neighbourhood::Eight,
            model: CostModel::slope_rule(),
            options: TerrainOptions::default(),
            algorithm: Algorithm::LStar(lstar_core::LStar::default()),
            limits: Limits::default(),
            metrics: true,
        }
    }
}

impl Config {
    /// The default settings.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Neighbours per cell.
    #[must_use]
    pub fn neighbourhood(self, neighbourhood: Neighbourhood) -> Self {
        Self {
            neighbourhood,
            ..self
        }
    }

    /// The cost model: units, slope rule, vertical scale, roughness, and the weights of the
    /// default cost function.
    #[must_use]
    pub fn model(self, model: CostModel) -> Self {
        Self { model, ..self }
    }

    /// Corner rule and obstacle mask.
    #[must_use]
    pub fn options(self, options: TerrainOptions) -> Self {
        Self { options, ..self }
    }

    /// The search.
    #[must_use]
    pub fn algorithm(self, algorithm: Algorithm) -> Self {
        Self { algorithm, ..self }
    }

    /// Expansion limit and cancel flag.
    #[must_use]
    pub fn limits(self, limits: Limits) -> Self {
        Self { limits, ..self }
    }

    /// Whether [`Planner::plan`] measures a found path ([`Plan::metrics`]). Default `true`;
    /// turn it off when only costs matter (benchmarks).
    #[must_use]
    pub fn metrics(self, metrics: bool) -> Self {
        Self { metrics, ..self }
    }

    /// The neighbourhood.
    #[must_use]
    pub fn get_neighbourhood(&self) -> Neighbourhood {
        self.neighbourhood
    }

    /// The cost model.
    #[must_use]
    pub fn get_model(&self) -> &CostModel {
        &self.model
    }

    /// The search.
    #[must_use]
    pub fn get_algorithm(&self) -> Algorithm {
        self.algorithm
    }
}

/// Where the builder's cost function comes from.
#[derive(Clone, Debug)]
enum CostSource<C> {
    /// The model's own weights ([`SlopeCost`]), taken at build time.
    Model(fn(&CostModel) -> C),
    /// A function given to [`Builder::cost`].
    Given(C),
}

/// Builds a [`Planner`] from a [`Config`], a cost function and a raster.
///
/// ```
/// use lstar::{Algorithm, AStar, CostModel, Neighbourhood, Planner, Raster, Scratch};
///
/// let dem = Raster::new(3, 1, vec![0.0f32, 0.5, 0.25]).unwrap();
/// let planner = Planner::builder()
///     .neighbourhood(Neighbourhood::Four)
///     .model(CostModel::slope_rule().with_up_weight(2.0).unwrap())
///     .algorithm(Algorithm::AStar(AStar::default()))
///     .build(dem)
///     .unwrap();
/// let plan = planner.plan((0, 0), (2, 0), &mut Scratch::new()).unwrap();
/// assert_eq!(plan.cost(), Some(3.0)); // 2 + 2·0.5 climbed
/// ```
#[derive(Clone, Debug)]
pub struct Builder<C: MoveCost = SlopeCost> {
    config: Config,
    cost: CostSource<C>,
}

impl Default for Builder {
    fn default() -> Self {
        Self {
            config: Config::default(),
            cost: CostSource::Model(CostModel::slope_cost),
        }
    }
}

impl Builder {
    /// A builder with the default settings and the model's own cost function.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }
}

impl<C: MoveCost> Builder<C> {
    /// Replaces every setting.
    #[must_use]
    pub fn configure(self, config: Config) -> Self {
        Self { config, ..self }
    }

    /// Prices moves with `cost` instead of the model's [`SlopeCost`]; the model still gives the
    /// units, the slope rule, the vertical scale and the roughness.
    #[must_use]
    pub fn cost<D: MoveCost>(self, cost: D) -> Builder<D> {
        Builder {
            config: self.config,
            cost: CostSource::Given(cost),
        }
    }

    /// See [`Config::neighbourhood`].
    #[must_use]
    pub fn neighbourhood(mut self, neighbourhood: Neighbourhood) -> Self {
        self.config = self.config.neighbourhood(neighbourhood);
        self
    }

    /// See [`Config::model`].
    #[must_use]
    pub fn model(mut self, model: CostModel) -> Self {
        self.config = self.config.model(model);
        self
    }

    /// See [`Config::options`].
    #[must_use]
    pub fn options(mut self, options: TerrainOptions) -> Self {
        self.config = self.config.options(options);
        self
    }

    /// See [`Config::algorithm`].
    #[must_use]
    pub fn algorithm(mut self, algorithm: Algorithm) -> Self {
        self.config = self.config.algorithm(algorithm);
        self
    }

    /// See [`Config::limits`].
    #[must_use]
    pub fn limits(mut self, limits: Limits) -> Self {
        self.config = self.config.limits(limits);
        self
    }

    /// See [`Config::metrics`].
    #[must_use]
    pub fn metrics(mut self, metrics: bool) -> Self {
        self.config = self.config.metrics(metrics);
        self
    }

    /// A planner that owns `raster`.
    ///
    /// # Errors
    /// [`Error::Terrain`]: the model does not validate, or does not suit this raster (cell
    /// sizes, latitudes, a misaligned mask).
    pub fn build(self, raster: Raster<f32>) -> Result<Planner<'static, C>, Error> {
        self.build_cow(Cow::Owned(raster))
    }

    /// A planner that borrows `raster`.
    ///
    /// # Errors
    /// As [`Builder::build`].
    pub fn build_ref(self, raster: &Raster<f32>) -> Result<Planner<'_, C>, Error> {
        self.build_cow(Cow::Borrowed(raster))
    }

    /// A planner over the raster in `path`, read by its extension with default
    /// [`ReadOptions`].
    ///
    /// # Errors
    /// [`Error::Io`] naming the file, or as [`Builder::build`].
    pub fn build_from_file(self, path: impl AsRef<FsPath>) -> Result<Planner<'static, C>, Error> {
        self.build_from_file_with(path, &ReadOptions::default())
    }

    /// A planner over the raster in `path`, read with `read`.
    ///
    /// # Errors
    /// As [`Builder::build_from_file`].
    pub fn build_from_file_with(
        self,
        path: impl AsRef<FsPath>,
        read: &ReadOptions,
    ) -> Result<Planner<'static, C>, Error> {
        let raster = lstar_io::read_raster(path.as_ref(), read)?;
        self.build(raster)
    }

    fn build_cow(self, raster: Cow<'_, Raster<f32>>) -> Result<Planner<'_, C>, Error> {
        let Config {
            neighbourhood,
            model,
            options,
            algorithm,
            limits,
            metrics,
        } = self.config;
        let cost = match self.cost {
            CostSource::Model(of) => of(&model),
            CostSource::Given(cost) => cost,
        };
        let space = TerrainSpace::with_cost(raster, neighbourhood, model, cost, &options)?;
        Ok(Planner {
            space,
            algorithm,
            limits,
            metrics,
        })
    }
}

/// The result of one query.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// How the search ended: a path, no path, or a limit.
    pub outcome: Outcome,
    /// The path's lengths, climbs, slopes and per-step records, when a path was found (and
    /// [`Config::metrics`] is on).
    pub metrics: Option<PathMetrics>,
    /// What the search did.
    pub stats: Stats,
}

impl Plan {
    /// Whether a path was found.
    #[must_use]
    pub fn is_found(&self) -> bool {
        self.path().is_some()
    }

    /// The path (node ids and cost), if found.
    #[must_use]
    pub fn path(&self) -> Option<&Path> {
        self.outcome.path()
    }

    /// The path's cost, if found.
    #[must_use]
    pub fn cost(&self) -> Option<f64> {
        self.outcome.cost()
    }
}

/// A terrain ready to answer queries: a [`TerrainSpace`] with its search settings.
///
/// Build one with [`Planner::from_file`] (all defaults), [`Planner::builder`], or
/// [`Builder::build`]; then call [`plan`](Planner::plan) once per query, reusing one
/// [`Scratch`] per thread. Start and goal are checked before any search.
#[derive(Clone, Debug)]
pub struct Planner<'a, C: MoveCost = SlopeCost> {
    space: TerrainSpace<'a, C>,
    algorithm: Algorithm,
    limits: Limits,
    metrics: bool,
}

impl Planner<'static> {
    /// A planner with the default settings over the raster in `path` (format by extension).
    ///
    /// # Errors
    /// As [`Builder::build_from_file`].
    pub fn from_file(path: impl AsRef<FsPath>) -> Result<Self, Error> {
        Builder::new().build_from_file(path)
    }

    /// A builder with the default settings.
    #[must_use]
    pub fn builder() -> Builder {
        Builder::new()
    }
}

impl<'a, C: MoveCost> Planner<'a, C> {
    /// The search space.
    #[must_use]
    pub fn space(&self) -> &TerrainSpace<'a, C> {
        &self.space
    }

    /// The elevation raster.
    #[must_use]
    pub fn raster(&self) -> &Raster<f32> {
        self.space.raster()
    }

    /// The search.
    #[must_use]
    pub fn algorithm(&self) -> Algorithm {
        self.algorithm
    }

    /// The node of a start or goal cell, if it can be used.
    ///
    /// # Errors
    /// [`Error::Cell`] if the cell is outside the raster or an obstacle. Whether it has an
    /// allowed move is checked by [`plan`](Planner::plan).
    pub fn node(&self, endpoint: Endpoint, (col, row): (usize, usize)) -> Result<NodeId, Error> {
        let cell_error = |problem| Error::Cell {
            endpoint,
            col,
            row,
            problem,
        };
        let node = self.space.node(col, row).ok_or_else(|| {
            cell_error(CellProblem::Outside {
                width: self.space.width(),
                height: self.space.height(),
            })
        })?;
        if self.space.is_free_node(node) {
            Ok(node)
        } else {
            Err(cell_error(CellProblem::Obstacle))
        }
    }

    /// The least-cost path from cell `from` to cell `to` (column, row).
    ///
    /// A path that cannot exist because no move leaves the start or enters the goal is reported
    /// before any search, as an error naming the cell.
    ///
    /// # Errors
    /// [`Error::Cell`] for a start or goal outside the raster, on an obstacle, or without an
    /// allowed move; [`Error::Search`] if the search's parameters do not suit this terrain (an
    /// L\* bucket ring too large for its `w`, say).
    pub fn plan(
        &self,
        from: (usize, usize),
        to: (usize, usize),
        scratch: &mut Scratch,
    ) -> Result<Plan, Error> {
        let start = self.node(Endpoint::Start, from)?;
        let goal = self.node(Endpoint::Goal, to)?;
        if start != goal {
            let no_move = |endpoint, (col, row)| Error::Cell {
                endpoint,
                col,
                row,
                problem: CellProblem::NoMove,
            };
            if self.space.move_mask(start) == 0 {
                return Err(no_move(Endpoint::Start, from));
            }
            if !self.space.has_moves_in(goal) {
                return Err(no_move(Endpoint::Goal, to));
            }
        }
        // The loop written for the grid where it serves the search, the engine otherwise
        // (both give the same result; BENCHMARKS.md, "Close to the machine").
        let grid = self
            .space
            .search_grid(&self.algorithm, start, goal, scratch, &self.limits);
        let result = match grid {
            Some(result) => result,
            None => self
                .algorithm
                .search_with(&self.space, start, goal, scratch, &self.limits)?,
        };
        let metrics = match (&result.outcome, self.metrics) {
            (Outcome::Found(path), true) => Some(PathMetrics::compute(&self.space, &path.nodes)?),
            _ => None,
        };
        Ok(Plan {
            outcome: result.outcome,
            metrics,
            stats: result.stats,
        })
    }
}
