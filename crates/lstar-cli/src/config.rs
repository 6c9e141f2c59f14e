//! Plain, validated configuration built from the flags of [`crate::cli`].

use std::sync::Arc;

use anyhow::{bail, Context, Result};
use lstar_core::{AStar, Algorithm, BucketWidth, Dijkstra, LStar, Limits};
use lstar_io::ReadOptions;
use lstar_terrain::{
    Corners, CostModel, DsUnits, Length, Neighbourhood, Roughness, TerrainOptions,
};

use crate::cli::{AlgorithmArg, ModelArgs, SearchArgs, UnitsArg};

/// Everything that turns a raster into a search space.
#[derive(Clone, Debug)]
pub struct ModelConfig {
    /// How to read the input.
    pub read: ReadOptions,
    /// Neighbours per cell.
    pub neighbourhood: Neighbourhood,
    /// The cost model.
    pub model: CostModel,
    /// Corner cutting and masks.
    pub options: TerrainOptions,
}

impl ModelConfig {
    /// Validates the model flags.
    ///
    /// # Errors
    /// A message naming the flag whose value is out of range.
    pub fn from_args(args: &ModelArgs, max_cells: u64) -> Result<Self> {
        let neighbourhood = Neighbourhood::from_count(usize::from(args.connectivity))
            .with_context(|| {
                format!("--connectivity {}: expected 4, 8 or 16", args.connectivity)
            })?;
        let mut model = match args.units {
            UnitsArg::Metric => CostModel::slope_rule(),
            UnitsArg::Paper => CostModel::paper().with_units(DsUnits::Paper),
        };
        if args.no_slope_limit {
            model = model.without_slope_limit();
        } else {
            let down = args.max_downhill.unwrap_or(args.max_slope);
            model = model
                .with_slope_limit(args.max_slope, down)
                .context("--max-slope / --max-downhill")?;
        }
        if let Some(k) = args.uphill_weight {
            model = model.with_up_weight(k).context("--uphill-weight")?;
        }
        if let Some(k) = args.downhill_weight {
            model = model.with_down_weight(k).context("--downhill-weight")?;
        }
        if args.surface {
            model = model.with_length(Length::Surface);
        }
        if let Some(k) = args.roughness {
            model = model
                .with_roughness(Roughness::relief(k))
                .context("--roughness")?;
        }
        model = model
            .with_vertical_scale(args.vertical_scale)
            .context("--vertical-scale")?;
        if let Some(size) = args.cell_size {
            if !(size.is_finite() && size > 0.0) {
                bail!(
                    "--cell-size {}: expected a finite length > 0",
                    lstar_core::Readable(size)
                );
            }
        }
        let read = ReadOptions {
            format: args.format,
            max_cells,
            cell_size: args.cell_size,
            vertical_scale: 1.0,
        };
        let options = TerrainOptions {
            corners: if args.corner_cutting {
                Corners::AllowCutting
            } else {
                Corners::default()
            },
            obstacles: None,
            friction: None,
        };
        Ok(Self {
            read,
            neighbourhood,
            model,
            options,
        })
    }
}

/// The search and its limits.
#[derive(Clone, Debug)]
pub struct SearchConfig {
    /// The algorithm with its parameters.
    pub algorithm: Algorithm,
    /// Expansion limit and the interrupt flag.
    pub limits: Limits,
}

impl SearchConfig {
    /// Validates the search flags.
    ///
    /// # Errors
    /// A message naming the flag: `--w` outside [0, 1), `--df` not > 0 or above the exact
    /// bound, L* parameters given to another algorithm.
    pub fn from_args(
        args: &SearchArgs,
        cancel: Option<Arc<std::sync::atomic::AtomicBool>>,
    ) -> Result<Self> {
        let algorithm = algorithm(args.algorithm, args.w, args.df)?;
        Ok(Self {
            algorithm,
            limits: Limits {
                max_expansions: args.max_expansions,
                cancel,
            },
        })
    }
}

/// The algorithm named by `arg`, with the L* parameters.
///
/// # Errors
/// See [`SearchConfig::from_args`].
pub fn algorithm(arg: AlgorithmArg, w: Option<f64>, df: Option<f64>) -> Result<Algorithm> {
    if arg != AlgorithmArg::Lstar && (w.is_some() || df.is_some()) {
        bail!("--w and --df apply to --algorithm lstar only");
    }
    Ok(match arg {
        AlgorithmArg::Lstar => {
            let lstar = LStar::new(w.unwrap_or(LStar::DEFAULT_W)).with_context(|| {
                format!(
                    "--w {}",
                    lstar_core::Readable(w.unwrap_or(LStar::DEFAULT_W))
                )
            })?;
            // No approximate width: it was not faster than the exact one (BENCHMARKS.md).
            let width = df.map_or(BucketWidth::Safe, BucketWidth::Exact);
            Algorithm::LStar(lstar.with_bucket_width(width).context("--df")?)
        }
        AlgorithmArg::Astar => Algorithm::AStar(AStar::default()),
        AlgorithmArg::Dijkstra => Algorithm::Dijkstra(Dijkstra),
    })
}

/// Parses `A,B` as two numbers.
///
/// # Errors
/// A message naming `flag` and the text.
pub fn parse_pair<T: std::str::FromStr>(flag: &str, text: &str) -> Result<(T, T)> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if let [a, b] = parts[..] {
        if let (Ok(a), Ok(b)) = (a.parse(), b.parse()) {
            return Ok((a, b));
        }
    }
    bail!("{flag} {text:?}: expected two numbers separated by a comma")
}

/// The map coordinates `raster` spans, `x X0 .. X1, y Y0 .. Y1`, for a message about a point
/// outside it.
#[must_use]
pub fn raster_span(raster: &lstar_terrain::Raster<f32>) -> String {
    let gt = raster.geotransform;
    #[allow(clippy::cast_precision_loss)]
    let (x1, y1) = (
        gt.origin_x + raster.width() as f64 * gt.pixel_x,
        gt.origin_y + raster.height() as f64 * gt.pixel_y,
    );
    format!("x {} .. {x1}, y {y1} .. {}", gt.origin_x, gt.origin_y)
}
