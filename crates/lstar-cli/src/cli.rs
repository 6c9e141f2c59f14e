//! Command-line flags (clap derive). This is the only module that knows about clap: it turns flags
//! into the plain configs of [`crate::config`].

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

use crate::exit::EXIT_CODES_HELP;

/// Least-cost, slope-limited path planning over terrain with the L* search.
#[derive(Debug, Parser)]
#[command(name = "lstar", version, about, after_help = EXIT_CODES_HELP)]
pub struct Cli {
    /// The subcommand.
    #[command(subcommand)]
    pub command: Command,
    /// No progress bars.
    #[arg(long, short, global = true)]
    pub quiet: bool,
    /// Refuse rasters with more cells than this (protects against accidental giant allocations).
    #[arg(long, global = true, default_value_t = 1 << 28, value_name = "N")]
    pub max_cells: u64,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Plan on the embedded real DEM (Jacksboro fault, USGS) and write a picture and GeoJSON.
    #[command(after_help = EXIT_CODES_HELP, allow_negative_numbers = true)]
    Demo(DemoArgs),
    /// Plan a least-cost path on a map or DEM.
    #[command(after_help = EXIT_CODES_HELP, allow_negative_numbers = true)]
    Plan(Box<PlanArgs>),
    /// Run Moving AI scenarios and check every optimal length.
    #[command(after_help = EXIT_CODES_HELP)]
    Scen(ScenArgs),
    /// Reproduce the founding paper's list-access experiment, then scale it up.
    #[command(after_help = EXIT_CODES_HELP)]
    Bench(BenchArgs),
    /// Describe a map: size, CRS, elevation range, and what the slope rule forbids.
    #[command(after_help = EXIT_CODES_HELP, allow_negative_numbers = true)]
    Info(InfoArgs),
    /// Accumulated cost from many sources, with backlinks, allocation and isochrones.
    #[command(after_help = EXIT_CODES_HELP, allow_negative_numbers = true)]
    Cost(Box<SurfaceArgs>),
    /// Walk a backlink raster of `lstar cost`: the path between a cell and its source.
    #[command(after_help = EXIT_CODES_HELP, allow_negative_numbers = true)]
    Path(Box<PathArgs>),
    /// The corridor between two cells: the extra cost of passing through each cell.
    #[command(after_help = EXIT_CODES_HELP, allow_negative_numbers = true)]
    Corridor(Box<CorridorArgs>),
    /// List the cost functions --cost takes, with their units and sources.
    Costs(CostsArgs),
    /// Drive from A to B while the map changes, replanning incrementally (D* Lite) per step.
    #[command(after_help = crate::commands::replan::HELP, allow_negative_numbers = true)]
    Replan(Box<crate::commands::replan::ReplanArgs>),
}

/// The search algorithm.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum AlgorithmArg {
    /// L*: bucket-queue A*, exact (the default).
    Lstar,
    /// A* with a binary heap.
    Astar,
    /// Dijkstra.
    Dijkstra,
}

/// Horizontal units of moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum UnitsArg {
    /// Metres from the raster's cell size (degrees converted by latitude).
    Metric,
    /// The founding paper's units: 10 per orthogonal move, 14 per diagonal.
    Paper,
}

/// `--format`: the names of [`lstar_io::FORMATS`].
fn format_parser() -> impl clap::builder::TypedValueParser<Value = lstar_io::Format> {
    use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
    PossibleValuesParser::new(
        lstar_io::FORMATS
            .iter()
            .map(|f| PossibleValue::new(f.name).help(f.description)),
    )
    .try_map(|name| lstar_io::Format::from_name(&name).ok_or_else(|| format!("format {name}")))
}

