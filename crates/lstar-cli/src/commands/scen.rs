//! `lstar scen`: run Moving AI scenarios and check every optimal length.
//!
//! Each map is searched with 8 neighbours, moves of 1 and √2 and no corner cutting, the
//! benchmark's own rules. A length matches when `|cost − optimum|` is within the printed precision
//! of the optimum (half a unit of its last printed decimal) plus `--tolerance`. An optimum of 0
//! between distinct cells (173 problems of the `dao` set) marks a problem with no path: it matches
//! when the search finds none. A problem whose start or goal is a blocked cell (the old
//! `wc3maps512` files hold such lines) is reported on stderr, counted `invalid` and skipped.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{bail, Context, Result};
use lstar::{CellProblem, Error as PlanError, Planner};
use lstar_core::{Algorithm, Limits, Scratch};
use lstar_io::{find_scen_map, MovingAiMap, ScenEntry, Scenario};
use lstar_terrain::{CostModel, Neighbourhood};
use rayon::prelude::*;
use serde_json::{json, Value};

use crate::cli::{Cli, ScenArgs};
use crate::config::algorithm;
use crate::exit::Exit;
use crate::{interrupt, progress};

/// Results of one algorithm on one scenario file.
#[derive(Clone, Debug)]
pub struct MapResult {
    /// The scenario file.
    pub scen: PathBuf,
    /// The map it ran on.
    pub map: PathBuf,
    /// Problems run.
    pub queries: usize,
    /// Problems whose cost differs from the optimum beyond the tolerance.
    pub mismatches: usize,
    /// Problems not run because their start or goal is a blocked cell.
    pub invalid: usize,
    /// Largest |cost − optimum|.
    pub max_abs_error: f64,
    /// Whether the file's version line says `1.0`, the benchmark's older revision.
    pub old_version: bool,
    /// Microseconds per query, in file order.
    pub times_us: Vec<f64>,
    /// Expansions over all queries.
    pub expansions: u64,
    /// The first mismatch, described.
    pub first_mismatch: Option<String>,
}

impl MapResult {
    /// No problem run yet.
    fn empty(scen: &Path, map: &Path, scenario: &Scenario) -> Self {
        Self {
            scen: scen.to_path_buf(),
            map: map.to_path_buf(),
            queries: 0,
            mismatches: 0,
            invalid: 0,
            max_abs_error: 0.0,
            old_version: scenario.version.as_deref() == Some("1.0"),
            times_us: Vec::with_capacity(scenario.entries.len()),
            expansions: 0,
            first_mismatch: None,
        }
    }
}

/// Half a unit of the last decimal `x` is printed with (its shortest round-trip form).
pub fn printed_precision(x: f64) -> f64 {
    let text = format!("{x}");
    let decimals = text.split_once('.').map_or(0, |(_, frac)| frac.len());
    0.5 * 10f64.powi(-i32::try_from(decimals).unwrap_or(15))
}

/// Which problems of a file are run, and how closely their lengths must match.
#[derive(Clone, Copy, Debug)]
pub struct Check {
    /// Largest accepted |length − optimum| on top of the printed precision.
    pub tolerance: f64,
    /// One problem in this many is run (1: all).
    pub every: u64,
}

