//! `lstar plan`: one least-cost path on a map or DEM, with summaries and exports.

use std::borrow::Cow;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{anyhow, bail, Context, Result};
use lstar::{CellProblem, Endpoint, Error as PlanError, Planner};
use lstar_core::{Limit, NodeId, Outcome, Scratch, Space, Stats};
use lstar_io::{
    GeoJsonCrs, GeoJsonOptions, IoErrorKind, PathSummary, RenderInput, RenderOptions, SearchLabel,
};
use lstar_terrain::functions::{format_cost, CostVisitor};
use lstar_terrain::{reachable, CostUnit, MoveCost, PathMetrics, Raster, TerrainSpace};
use serde_json::{json, Value};

use crate::cli::{Cli, PlanArgs};
use crate::config::{parse_pair, raster_span, ModelConfig, SearchConfig};
use crate::exit::Exit;
use crate::interrupt;
use crate::output::write_atomic;
use crate::progress;

/// Where to write the results of a plan.
#[derive(Clone, Debug, Default)]
pub struct Outputs {
    /// GeoJSON Feature of the path.
    pub geojson: Option<PathBuf>,
    /// Write the GeoJSON in map coordinates (not RFC 7946) instead of WGS 84.
    pub geojson_native: bool,
    /// CSV, one row per step.
    pub csv: Option<PathBuf>,
    /// PNG render.
    pub png: Option<PathBuf>,
    /// SVG render.
    pub svg: Option<PathBuf>,
    /// Long side of the PNG/SVG in pixels (default 1,200).
    pub png_size: Option<u32>,
    /// Title of the PNG/SVG (default "Least-cost path").
    pub title: Option<String>,
    /// A 256-colour PNG (smaller) rather than full RGB.
    pub png_palette: bool,
}

impl Outputs {
    fn wants_render(&self) -> bool {
        self.png.is_some() || self.svg.is_some()
    }

    /// Refuses, before any work, an output on one of `inputs` or on another output, or in a
    /// missing folder ([`crate::output::check_outputs`]).
    ///
    /// # Errors
    /// The first such output, naming its flag.
    pub fn check(&self, inputs: &[(&str, &Path)]) -> Result<()> {
        let files = [
            ("--geojson", &self.geojson),
            ("--csv", &self.csv),
            ("--png", &self.png),
            ("--svg", &self.svg),
        ];
        let outputs: Vec<(&str, &Path)> = files
            .iter()
            .filter_map(|(f, p)| Some((*f, p.as_deref()?)))
            .collect();
        crate::output::check_outputs(inputs, &outputs)
    }
}

/// What a plan produced.
#[derive(Debug)]
pub struct PlanReport {
    /// How the search ended.
    pub outcome: Outcome,
    /// The search counters.
    pub stats: Stats,
    /// Metrics of the path, if found.
    pub metrics: Option<PathMetrics>,
    /// The search (with the O(1) start and goal checks), in milliseconds.
    pub search_ms: f64,
    /// The algorithm's name.
    pub algorithm: &'static str,
    /// Start and goal cells.
    pub from: (usize, usize),
    /// Goal cell.
    pub to: (usize, usize),
    /// Why no search was needed to know there is no path (a start or goal without an allowed
    /// move), if so.
    pub no_move: Option<String>,
    /// The unit of `cost`.
    pub unit: CostUnit,
}

impl PlanReport {
    /// The exit status this outcome maps to.
    pub fn exit(&self) -> Exit {
        match self.outcome {
            Outcome::Found(_) => Exit::Ok,
            Outcome::LimitReached(Limit::Cancelled) => Exit::Interrupted,
            Outcome::Unreachable | Outcome::LimitReached(Limit::Expansions) => Exit::NoPath,
        }
    }