/// Flags that describe the terrain and the cost model, shared by `plan`, `info` and `demo`.
#[derive(Clone, Debug, Args)]
pub struct ModelArgs {
    /// Neighbours per cell: 4, 8 or 16.
    #[arg(long, default_value_t = 8, value_parser = parse_connectivity)]
    pub connectivity: u8,
    /// Largest uphill slope dh/ds allowed.
    #[arg(long, default_value_t = 0.85, value_name = "S")]
    pub max_slope: f64,
    /// Largest downhill slope -dh/ds allowed (default: --max-slope).
    #[arg(long, value_name = "S")]
    pub max_downhill: Option<f64>,
    /// Turn the slope rule off: every move between free cells is allowed.
    #[arg(long)]
    pub no_slope_limit: bool,
    /// Extra cost per metre climbed.
    #[arg(long, value_name = "K")]
    pub uphill_weight: Option<f64>,
    /// Extra cost per metre descended.
    #[arg(long, value_name = "K")]
    pub downhill_weight: Option<f64>,
    /// Horizontal units.
    #[arg(long, value_enum, default_value_t = UnitsArg::Metric)]
    pub units: UnitsArg,
    /// Use the 3-D surface length sqrt(ds² + dh²) instead of the planar length.
    #[arg(long)]
    pub surface: bool,
    /// Multiply move costs by 1 + K·roughness (local 3×3 relief) of the cell entered.
    #[arg(long, value_name = "K")]
    pub roughness: Option<f64>,
    /// Multiply height differences by this factor.
    #[arg(long, default_value_t = 1.0, value_name = "F")]
    pub vertical_scale: f64,
    /// Allow diagonals that cut the corner of a blocked cell.
    #[arg(long)]
    pub corner_cutting: bool,
    /// Cell size in metres, for formats without georeferencing.
    #[arg(long, value_name = "M")]
    pub cell_size: Option<f64>,
    /// Input format (default: from the extension).
    #[arg(long, value_parser = format_parser())]
    pub format: Option<lstar_io::Format>,
}

/// Flags that choose and tune the search.
#[derive(Clone, Debug, Args)]
pub struct SearchArgs {
    /// The search algorithm.
    #[arg(long, value_enum, default_value_t = AlgorithmArg::Lstar)]
    pub algorithm: AlgorithmArg,
    /// L* heuristic weight w in [0, 1).
    #[arg(long, value_name = "W")]
    pub w: Option<f64>,
    /// L* bucket width; must not exceed (1 - w)·dg_min, the bound that keeps L* exact.
    #[arg(long, value_name = "DF")]
    pub df: Option<f64>,
    /// Stop after this many expansions (exit 1).
    #[arg(long, value_name = "N")]
    pub max_expansions: Option<u64>,
}

/// `lstar demo`.
#[derive(Debug, Args)]
pub struct DemoArgs {
    /// Directory for lstar-demo.png and lstar-demo.geojson.
    #[arg(long, default_value = ".")]
    pub out: PathBuf,
    /// Slope limit of the demo's rover, up and down. At this DEM's 92 m cells the founding
    /// paper's 0.85 forbids no move at all, so the demo uses a limit that shapes the route and
    /// reports the 0.85 plan beside it.
    #[arg(long, default_value_t = DEMO_MAX_SLOPE, value_name = "S")]
    pub max_slope: f64,
    /// Print the summary as JSON.
    #[arg(long)]
    pub json: bool,
    /// Long side of the PNG/SVG picture in pixels [default: 1200].
    #[arg(long, value_name = "PX", value_parser = clap::value_parser!(u32).range(240..=16384))]
    pub png_size: Option<u32>,
    /// The search.
    #[command(flatten)]
    pub search: SearchArgs,
}

/// The start of a path: `--from C,R` or `--from-xy X,Y`.
#[derive(Debug, Args)]
pub struct StartArgs {
    /// Start cell as COL,ROW.
    #[arg(
        long,
        value_name = "C,R",
        conflicts_with = "from_xy",
        required_unless_present = "from_xy"
    )]
    pub from: Option<String>,
    /// Start in map coordinates X,Y (lon,lat or projected).
    #[arg(long, value_name = "X,Y", allow_hyphen_values = true)]
    pub from_xy: Option<String>,
}

/// The goal of a path: `--to C,R` or `--to-xy X,Y`.
#[derive(Debug, Args)]
pub struct GoalArgs {
    /// Goal cell as COL,ROW.
    #[arg(
        long,
        value_name = "C,R",
        conflicts_with = "to_xy",
        required_unless_present = "to_xy"
    )]
    pub to: Option<String>,
    /// Goal in map coordinates X,Y (lon,lat or projected).
    #[arg(long, value_name = "X,Y", allow_hyphen_values = true)]
    pub to_xy: Option<String>,
}