/// Runs one scenario file with one algorithm (every [`Check::every`]th problem).
///
/// # Errors
/// A missing or broken map, or a problem that lies outside the map. A problem on a blocked cell
/// is no error: it is reported on stderr and counted in [`MapResult::invalid`].
pub fn run_file(
    scen: &Path,
    maps: Option<&Path>,
    algo: &Algorithm,
    check: &Check,
    max_cells: u64,
) -> Result<MapResult> {
    let scenario = Scenario::read(scen)?;
    let map_path = find_scen_map(scen, maps)?;
    let map = MovingAiMap::read(&map_path, max_cells)?;
    let planner = Planner::builder()
        .neighbourhood(Neighbourhood::Eight)
        .model(CostModel::distance())
        .algorithm(*algo)
        .limits(Limits {
            max_expansions: None,
            cancel: Some(interrupt::flag()),
        })
        .metrics(false)
        .build(map.to_raster()?)?;
    let mut scratch = Scratch::new();
    let mut result = MapResult::empty(scen, &map_path, &scenario);
    let every = usize::try_from(check.every).unwrap_or(usize::MAX);
    for (i, entry) in scenario.entries.iter().enumerate().step_by(every) {
        if interrupt::interrupted() {
            break;
        }
        let line = i + 2; // the version line comes first
        let t = Instant::now();
        let cost = match planner.plan(entry.start, entry.goal, &mut scratch) {
            Ok(plan) => {
                result.expansions += plan.stats.expansions;
                plan.cost()
            }
            // No move leaves the start or enters the goal: no path, found without a search.
            Err(PlanError::Cell {
                problem: CellProblem::NoMove,
                ..
            }) => None,
            Err(PlanError::Cell {
                endpoint,
                col,
                row,
                problem: CellProblem::Obstacle,
            }) => {
                eprintln!(
                    "lstar: {}: line {line}: {endpoint} ({col}, {row}) is a blocked cell of {}; \
                     problem skipped, counted invalid",
                    scen.display(),
                    map_path.display()
                );
                result.invalid += 1;
                continue;
            }
            Err(PlanError::Cell {
                endpoint, col, row, ..
            }) => bail!(
                "{}: line {line}: {endpoint} ({col}, {row}) is outside the {} x {} map {}",
                scen.display(),
                map.width,
                map.height,
                map_path.display()
            ),
            Err(err) => return Err(err.into()),
        };
        result.times_us.push(t.elapsed().as_secs_f64() * 1e6);
        result.queries += 1;
        check_cost(&mut result, entry, cost, check.tolerance, line, algo);
    }
    Ok(result)
}

/// Compares one problem's cost with its optimum and records a mismatch.
fn check_cost(
    result: &mut MapResult,
    entry: &ScenEntry,
    cost: Option<f64>,
    tolerance: f64,
    line: usize,
    algo: &Algorithm,
) {
    let expects_no_path = entry.optimal_length <= 0.0 && entry.start != entry.goal;
    let matches = match (cost, expects_no_path) {
        (None, true) => true,
        (Some(cost), false) => {
            let error = (cost - entry.optimal_length).abs();
            result.max_abs_error = result.max_abs_error.max(error);
            error <= printed_precision(entry.optimal_length) + tolerance
        }
        _ => false,
    };
    let cost = cost.unwrap_or(f64::INFINITY);
    if !matches {
        result.mismatches += 1;
        if result.first_mismatch.is_none() {
            result.first_mismatch = Some(format!(
                "line {line}: ({}, {}) -> ({}, {}): {} gives {cost}, optimum {}",
                entry.start.0,
                entry.start.1,
                entry.goal.0,
                entry.goal.1,
                algo.name(),
                entry.optimal_length
            ));
        }
    }
}

/// Totals over several maps.
#[derive(Clone, Debug, Default)]
pub struct Summary {
    /// Problems run.
    pub queries: usize,
    /// Mismatches.
    pub mismatches: usize,
    /// Problems on a blocked cell, not run.
    pub invalid: usize,
    /// Largest |cost − optimum|.
    pub max_abs_error: f64,
    /// Mean µs per query.
    pub mean_us: f64,
    /// Median µs per query.
    pub median_us: f64,
    /// Expansions per second of search time.
    pub expansions_per_s: f64,
}

fn summarize<'a>(results: impl IntoIterator<Item = &'a MapResult>) -> Summary {
    let mut times = Vec::new();
    let mut s = Summary::default();
    let mut expansions = 0u64;
    for r in results {
        s.queries += r.queries;
        s.mismatches += r.mismatches;
        s.invalid += r.invalid;
        s.max_abs_error = s.max_abs_error.max(r.max_abs_error);
        times.extend_from_slice(&r.times_us);
        expansions += r.expansions;
    }
    if !times.is_empty() {
        let total: f64 = times.iter().sum();
        #[allow(clippy::cast_precision_loss)]
        {
            s.mean_us = total / times.len() as f64;
            s.expansions_per_s = expansions as f64 / (total / 1e6).max(1e-12);
        }
        times.sort_unstable_by(f64::total_cmp);
        s.median_us = median_sorted(&times);
    }
    s
}

