//! Keyword arguments → the terrain crates' settings, validated with the CLI's words (the
//! keyword's name stands where the CLI names its flag).

use lstar::{AStar, Algorithm, BucketWidth, Dijkstra, LStar};
use lstar_terrain::functions::CostFunction;
use lstar_terrain::{Corners, CostModel, DsUnits, Length, Neighbourhood, Roughness};
use pyo3::PyResult;

use crate::errors::value;

/// Every cost-model and search keyword of `lstar.plan`.
#[derive(Clone, Debug)]
pub struct Options {
    pub connectivity: usize,
    pub max_slope: Option<f64>,
    pub max_downhill: Option<f64>,
    pub uphill_weight: Option<f64>,
    pub downhill_weight: Option<f64>,
    pub surface: bool,
    pub roughness: Option<f64>,
    pub vertical_scale: f64,
    pub units: String,
    pub corner_cutting: bool,
    pub cost: String,
    pub algorithm: String,
    pub w: Option<f64>,
    pub df: Option<f64>,
    pub approximate: bool,
}

/// What the options build.
pub struct Settings {
    pub neighbourhood: Neighbourhood,
    pub model: CostModel,
    pub corners: Corners,
    pub algorithm: Algorithm,
    /// A named cost function; None for the model's slope cost.
    pub cost: Option<CostFunction>,
}

impl Options {
    /// Validates every option, in the CLI's order and with its messages.
    ///
    /// # Errors
    /// `ValueError` naming the keyword and what it expects.
    pub fn settings(&self) -> PyResult<Settings> {
        let neighbourhood = Neighbourhood::from_count(self.connectivity).ok_or_else(|| {
            value(
                &format!("connectivity {}", self.connectivity),
                "expected 4, 8 or 16",
            )
        })?;
        let model = self.model()?;
        Ok(Settings {
            neighbourhood,
            cost: self.cost_function(&model)?,
            model,
            corners: if self.corner_cutting {
                Corners::AllowCutting
            } else {
                Corners::default()
            },
            algorithm: self.algorithm()?,
        })
    }

    /// The function named by `cost` (`NAME[:k=v,...]`, as the CLI's `--cost`). Plain `slope`
    /// takes its weights from the model; the slope keywords are refused with other functions.
    fn cost_function(&self, model: &CostModel) -> PyResult<Option<CostFunction>> {
        if self.cost == "slope" {
            return Ok(None);
        }
        let f: CostFunction = self
            .cost
            .parse()
            .map_err(|e| value(&format!("cost {}", self.cost), e))?;
        if !matches!(f, CostFunction::Slope(_))
            && model.slope_cost() != CostModel::slope_rule().slope_cost()
        {
            return Err(value(
                "uphill_weight, downhill_weight and surface",
                format!(
                    "they apply to cost=\"slope\" only, not to cost={:?}",
                    f.name()
                ),
            ));
        }
        Ok(Some(f))
    }

    fn model(&self) -> PyResult<CostModel> {
        let mut model = match self.units.as_str() {
            "metric" => CostModel::slope_rule(),
            "paper" => CostModel::paper().with_units(DsUnits::Paper),
            other => {
                return Err(value(
                    &format!("units {other:?}"),
                    "expected metric or paper",
                ))
            }
        };
        model = match self.max_slope {
            None => model.without_slope_limit(),
            Some(up) => model
                .with_slope_limit(up, self.max_downhill.unwrap_or(up))
                .map_err(|e| value("max_slope / max_downhill", e))?,
        };
        if let Some(k) = self.uphill_weight {
            model = model
                .with_up_weight(k)
                .map_err(|e| value("uphill_weight", e))?;
        }
        if let Some(k) = self.downhill_weight {
            model = model
                .with_down_weight(k)
                .map_err(|e| value("downhill_weight", e))?;
        }
        if self.surface {
            model = model.with_length(Length::Surface);
        }
        if let Some(k) = self.roughness {
            model = model
                .with_roughness(Roughness::relief(k))
                .map_err(|e| value("roughness", e))?;
        }
        model
            .with_vertical_scale(self.vertical_scale)
            .map_err(|e| value("vertical_scale", e))
    }

    fn algorithm(&self) -> PyResult<Algorithm> {
        let lstar_only = self.w.is_some() || self.df.is_some() || self.approximate;
        if self.algorithm != "lstar" && lstar_only {
            return Err(value(
                "w, df and approximate",
                "they apply to algorithm=\"lstar\" only",
            ));
        }
        Ok(match self.algorithm.as_str() {
            "lstar" => {
                let w = self.w.unwrap_or(LStar::DEFAULT_W);
                let lstar = LStar::new(w).map_err(|e| value(&format!("w {w}"), e))?;
                let width = match (self.df, self.approximate) {
                    (None, false) => BucketWidth::Safe,
                    (None, true) => {
                        return Err(value("approximate", "needs df, the bucket width to use"))
                    }
                    (Some(df), false) => BucketWidth::Exact(df),
                    (Some(df), true) => BucketWidth::Approximate(df),
                };
                Algorithm::LStar(lstar.with_bucket_width(width).map_err(|e| value("df", e))?)
            }
            "astar" => Algorithm::AStar(AStar::default()),
            "dijkstra" => Algorithm::Dijkstra(Dijkstra),
            other => {
                return Err(value(
                    &format!("algorithm {other:?}"),
                    "expected lstar, astar or dijkstra",
                ))
            }
        })
    }
}