/// The demo's slope limit.
pub const DEMO_MAX_SLOPE: f64 = 0.25;

/// `lstar plan`.
#[derive(Debug, Args)]
pub struct PlanArgs {
    /// The map or DEM.
    pub map: PathBuf,
    /// The start.
    #[command(flatten)]
    pub start: StartArgs,
    /// The goal.
    #[command(flatten)]
    pub goal: GoalArgs,
    /// The terrain and cost model.
    #[command(flatten)]
    pub model: ModelArgs,
    /// The cost function.
    #[command(flatten)]
    pub cost: crate::cost_args::CostArgs,
    /// Barriers.
    #[command(flatten)]
    pub barriers: crate::barrier_args::BarrierArgs,
    /// Friction.
    #[command(flatten)]
    pub friction: crate::friction_args::FrictionArgs,
    /// The search.
    #[command(flatten)]
    pub search: SearchArgs,
    /// Write the path as a GeoJSON Feature (RFC 7946: WGS 84 longitude/latitude).
    #[arg(long, value_name = "F")]
    pub geojson: Option<PathBuf>,
    /// Write the GeoJSON in the raster's map coordinates instead, with a legacy `crs` member
    /// (GeoJSON 2008, not RFC 7946; GDAL and QGIS read the CRS from it).
    #[arg(long, requires = "geojson")]
    pub geojson_native: bool,
    /// Write the path as CSV, one row per step.
    #[arg(long, value_name = "F")]
    pub csv: Option<PathBuf>,
    /// Render terrain, expanded cells and path to PNG.
    #[arg(long, value_name = "F")]
    pub png: Option<PathBuf>,
    /// Render the same to SVG.
    #[arg(long, value_name = "F")]
    pub svg: Option<PathBuf>,
    /// Long side of the PNG/SVG picture in pixels [default: 1200].
    #[arg(long, value_name = "PX", value_parser = clap::value_parser!(u32).range(240..=16384))]
    pub png_size: Option<u32>,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// `lstar scen`.
#[derive(Debug, Args)]
pub struct ScenArgs {
    /// `.scen` files, or directories searched for them.
    #[arg(required = true)]
    pub inputs: Vec<PathBuf>,
    /// Where the `.map` files are (default: beside each `.scen`, or a sibling `maps` tree).
    #[arg(long, value_name = "DIR")]
    pub maps: Option<PathBuf>,
    /// The search.
    #[arg(long, value_enum, default_value_t = AlgorithmArg::Lstar)]
    pub algorithm: AlgorithmArg,
    /// Run every algorithm in turn and report them side by side.
    #[arg(long)]
    pub all_algorithms: bool,
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "N")]
    pub jobs: Option<usize>,
    /// Largest accepted |length − optimum|, on top of the printed precision.
    #[arg(long, default_value_t = 1e-4, value_name = "E")]
    pub tolerance: f64,
    /// Run only every Nth problem of each file (its 1st, N+1st, …): a quicker check of a
    /// large set that still covers every map and every length bucket.
    #[arg(long, default_value_t = 1, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub every: u64,
    /// Print a JSON summary.
    #[arg(long)]
    pub json: bool,
}

/// `lstar bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// A small run, for CI.
    #[arg(long)]
    pub quick: bool,
    /// Largest grid side of the scaling part (default 8192; --quick: 256).
    #[arg(long, value_name = "N")]
    pub max_side: Option<usize>,
    /// Repetitions per measurement; the median is reported.
    #[arg(long, default_value_t = 3, value_name = "N")]
    pub repeat: usize,
    /// Seed of the generated terrain.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Directory for bench.csv, bench-accesses.svg and bench-time.svg.
    #[arg(long, default_value = "bench-out")]
    pub out: PathBuf,
    /// Print the rows as JSON.
    #[arg(long)]
    pub json: bool,
}

