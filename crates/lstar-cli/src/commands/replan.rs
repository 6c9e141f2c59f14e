//! `lstar replan`: a drive where the map changes as the robot goes, replanned incrementally.
//!
//! # The changes file
//! CSV, one change per line: `step,col,row,kind[,value]`. Blank lines, lines starting with `#`
//! and a header line starting with `step` are skipped. Steps are integers ≥ 1, in
//! non-decreasing order. Kinds:
//! - `obstacle`: the cell becomes an obstacle;
//! - `free`: the cell is no longer an obstacle (unless its height is nodata);
//! - `height`: the cell's height becomes `value` (raster units; `nan` for nodata);
//! - `friction`: the cell's friction becomes `value` (`nan` for an obstacle; needs
//!   `--friction`, and a value the friction mode takes: `> 0` to multiply, `≥ 0` for r.walk);
//! - `start`: the robot is at this cell at this step (instead of advancing along its path).
//!
//! Before each step the robot advances `--advance` cells along its current path unless the step
//! has a `start` line; then the step's changes apply and the path is replanned.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{anyhow, bail, Context, Result};
use clap::Args;
use lstar_core::rng::SplitMix64;
use lstar_io::export::{to_geojson, GeoJsonOptions, SearchLabel};
use lstar_terrain::functions::CostVisitor;
use lstar_terrain::{
    CellChange, Change, MoveCost, PathMetrics, Raster, ReplanError, ReplanStep, Replanner,
    TerrainSpace,
};
use serde_json::{json, Value};

use crate::cli::{Cli, ModelArgs};
use crate::config::{parse_pair, ModelConfig};
use crate::exit::Exit;
use crate::generate::{fractal, FractalSpec};
use crate::interrupt;
use crate::output::write_atomic;

/// The `--help` epilogue: the changes format and the exit codes.
pub const HELP: &str = "\
Changes file (--changes): CSV, one change per line, step,col,row,kind[,value]
  kind: obstacle | free | height (value: the new height, nan for nodata) |
  friction (value: the new friction, nan for an obstacle; needs --friction, > 0
  with --friction-mode multiply, >= 0 with rwalk) | start (the robot is at
  col,row at this step). Steps start at 1 and must not decrease;
  '#' comments, blank lines and a 'step,...' header are skipped. Without a start
  line the robot advances --advance cells along its path before each step.

Exit codes:
  0    a path at the last step
  1    no path at the last step (the goal became unreachable)
  2    bad input or usage (a cell outside the raster, a start on an obstacle,
       a bad line in the changes file: its number is named)
  130  interrupted (Ctrl-C): the steps so far are printed, no file is written";

/// `lstar replan`.
#[derive(Debug, Args)]
pub struct ReplanArgs {
    /// The map or DEM (not with --demo).
    #[arg(required_unless_present = "demo")]
    pub map: Option<PathBuf>,
    /// Start cell as COL,ROW.
    #[arg(long, value_name = "C,R")]
    pub from: Option<String>,
    /// Goal cell as COL,ROW.
    #[arg(long, value_name = "C,R")]
    pub to: Option<String>,
    /// The changes per step (CSV: `step,col,row,kind[,value]`; see `lstar replan --help`).
    #[arg(long, value_name = "FILE", conflicts_with = "rover")]
    pub changes: Option<PathBuf>,
    /// Simulate a rover that discovers hidden obstacles within --sensor cells as it drives.
    #[arg(long)]
    pub rover: bool,
    /// A generated 512 x 512 fractal DEM, with a rover scenario across it unless --changes.
    #[arg(long, conflicts_with = "map")]
    pub demo: bool,
    /// Rover: sensor radius in cells.
    #[arg(long, default_value_t = 20)]
    pub sensor: usize,
    /// Rover: the most steps to drive.
    #[arg(long, default_value_t = 200)]
    pub steps: usize,
    /// Rover: hidden obstacle blobs per 10 000 cells.
    #[arg(long, default_value_t = 4.0)]
    pub density: f64,
    /// Rover: seed of the hidden obstacles (and of the --demo DEM).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Cells the robot advances along its path per step.
    #[arg(long, default_value_t = 5)]
    pub advance: usize,
    /// The terrain and cost model.
    #[command(flatten)]
    pub model: ModelArgs,
    /// Friction (its cells may change: `friction` lines of --changes).
    #[command(flatten)]
    pub friction: crate::friction_args::FrictionArgs,
    /// The move cost function.
    #[command(flatten)]
    pub cost: crate::cost_args::CostArgs,
    /// Write every step's path as a GeoJSON FeatureCollection (one Feature per step).
    #[arg(long, value_name = "F")]
    pub geojson: Option<PathBuf>,
    /// Write the changes the rover discovered, in the --changes format (replayable).
    #[arg(long, value_name = "F")]
    pub write_changes: Option<PathBuf>,
}