    /// The stable JSON object of `plan --json`.
    pub fn to_json<C: MoveCost>(&self, space: &TerrainSpace<'_, C>) -> Value {
        let m = self.metrics.as_ref();
        let path: Vec<[usize; 2]> = self
            .outcome_path()
            .iter()
            .map(|&n| {
                let (c, r) = space.cell(n);
                [c, r]
            })
            .collect();
        let s = &self.stats;
        json!({
            "found": m.is_some(),
            "outcome": match self.outcome {
                Outcome::Found(_) => "found",
                Outcome::Unreachable => "unreachable",
                Outcome::LimitReached(Limit::Expansions) => "max_expansions",
                Outcome::LimitReached(Limit::Cancelled) => "cancelled",
            },
            "cost": m.map(|m| m.cost),
            "cost_unit": self.unit.symbol(),
            "length": m.map(|m| m.planar_length),
            "surface_length": m.map(|m| m.surface_length),
            "ascent": m.map(|m| m.ascent),
            "descent": m.map(|m| m.descent),
            "max_slope": m.map(|m| m.max_slope),
            "expanded": s.expansions,
            "list_accesses": s.list_accesses(),
            "stats": stats_json(s),
            "path": path,
            "from": [self.from.0, self.from.1],
            "to": [self.to.0, self.to.1],
            "algorithm": self.algorithm,
            "search_ms": self.search_ms,
        })
    }

    fn outcome_path(&self) -> &[NodeId] {
        match &self.outcome {
            Outcome::Found(p) => &p.nodes,
            _ => &[],
        }
    }
}

/// Every counter of [`Stats`], by name.
pub fn stats_json(s: &Stats) -> Value {
    json!({
        "expansions": s.expansions,
        "generated": s.generated,
        "inserts": s.inserts,
        "relinks": s.relinks,
        "pops": s.pops,
        "stale_pops": s.stale_pops,
        "sift_steps": s.sift_steps,
        "buckets_visited": s.buckets_visited,
        "reexpansions": s.reexpansions,
        "peak_open": s.peak_open,
        "ring_growths": s.ring_growths,
        "list_accesses": s.list_accesses(),
    })
}

/// Plans from `from` to `to` with `planner` and writes the requested outputs. A start or goal
/// without an allowed move is a "no path" answer, found without a search.
///
/// # Errors
/// Bad start or goal, a search that cannot start, or an output that cannot be written.
pub fn plan<C: MoveCost>(
    planner: &Planner<'_, C>,
    from: (usize, usize),
    to: (usize, usize),
    outputs: &Outputs,
) -> Result<PlanReport> {
    let space = planner.space();
    let mut scratch = Scratch::new();
    let t = Instant::now();
    let result = planner.plan(from, to, &mut scratch);
    let search_ms = t.elapsed().as_secs_f64() * 1e3;
    let (mut plan, no_move) = match result {
        Ok(plan) => (plan, None),
        Err(
            err @ PlanError::Cell {
                problem: CellProblem::NoMove,
                ..
            },
        ) => (
            lstar::Plan {
                outcome: Outcome::Unreachable,
                metrics: None,
                stats: Stats::default(),
            },
            Some(err.to_string()),
        ),
        Err(err) => return Err(err.into()),
    };
    // Measured after the timing, so that `search_ms` is the search's.
    if let Some(path) = plan.path() {
        plan.metrics = Some(PathMetrics::compute(space, &path.nodes)?);
    }
    let start = planner.node(Endpoint::Start, from)?;
    let expanded: Option<Vec<bool>> = outputs.wants_render().then(|| {
        (0..space.len())
            .map(|i| scratch.expanded(u32::try_from(i).unwrap_or(u32::MAX)))
            .collect()
    });
    let report = PlanReport {
        outcome: plan.outcome,
        stats: plan.stats,
        metrics: plan.metrics,
        search_ms,
        algorithm: planner.algorithm().name(),
        from,
        to,
        no_move,
        unit: space.cost_function().unit(),
    };
    if report.exit() == Exit::Interrupted || interrupt::interrupted() {
        // No partial output after Ctrl-C.
        return Ok(PlanReport {
            outcome: Outcome::LimitReached(Limit::Cancelled),
            ..report
        });
    }
    if write_outputs(space, &report, expanded.as_deref(), outputs, start)? {
        Ok(report)
    } else {
        Ok(PlanReport {
            outcome: Outcome::LimitReached(Limit::Cancelled),
            ..report
        })
    }
}