/// `lstar info`.
#[derive(Debug, Args)]
pub struct InfoArgs {
    /// The map or DEM.
    pub map: PathBuf,
    /// The terrain and cost model the forbidden shares are computed under.
    #[command(flatten)]
    pub model: ModelArgs,
    /// The cost function (a table's cut slopes forbid moves too).
    #[command(flatten)]
    pub cost: crate::cost_args::CostArgs,
    /// Barriers.
    #[command(flatten)]
    pub barriers: crate::barrier_args::BarrierArgs,
    /// Friction.
    #[command(flatten)]
    pub friction: crate::friction_args::FrictionArgs,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// The sample type of a cost raster.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum CostTypeArg {
    /// 64-bit floats (the default).
    F64,
    /// 32-bit floats: half the file, about 7 significant digits.
    F32,
}

/// The open list of a cost search.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum QueueArg {
    /// Dial's bucket queue (L* with w = 0): exact, O(1) per operation.
    Buckets,
    /// A binary heap, for comparison.
    Heap,
}

/// The flags every cost-surface command (`cost`, `path`, `corridor`) shares: the terrain and
/// cost model, the cost function, and `--json`.
#[derive(Debug, Args)]
pub struct SurfaceModelArgs {
    /// The terrain and cost model.
    #[command(flatten)]
    pub model: ModelArgs,
    /// The cost function.
    #[command(flatten)]
    pub cost: crate::cost_args::CostArgs,
    /// Barriers, as `plan` takes them.
    #[command(flatten)]
    pub barriers: crate::barrier_args::BarrierArgs,
    /// Friction, as `plan` takes it.
    #[command(flatten)]
    pub friction: crate::friction_args::FrictionArgs,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// `lstar cost`.
#[derive(Debug, Args)]
pub struct SurfaceArgs {
    /// The DEM.
    pub dem: PathBuf,
    /// A source cell as COL,ROW (repeatable).
    #[arg(long, value_name = "C,R")]
    pub from: Vec<String>,
    /// A source in map coordinates X,Y (repeatable).
    #[arg(long, value_name = "X,Y", allow_hyphen_values = true)]
    pub from_xy: Vec<String>,
    /// Sources from a file: CSV of col,row (or x,y under an `x,y` header), GeoJSON points, or
    /// a raster on the DEM's grid whose cells other than 0 and nodata are sources (then
    /// `--allocation` writes their values, as zones; its cells on obstacles are skipped with a
    /// warning).
    #[arg(long, value_name = "FILE")]
    pub sources: Option<PathBuf>,
    /// The accumulated-cost GeoTIFF to write (nodata -1 where not reached).
    #[arg(long, value_name = "COST.tif")]
    pub out: PathBuf,
    /// Also write the backlinks (u8: 0 source, 1-16 the move taken, 255 not reached).
    #[arg(long, value_name = "B.tif")]
    pub backlinks: Option<PathBuf>,
    /// Also write the allocation (u32: 1-based source number, or the source cell's value for a
    /// raster of sources; 0 not reached).
    #[arg(long, value_name = "A.tif")]
    pub allocation: Option<PathBuf>,
    /// Accumulate the cost of travelling from each cell to its nearest source (over reversed
    /// moves) rather than from the sources: where climbing and descending cost differently,
    /// "time to reach the hut" is not "time from the hut". Backlinks then point on towards the
    /// source and `lstar path` walks them in travel order.
    #[arg(long)]
    pub toward: bool,
    /// Settle nothing beyond this cost.
    #[arg(long, value_name = "X")]
    pub max_cost: Option<f64>,
    /// Stop once these cells are settled (repeatable).
    #[arg(long, value_name = "C,R")]
    pub to: Vec<String>,
    /// Targets in map coordinates (repeatable).
    #[arg(long, value_name = "X,Y", allow_hyphen_values = true)]
    pub to_xy: Vec<String>,
    /// Sample type of the cost raster.
    #[arg(long, value_enum, default_value_t = CostTypeArg::F64)]
    pub cost_type: CostTypeArg,
    /// Write isochrones (contour lines of the cost) as GeoJSON.
    #[arg(long, value_name = "F.geojson")]
    pub isochrones: Option<PathBuf>,
    /// Isochrone levels, increasing.
    #[arg(long, value_name = "L1,L2,…", value_delimiter = ',')]
    pub levels: Vec<f64>,
    /// Isochrones as bands (polygons between levels) instead of lines.
    #[arg(long)]
    pub bands: bool,
    /// Render the surface over the hillshade, with isochrones and sources, to PNG.
    #[arg(long, value_name = "F.png")]
    pub png: Option<PathBuf>,
    /// Long side of the PNG picture in pixels [default: 1200].
    #[arg(long, value_name = "PX", requires = "png", value_parser = clap::value_parser!(u32).range(240..=16384))]
    pub png_size: Option<u32>,
    /// The open list.
    #[arg(long, value_enum, default_value_t = QueueArg::Buckets)]
    pub queue: QueueArg,
    /// Refuse rasters whose run would need more memory than this, in GiB [default: this
    /// machine's memory, or its container's limit; 24 where neither can be read].
    #[arg(long, value_name = "GIB")]
    pub max_memory: Option<f64>,
    /// The terrain, the cost model and function, and `--json`.
    #[command(flatten)]
    pub common: SurfaceModelArgs,
}

/// `lstar path`.
#[derive(Debug, Args)]
pub struct PathArgs {
    /// A backlink GeoTIFF written by `lstar cost --backlinks`.
    pub backlinks: PathBuf,
    /// The DEM the backlinks were computed on (for heights, costs and georeferencing).
    #[arg(long, value_name = "DEM")]
    pub dem: PathBuf,
    /// A cell to walk from, as COL,ROW (repeatable: one path per cell, from one search).
    #[arg(long, value_name = "C,R")]
    pub from: Vec<String>,
    /// A cell to walk from, in map coordinates X,Y (repeatable).
    #[arg(long, value_name = "X,Y", allow_hyphen_values = true)]
    pub from_xy: Vec<String>,
    /// A file of cells to walk from, as `cost --sources` reads: CSV of col,row (or x,y under an
    /// x,y header), GeoJSON points, or a raster whose marked cells (other than 0 and nodata)
    /// are walked from, skipping with a warning those the backlinks did not reach.
    #[arg(long, value_name = "FILE")]
    pub points: Option<PathBuf>,
    /// Write the path as a GeoJSON Feature with the properties `plan` writes (several paths, or
    /// any from `--points`: a FeatureCollection, one Feature per cell in the order given).
    #[arg(long, value_name = "F")]
    pub geojson: Option<PathBuf>,
    /// The cost model the backlinks were computed with, and `--json`.
    #[command(flatten)]
    pub common: SurfaceModelArgs,
}

/// `lstar corridor`.
#[derive(Debug, Args)]
pub struct CorridorArgs {
    /// The DEM.
    pub dem: PathBuf,
    /// One end.
    #[command(flatten)]
    pub start: StartArgs,
    /// The other end.
    #[command(flatten)]
    pub goal: GoalArgs,
    /// The corridor GeoTIFF: cost(A→u) + cost(u→B) − cost(A→B) per cell (nodata -1).
    #[arg(long, value_name = "C.tif")]
    pub out: PathBuf,
    /// Keep only cells within this percentage of the optimum (others nodata).
    #[arg(long, value_name = "PCT")]
    pub within: Option<f64>,
    /// Also write the mask of those cells (u8: 1 within, 0 not).
    #[arg(long, value_name = "M.tif", requires = "within")]
    pub mask: Option<PathBuf>,
    /// Render the corridor over the hillshade, with A and B, to PNG.
    #[arg(long, value_name = "F.png")]
    pub png: Option<PathBuf>,
    /// Long side of the PNG picture in pixels [default: 1200].
    #[arg(long, value_name = "PX", requires = "png", value_parser = clap::value_parser!(u32).range(240..=16384))]
    pub png_size: Option<u32>,
    /// Refuse rasters whose run would need more memory than this, in GiB [default: this
    /// machine's memory, or its container's limit; 24 where neither can be read].
    #[arg(long, value_name = "GIB")]
    pub max_memory: Option<f64>,
    /// The terrain, the cost model and function, and `--json`.
    #[command(flatten)]
    pub common: SurfaceModelArgs,
}

fn parse_connectivity(text: &str) -> Result<u8, String> {
    match text {
        "4" => Ok(4),
        "8" => Ok(8),
        "16" => Ok(16),
        _ => Err(format!("expected 4, 8 or 16, got {text:?}")),
    }
}

/// `lstar costs`.
#[derive(Debug, Args)]
pub struct CostsArgs {
    /// Print the list as JSON.
    #[arg(long)]
    pub json: bool,
}