/// One step of a changes file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StepChanges {
    /// The step number (≥ 1).
    pub step: usize,
    /// Where the robot is, if the file says.
    pub start: Option<(usize, usize)>,
    /// The cells that change.
    pub changes: Vec<CellChange>,
}

/// Parses a changes file (see the module docs), checking every cell against the raster size.
///
/// # Errors
/// A message naming the file, the line and what was expected.
pub fn parse_changes(text: &str, file: &Path, size: (usize, usize)) -> Result<Vec<StepChanges>> {
    let mut steps: Vec<StepChanges> = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') || (n == 0 && line.starts_with("step")) {
            continue;
        }
        let (step, start, change) = parse_line(line, size)
            .with_context(|| format!("{} line {}: {line:?}", file.display(), n + 1))?;
        match steps.last_mut() {
            Some(last) if last.step == step => {}
            Some(last) if last.step > step => bail!(
                "{} line {}: step {step} comes after step {} (steps must not decrease)",
                file.display(),
                n + 1,
                last.step
            ),
            _ => steps.push(StepChanges {
                step,
                ..StepChanges::default()
            }),
        }
        if let Some(last) = steps.last_mut() {
            if let Some(cell) = start {
                last.start = Some(cell);
            }
            last.changes.extend(change);
        }
    }
    Ok(steps)
}

type Line = (usize, Option<(usize, usize)>, Option<CellChange>);

fn parse_line(line: &str, (width, height): (usize, usize)) -> Result<Line> {
    let fields: Vec<&str> = line.split(',').map(str::trim).collect();
    if !(4..=5).contains(&fields.len()) {
        bail!(
            "expected step,col,row,kind[,value], got {} fields",
            fields.len()
        );
    }
    let number = |i: usize, what: &str| -> Result<usize> {
        fields[i]
            .parse()
            .map_err(|_| anyhow!("{what} {:?} is not a whole number >= 0", fields[i]))
    };
    let step = number(0, "step")?;
    if step == 0 {
        bail!("steps start at 1 (step 0 is the first plan)");
    }
    let (col, row) = (number(1, "column")?, number(2, "row")?);
    if col >= width || row >= height {
        bail!("cell ({col}, {row}) is outside the {width} x {height} raster");
    }
    let value = fields.get(4).copied();
    let change = match (fields[3], value) {
        ("start", None) => return Ok((step, Some((col, row)), None)),
        ("obstacle", None) => Change::Obstacle(true),
        ("free", None) => Change::Obstacle(false),
        ("height", Some(v)) => Change::Height(
            v.parse()
                .map_err(|_| anyhow!("height {v:?} is not a number"))?,
        ),
        ("friction", Some(v)) => Change::Friction(
            v.parse()
                .map_err(|_| anyhow!("friction {v:?} is not a number"))?,
        ),
        (kind @ ("height" | "friction"), None) => {
            bail!("a {kind} change needs a value (step,col,row,{kind},VALUE)")
        }
        (kind @ ("start" | "obstacle" | "free"), Some(_)) => bail!("{kind} takes no value"),
        (kind, _) => {
            bail!("unknown kind {kind:?}: expected obstacle, free, height, friction or start")
        }
    };
    Ok((step, None, Some(CellChange { col, row, change })))
}