/// The median of sorted values (0 for none).
pub fn median_sorted(sorted: &[f64]) -> f64 {
    match sorted.len() {
        0 => 0.0,
        n if n % 2 == 1 => sorted[n / 2],
        n => f64::midpoint(sorted[n / 2 - 1], sorted[n / 2]),
    }
}

fn summary_json(s: &Summary) -> Value {
    json!({
        "queries": s.queries,
        "mismatches": s.mismatches,
        "invalid": s.invalid,
        "max_abs_error": s.max_abs_error,
        "mean_us": s.mean_us,
        "median_us": s.median_us,
        "expansions_per_s": s.expansions_per_s,
    })
}

/// Says once that `version 1.0` files come from the benchmark's older revision.
fn note_old_versions(results: &[MapResult]) {
    let old: Vec<&MapResult> = results.iter().filter(|r| r.old_version).collect();
    if let Some(first) = old.first() {
        eprintln!(
            "lstar: note: {} of {} scenario files (first: {}) say `version 1.0`: the older \
             revision of the benchmark, whose optimal lengths followed older corner rules; they \
             are checked here with no corner cutting, so a mismatch in them may come from the \
             rules rather than the search",
            old.len(),
            results.len(),
            first.scen.display()
        );
    }
}

/// Every `.scen` file named, directories searched recursively, sorted.
///
/// # Errors
/// An input that does not exist.
pub fn collect_scen_files(inputs: &[PathBuf]) -> Result<Vec<PathBuf>> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) -> Result<()> {
        for entry in
            std::fs::read_dir(dir).with_context(|| format!("cannot read {}", dir.display()))?
        {
            let path = entry?.path();
            if path.is_dir() {
                walk(&path, out)?;
            } else if path.extension().is_some_and(|e| e == "scen") {
                out.push(path);
            }
        }
        Ok(())
    }
    let mut files = Vec::new();
    for input in inputs {
        if input.is_dir() {
            walk(input, &mut files)?;
        } else if input.is_file() {
            files.push(input.clone());
        } else {
            bail!("{}: no such file or directory", input.display());
        }
    }
    files.sort();
    if files.is_empty() {
        bail!("no .scen file found in the inputs");
    }
    Ok(files)
}

/// Runs `lstar scen`.
///
/// # Errors
/// Bad inputs, missing maps.
pub fn run(args: &ScenArgs, cli: &Cli) -> Result<Exit> {
    let files = collect_scen_files(&args.inputs)?;
    let algorithms = checked_algorithms(args)?;
    let pool = thread_pool(args.jobs)?;
    let check = Check {
        tolerance: args.tolerance,
        every: args.every,
    };
    interrupt::flag();
    let mut by_algorithm = Vec::new();
    for algo in &algorithms {
        let bar = progress::bar(files.len() as u64, algo.name(), cli.quiet);
        let results: Vec<Result<MapResult>> = pool.install(|| {
            files
                .par_iter()
                .map(|f| {
                    let r = run_file(f, args.maps.as_deref(), algo, &check, cli.max_cells);
                    bar.inc(1);
                    r
                })
                .collect()
        });
        bar.finish_and_clear();
        if interrupt::interrupted() {
            eprintln!("lstar: interrupted");
            return Ok(Exit::Interrupted);
        }
        let results: Vec<MapResult> = results.into_iter().collect::<Result<_>>()?;
        by_algorithm.push((*algo, results));
    }
    if let Some((_, results)) = by_algorithm.first() {
        note_old_versions(results);
    }
    let tolerance_note = format!(
        "|cost - optimum| <= printed precision of the optimum + {}",
        args.tolerance
    );
    let mut any_mismatch = false;
    let mut json_rows = Vec::new();
    for (algo, results) in &by_algorithm {
        let total = summarize(results);
        any_mismatch |= total.mismatches > 0;
        if !args.json {
            print_text(algo, results, &total, &tolerance_note);
        }
        json_rows.push(algorithm_json(algo, results, &total));
    }
    if args.json {
        let mut top = json_rows[0].clone();
        top["tolerance"] = json!(tolerance_note);
        top["every"] = json!(args.every);
        if json_rows.len() > 1 {
            top["by_algorithm"] = json!(json_rows);
        }
        crate::output::outln!("{top}");
    }
    Ok(if any_mismatch {
        Exit::Mismatch
    } else {
        Exit::Ok
    })
}