/// Renders every requested output in memory, then writes them only if Ctrl-C has not been
/// pressed meanwhile. Returns whether they were written.
fn write_outputs<'o, C: MoveCost>(
    space: &TerrainSpace<'_, C>,
    report: &PlanReport,
    expanded: Option<&[bool]>,
    outputs: &'o Outputs,
    start: NodeId,
) -> Result<bool> {
    let mut pending: Vec<(&'o Path, Vec<u8>)> = Vec::new();
    match &report.metrics {
        Some(metrics) => path_files(&space.raster().crs, report, metrics, outputs, &mut pending)?,
        None => {
            for file in outputs.geojson.iter().chain(&outputs.csv) {
                eprintln!("lstar: no path, so {} was not written", file.display());
            }
        }
    }
    if outputs.wants_render() && !interrupt::interrupted() {
        render_files(space, report, expanded, outputs, start, &mut pending)?;
    }
    if interrupt::interrupted() {
        return Ok(false);
    }
    for (file, bytes) in pending {
        write_atomic(file, &bytes)?;
    }
    Ok(true)
}

/// The path's GeoJSON and CSV, as requested.
fn path_files<'o>(
    crs: &lstar_terrain::Crs,
    report: &PlanReport,
    metrics: &lstar_terrain::PathMetrics,
    outputs: &'o Outputs,
    pending: &mut Vec<(&'o Path, Vec<u8>)>,
) -> Result<()> {
    if let Some(file) = &outputs.geojson {
        let label = SearchLabel {
            algorithm: report.algorithm,
            expansions: report.stats.expansions,
        };
        let options = GeoJsonOptions {
            crs: if outputs.geojson_native {
                GeoJsonCrs::Native
            } else {
                GeoJsonCrs::Wgs84
            },
            cost_unit: Some(report.unit.symbol()),
            ..GeoJsonOptions::default()
        };
        let text = lstar_io::export::to_geojson(metrics, crs, &label, &options)
            .map_err(|e| e.with_path(file))?;
        pending.push((file, text.into_bytes()));
    }
    if let Some(file) = &outputs.csv {
        pending.push((file, lstar_io::export::to_csv(metrics).into_bytes()));
    }
    Ok(())
}

/// The PNG and SVG maps, as requested: the path, the expanded cells and the free cells the start
/// cannot reach.
fn render_files<'o, C: MoveCost>(
    space: &TerrainSpace<'_, C>,
    report: &PlanReport,
    expanded: Option<&[bool]>,
    outputs: &'o Outputs,
    start: NodeId,
    pending: &mut Vec<(&'o Path, Vec<u8>)>,
) -> Result<()> {
    let reach = reachable(space, start);
    let unreachable: Vec<bool> = (0..space.len())
        .map(|i| {
            let (c, r) = space.cell(u32::try_from(i).unwrap_or(u32::MAX));
            space.is_free(c, r) && !reach[i]
        })
        .collect();
    let cells: Vec<(usize, usize)> = report
        .metrics
        .iter()
        .flat_map(|m| m.steps.iter().map(|s| (s.col, s.row)))
        .collect();
    let summary = report.metrics.as_ref().map(|m| {
        PathSummary::of(
            m,
            lstar_terrain::MoveCost::unit(space.cost_function()).symbol(),
            report.algorithm,
        )
    });
    let input = RenderInput {
        path: &cells,
        expanded,
        unreachable: Some(&unreachable),
        summary,
        title: outputs.title.as_deref(),
        ..RenderInput::new(space.raster())
    };
    let options = RenderOptions {
        size: outputs.png_size.unwrap_or(lstar_io::render::DEFAULT_SIZE),
        palette: outputs.png_palette,
        ..RenderOptions::default()
    };
    if let Some(file) = &outputs.png {
        pending.push((file, lstar_io::render_png(&input, &options)?));
    }
    if let Some(file) = &outputs.svg {
        pending.push((file, lstar_io::render_svg(&input, &options)?.into_bytes()));
    }
    Ok(())
}

/// Reads a raster with a spinner.
///
/// # Errors
/// The reader's error, naming the file.
pub fn load(path: &Path, model: &ModelConfig, quiet: bool) -> Result<Raster<f32>> {
    let spinner = progress::spinner(&format!("loading {}", path.display()), quiet);
    let raster = lstar_io::read_raster(path, &model.read);
    spinner.finish_and_clear();
    let raster = raster.map_err(|e| match e.kind() {
        IoErrorKind::FileTooLarge { .. } => anyhow!("{e} (the cell budget is --max-cells)"),
        _ => e.into(),
    })?;
    crate::flags::check_cell_size(path, model.read.cell_size, &raster)?;
    Ok(raster)
}

/// The planner of a raster under the model and search flags. It leaves the path metrics to
/// [`plan`], which measures them outside the search's time.
///
/// # Errors
/// Invalid model parameters for this raster.
pub fn planner_of<'r, C: MoveCost>(
    raster: &'r Raster<f32>,
    model: &ModelConfig,
    search: &SearchConfig,
    cost: C,
) -> Result<Planner<'r, C>> {
    Ok(Planner::builder()
        .neighbourhood(model.neighbourhood)
        .model(model.model.clone())
        .options(model.options.clone())
        .algorithm(search.algorithm)
        .limits(search.limits.clone())
        .cost(cost)
        .metrics(false)
        .build_ref(raster)?)
}