/// Hidden obstacles a rover finds when it comes within sensor range (the rover scenario, also
/// used by the replanning benchmark).
pub struct Hidden {
    cells: Vec<(usize, usize)>,
    found: Vec<bool>,
}

impl Hidden {
    /// Discs of radius 1–5 cells at random places, `per_10k` per 10 000 cells, none on the
    /// goal.
    pub fn generate(raster: &Raster<f32>, per_10k: f64, seed: u64, goal: (usize, usize)) -> Self {
        let (w, h) = (raster.width(), raster.height());
        let mut rng = SplitMix64::new(seed);
        #[allow(clippy::cast_precision_loss, clippy::cast_possible_truncation)]
        #[allow(clippy::cast_sign_loss)]
        let blobs = ((w * h) as f64 * per_10k / 1e4).round() as usize;
        let mut cells = Vec::new();
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        #[allow(clippy::cast_precision_loss)]
        for _ in 0..blobs {
            let (c, r) = (
                (rng.next_f64() * w as f64) as usize,
                (rng.next_f64() * h as f64) as usize,
            );
            let radius = 1 + (rng.next_f64() * 5.0) as usize;
            for rr in r.saturating_sub(radius)..(r + radius + 1).min(h) {
                for cc in c.saturating_sub(radius)..(c + radius + 1).min(w) {
                    let (dc, dr) = (cc.abs_diff(c), rr.abs_diff(r));
                    if dc * dc + dr * dr <= radius * radius && (cc, rr) != goal {
                        cells.push((cc, rr));
                    }
                }
            }
        }
        cells.sort_unstable();
        cells.dedup();
        let found = vec![false; cells.len()];
        Self { cells, found }
    }

    /// The hidden cells within `radius` of `at` not found before, except `at` itself.
    pub fn reveal(&mut self, at: (usize, usize), radius: usize) -> Vec<CellChange> {
        let mut out = Vec::new();
        for (cell, found) in self.cells.iter().zip(&mut self.found) {
            let (dc, dr) = (cell.0.abs_diff(at.0), cell.1.abs_diff(at.1));
            if !*found && *cell != at && dc * dc + dr * dr <= radius * radius {
                *found = true;
                out.push(CellChange {
                    col: cell.0,
                    row: cell.1,
                    change: Change::Obstacle(true),
                });
            }
        }
        out
    }
}

/// What one step printed and wrote.
struct StepRecord {
    step: usize,
    start: (usize, usize),
    result: ReplanStep,
    changed: usize,
    ms: f64,
    feature: Option<Value>,
}

fn feature_of<C: MoveCost>(
    space: &TerrainSpace<'_, C>,
    step: usize,
    result: &ReplanStep,
) -> Result<Option<Value>> {
    let Some(path) = &result.path else {
        return Ok(None);
    };
    let metrics = PathMetrics::compute(space, path)?;
    let label = SearchLabel {
        algorithm: "dstar-lite",
        expansions: result.stats.expansions,
    };
    let text = to_geojson(
        &metrics,
        &space.raster().crs,
        &label,
        &GeoJsonOptions {
            cost_unit: Some(space.cost_function().unit().symbol()),
            ..GeoJsonOptions::default()
        },
    )?;
    let mut value: Value = serde_json::from_str(&text)?;
    if let Some(props) = value.get_mut("properties").and_then(Value::as_object_mut) {
        props.insert("step".into(), json!(step));
        props.insert("fresh".into(), json!(result.fresh));
    }
    Ok(Some(value))
}

/// Where the scenario's steps come from.
enum Source {
    File(std::iter::Peekable<std::vec::IntoIter<StepChanges>>),
    Rover {
        hidden: Hidden,
        radius: usize,
        left: usize,
    },
}