/// The algorithms to run, after checking `--tolerance`.
fn checked_algorithms(args: &ScenArgs) -> Result<Vec<Algorithm>> {
    let algorithms = if args.all_algorithms {
        Algorithm::all().to_vec()
    } else {
        vec![algorithm(args.algorithm, None, None)?]
    };
    if !(args.tolerance.is_finite() && args.tolerance >= 0.0) {
        bail!(
            "--tolerance {}: expected a finite number >= 0",
            args.tolerance
        );
    }
    Ok(algorithms)
}

/// The worker threads: `--jobs` of them, or one per core.
fn thread_pool(jobs: Option<usize>) -> Result<rayon::ThreadPool> {
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(jobs) = jobs {
        if jobs == 0 {
            bail!("--jobs 0: expected at least 1");
        }
        builder = builder.num_threads(jobs);
    }
    builder.build().context("cannot start worker threads")
}

/// The text report of one algorithm: a line per map, then the total.
fn print_text(algo: &Algorithm, results: &[MapResult], total: &Summary, tolerance_note: &str) {
    crate::output::outln!(
        "{} ({} maps; match when {tolerance_note})",
        algo.name(),
        results.len()
    );
    for r in results {
        let s = summarize([r]);
        let name = r
            .scen
            .file_name()
            .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
        crate::output::outln!(
            "  {name:<32} {:>6} queries {:>4} mismatches {:>4} invalid  max err {:.2e}  mean {:>9.1} µs  median {:>9.1} µs  {:>7.1} M exp/s",
            s.queries, s.mismatches, s.invalid, s.max_abs_error, s.mean_us, s.median_us, s.expansions_per_s / 1e6
        );
        if let Some(m) = &r.first_mismatch {
            crate::output::outln!("    first mismatch: {m}");
        }
    }
    crate::output::outln!(
        "  total: {} queries, {} mismatches, {} invalid, max abs error {:.2e}, mean {:.1} µs, median {:.1} µs, {:.1} M expansions/s",
        total.queries, total.mismatches, total.invalid, total.max_abs_error, total.mean_us, total.median_us, total.expansions_per_s / 1e6
    );
}

/// The JSON report of one algorithm: its totals and one row per map.
fn algorithm_json(algo: &Algorithm, results: &[MapResult], total: &Summary) -> Value {
    let per_map: Vec<Value> = results
        .iter()
        .map(|r| {
            let mut v = summary_json(&summarize([r]));
            v["scen"] = json!(r.scen.display().to_string());
            v["map"] = json!(r.map.display().to_string());
            v
        })
        .collect();
    let mut v = summary_json(total);
    v["algorithm"] = json!(algo.name());
    v["per_map"] = json!(per_map);
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn printed_precision_follows_the_decimals() {
        assert!((printed_precision(1.0) - 0.5).abs() < 1e-15);
        assert!((printed_precision(12.34) - 0.005).abs() < 1e-15);
        assert!((printed_precision(0.414_213_56) - 5e-9).abs() < 1e-20);
    }

    #[test]
    fn median_of_even_and_odd() {
        assert!((median_sorted(&[1.0, 2.0, 10.0]) - 2.0).abs() < 1e-15);
        assert!((median_sorted(&[1.0, 2.0, 3.0, 10.0]) - 2.5).abs() < 1e-15);
        assert!(median_sorted(&[]).abs() < 1e-15);
    }
}