/// Builds the search space of a raster.
///
/// # Errors
/// Invalid model parameters for this raster.
pub fn space_of<'r>(raster: &'r Raster<f32>, model: &ModelConfig) -> Result<TerrainSpace<'r>> {
    Ok(TerrainSpace::with_options(
        Cow::Borrowed(raster),
        model.neighbourhood,
        model.model.clone(),
        &model.options,
    )?)
}

fn cell_of_xy(raster: &Raster<f32>, flag: &str, text: &str) -> Result<(usize, usize)> {
    let (x, y): (f64, f64) = parse_pair(flag, text)?;
    raster.map_to_cell(x, y).with_context(|| {
        format!(
            "{flag} {text}: the point is outside the raster, which spans {}",
            raster_span(raster)
        )
    })
}

/// Prints a human summary of a plan.
pub fn print_summary(report: &PlanReport, label: &str) {
    let s = &report.stats;
    match (&report.outcome, &report.metrics) {
        (Outcome::Found(path), Some(m)) => {
            crate::output::outln!(
                "{label}: path of {} cells from ({}, {}) to ({}, {})",
                path.nodes.len(),
                report.from.0,
                report.from.1,
                report.to.0,
                report.to.1
            );
            match report.unit {
                CostUnit::Seconds => {
                    crate::output::outln!(
                        "  {} ({:.1} s)",
                        format_cost(m.cost, report.unit),
                        m.cost
                    );
                }
                CostUnit::Cost => {}
                unit => crate::output::outln!("  {}", format_cost(m.cost, unit)),
            }
            crate::output::outln!(
                "  cost {}  length {:.1} m (surface {:.1} m)  ascent {:.1} m  descent {:.1} m  max slope {:.3}",
                crate::output::cost_text(m.cost), m.planar_length, m.surface_length, m.ascent, m.descent, m.max_slope
            );
        }
        (Outcome::Unreachable, _) => crate::output::outln!(
            "{label}: no path: {}",
            report
                .no_move
                .as_deref()
                .unwrap_or("the goal cannot be reached from the start under this cost model")
        ),
        (Outcome::LimitReached(Limit::Expansions), _) => {
            crate::output::outln!("{label}: no path: stopped at --max-expansions");
        }
        _ => crate::output::outln!("{label}: interrupted"),
    }
    #[allow(clippy::cast_precision_loss)]
    let rate = s.expansions as f64 / (report.search_ms / 1e3).max(1e-9) / 1e6;
    crate::output::outln!(
        "  {}: {} expansions, {} list accesses, {:.2} ms ({rate:.1} M expansions/s)",
        report.algorithm,
        s.expansions,
        s.list_accesses(),
        report.search_ms
    );
}