impl Source {
    fn next(&mut self, step: usize, at: (usize, usize)) -> Option<StepChanges> {
        match self {
            // Steps the file skips change nothing; the drive ends with the file's last step.
            Self::File(steps) => match steps.peek() {
                Some(next) if next.step > step => Some(StepChanges {
                    step,
                    ..StepChanges::default()
                }),
                _ => steps.next(),
            },
            Self::Rover {
                hidden,
                radius,
                left,
            } => {
                if *left == 0 {
                    return None;
                }
                *left -= 1;
                Some(StepChanges {
                    step,
                    start: None,
                    changes: hidden.reveal(at, *radius),
                })
            }
        }
    }
}

/// Runs `lstar replan`.
///
/// # Errors
/// Bad flags or input files (exit 2).
pub fn run(args: &ReplanArgs, cli: &Cli) -> Result<Exit> {
    // From here on Ctrl-C sets the flag (and exits 130) rather than killing the process.
    interrupt::flag();
    check_output_paths(args)?;
    let model = ModelConfig::from_args(&args.model, cli.max_cells)?;
    let raster = match &args.map {
        Some(map) if !args.demo => super::plan::load(map, &model, cli.quiet)?,
        _ => fractal(&FractalSpec::square(512, args.seed)).map_err(|e| anyhow!(e))?,
    };
    let (w, h) = (raster.width(), raster.height());
    let cell = |flag: &str, text: &Option<String>, default: (usize, usize)| -> Result<_> {
        match text {
            Some(t) => parse_pair(flag, t),
            None if args.demo => Ok(default),
            None => bail!("give {flag} C,R"),
        }
    };
    let from = cell("--from", &args.from, (8, 8))?;
    let to = cell("--to", &args.to, (w.saturating_sub(9), h.saturating_sub(9)))?;
    let source = if let Some(file) = &args.changes {
        let text = std::fs::read_to_string(file)
            .with_context(|| format!("cannot read {}", file.display()))?;
        Source::File(parse_changes(&text, file, (w, h))?.into_iter().peekable())
    } else if args.rover || args.demo {
        Source::Rover {
            hidden: Hidden::generate(&raster, args.density, args.seed, to),
            radius: args.sensor,
            left: args.steps,
        }
    } else {
        bail!("give --changes FILE, --rover or --demo");
    };
    let mut model = model;
    args.friction
        .apply(&raster, &model.read, cli.quiet, &mut model.options)?;
    args.cost.resolve(&model.model)?.with_cost(Drive {
        args,
        raster: &raster,
        model: &model,
        source,
        ends: (from, to),
    })
}

/// The drive, for the chosen cost function.
struct Drive<'a> {
    args: &'a ReplanArgs,
    raster: &'a Raster<f32>,
    model: &'a ModelConfig,
    source: Source,
    ends: ((usize, usize), (usize, usize)),
}

impl CostVisitor<Result<Exit>> for Drive<'_> {
    fn visit<C: MoveCost + 'static>(mut self, cost: C) -> Result<Exit> {
        let space = super::cost::space_with(self.raster, self.model, cost)?;
        let (from, to) = self.ends;
        let mut planner = Replanner::new(space, from, to)
            .context("replan")?
            .with_cancel(interrupt::flag());
        let exit = drive(self.args, &mut planner, &mut self.source, from)?;
        Ok(exit.unwrap_or_else(|| {
            eprintln!("lstar: interrupted");
            Exit::Interrupted
        }))
    }
}

/// The changes file line of `c` at `step`.
fn change_line(step: usize, c: &CellChange) -> String {
    let kind = match c.change {
        Change::Obstacle(true) => "obstacle".to_owned(),
        Change::Obstacle(false) => "free".to_owned(),
        Change::Height(z) => format!("height,{z}"),
        Change::Friction(f) => format!("friction,{f}"),
    };
    format!("{step},{},{},{kind}", c.col, c.row)
}