/// Runs `lstar plan`.
///
/// # Errors
/// Bad flags, unreadable input, bad start or goal, unwritable outputs.
pub fn run(args: &PlanArgs, cli: &Cli) -> Result<Exit> {
    let outputs = Outputs {
        geojson: args.geojson.clone(),
        geojson_native: args.geojson_native,
        csv: args.csv.clone(),
        png: args.png.clone(),
        svg: args.svg.clone(),
        png_size: args.png_size,
        title: args
            .map
            .file_name()
            .map(|n| format!("Least-cost path on {}", n.to_string_lossy())),
        png_palette: false,
    };
    let mut inputs = vec![("the map", args.map.as_path())];
    inputs.extend(crate::commands::cost::model_files(
        &args.barriers,
        &args.friction,
    ));
    outputs.check(&inputs)?;
    let model = ModelConfig::from_args(&args.model, cli.max_cells)?;
    let search = SearchConfig::from_args(&args.search, Some(interrupt::flag()))?;
    let raster = load(&args.map, &model, cli.quiet)?;
    let from = match (&args.start.from, &args.start.from_xy) {
        (Some(text), _) => parse_pair("--from", text)?,
        (None, Some(text)) => cell_of_xy(&raster, "--from-xy", text)?,
        (None, None) => bail!("give the start with --from C,R or --from-xy X,Y"),
    };
    let to = match (&args.goal.to, &args.goal.to_xy) {
        (Some(text), _) => parse_pair("--to", text)?,
        (None, Some(text)) => cell_of_xy(&raster, "--to-xy", text)?,
        (None, None) => bail!("give the goal with --to C,R or --to-xy X,Y"),
    };
    let cost = args.cost.resolve(&model.model)?;
    let mut model = model;
    args.barriers
        .apply(&raster, &model.read, &mut model.options)?;
    args.friction
        .apply(&raster, &model.read, cli.quiet, &mut model.options)?;
    let run = PlanRun {
        args,
        raster: &raster,
        model: &model,
        search: &search,
        outputs: &outputs,
        from,
        to,
    };
    cost.with_cost(run)
}

/// The rest of `lstar plan`, monomorphised on the chosen cost function.
struct PlanRun<'a> {
    args: &'a PlanArgs,
    raster: &'a Raster<f32>,
    model: &'a ModelConfig,
    search: &'a SearchConfig,
    outputs: &'a Outputs,
    from: (usize, usize),
    to: (usize, usize),
}

impl CostVisitor<Result<Exit>> for PlanRun<'_> {
    fn visit<C: MoveCost + 'static>(self, cost: C) -> Result<Exit> {
        let args = self.args;
        let planner = planner_of(self.raster, self.model, self.search, cost)?;
        let report = plan(&planner, self.from, self.to, self.outputs)
            .with_context(|| args.map.display().to_string())?;
        if report.exit() == Exit::Interrupted {
            eprintln!("lstar: interrupted");
            return Ok(Exit::Interrupted);
        }
        if args.json {
            crate::output::outln!("{}", report.to_json(planner.space()));
        } else {
            print_summary(&report, &args.map.display().to_string());
        }
        Ok(report.exit())
    }
}