/// The drive, step by step; `None` if Ctrl-C stopped it (nothing is written then).
fn drive<C: MoveCost>(
    args: &ReplanArgs,
    planner: &mut Replanner<'_, C>,
    source: &mut Source,
    from: (usize, usize),
) -> Result<Option<Exit>> {
    let Some(first) = timed(planner, 0, from, 0)? else {
        return Ok(None);
    };
    let mut records = vec![first];
    print_step(&records[0]);
    let mut log = String::from("step,col,row,kind,value\n");
    while records
        .last()
        .is_some_and(|r| r.result.cost.is_some() || args.changes.is_some())
    {
        let last = records.last().expect("one record at least");
        let at = last.start;
        let advanced = last.result.path.as_ref().map_or(at, |p| {
            planner.space().cell(p[args.advance.min(p.len() - 1)])
        });
        let step = last.step + 1;
        let Some(next) = source.next(step, advanced) else {
            break;
        };
        let start = next.start.unwrap_or(advanced);
        planner
            .move_start(start)
            .with_context(|| format!("step {}: cannot move the start", next.step))?;
        let changed = planner
            .update_cells(&next.changes)
            .with_context(|| format!("step {}", next.step))?;
        for c in &next.changes {
            let _ = writeln!(log, "{}", change_line(next.step, c));
        }
        let Some(mut record) = timed(planner, next.step, start, changed)? else {
            return Ok(None);
        };
        record.changed = changed;
        print_step(&record);
        let arrived = start == planner.space().cell(planner.goal());
        records.push(record);
        if arrived {
            break;
        }
    }
    if interrupt::interrupted() {
        return Ok(None);
    }
    write_outputs(args, &records, &log)?;
    let last = records.last().expect("one record at least");
    Ok(Some(if last.result.cost.is_some() {
        Exit::Ok
    } else {
        Exit::NoPath
    }))
}

/// One replan, timed, with its GeoJSON feature; `None` if Ctrl-C cancelled it.
fn timed<C: MoveCost>(
    planner: &mut Replanner<'_, C>,
    step: usize,
    start: (usize, usize),
    changed: usize,
) -> Result<Option<StepRecord>> {
    let t = Instant::now();
    let result = match planner.replan() {
        Ok(result) => result,
        Err(ReplanError::Cancelled) => return Ok(None),
        Err(e) => return Err(e).context(format!("step {step}")),
    };
    let ms = t.elapsed().as_secs_f64() * 1e3;
    let feature = feature_of(planner.space(), step, &result)?;
    Ok(Some(StepRecord {
        step,
        start,
        result,
        changed,
        ms,
        feature,
    }))
}

fn print_step(r: &StepRecord) {
    let cost = r
        .result
        .cost
        .map_or_else(|| "no path".to_owned(), |c| format!("cost {c:.3}"));
    crate::output::outln!(
        "step {:>3}: at ({}, {})  {cost}  touched {}  changed {}  {:.3} ms{}",
        r.step,
        r.start.0,
        r.start.1,
        r.result.stats.expansions,
        r.changed,
        r.ms,
        if r.result.fresh {
            "  (fresh search)"
        } else {
            ""
        }
    );
}

/// Refuses, before any work, an output on an input or on the other output, or in a missing
/// folder.
fn check_output_paths(args: &ReplanArgs) -> Result<()> {
    let mut inputs: Vec<(&str, &Path)> = Vec::new();
    inputs.extend(args.map.as_deref().map(|p| ("the map", p)));
    inputs.extend(args.changes.as_deref().map(|p| ("--changes", p)));
    inputs.extend(args.friction.friction.as_deref().map(|p| ("--friction", p)));
    let mut outputs: Vec<(&str, &Path)> = Vec::new();
    outputs.extend(args.geojson.as_deref().map(|p| ("--geojson", p)));
    outputs.extend(
        args.write_changes
            .as_deref()
            .map(|p| ("--write-changes", p)),
    );
    crate::output::check_outputs(&inputs, &outputs)
}

fn write_outputs(args: &ReplanArgs, records: &[StepRecord], log: &str) -> Result<()> {
    if let Some(file) = &args.geojson {
        let features: Vec<&Value> = records.iter().filter_map(|r| r.feature.as_ref()).collect();
        let value = json!({ "type": "FeatureCollection", "features": features });
        write_atomic(file, serde_json::to_string(&value)?.as_bytes())?;
    }
    if let Some(file) = &args.write_changes {
        write_atomic(file, log.as_bytes())?;
    }
    Ok(())
}
