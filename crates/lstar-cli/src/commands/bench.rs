//! `lstar bench`: the founding paper's list-access experiment (Table III, Figure 1), then the
//! same measurement on grids up to 8192² and beyond.
//!
//! All terrain here is *generated* (seeded fractal relief with lakes, see
//! [`crate::generate`]). Each grid is searched corner to corner by A\* and L\* without the slope
//! rule, and by A\* and L\* with it. Times are medians of `--repeat` runs; counts are exact.

use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use anyhow::{bail, Context, Result};
use lstar_core::{AStar, Algorithm, LStar, Limits, NodeId, Scratch, Stats};
use lstar_terrain::{reachable, CostModel, Neighbourhood, Raster, TerrainSpace};
use serde_json::json;

use crate::cli::{BenchArgs, Cli};
use crate::commands::scen::median_sorted;
use crate::exit::Exit;
use crate::generate::{fractal, FractalSpec};
use crate::output::write_atomic;
use crate::{interrupt, progress};

/// One measured configuration.
#[derive(Clone, Debug)]
pub struct Row {
    /// `paper` (paper units, 5²..50²) or `scale` (metric, 64²..).
    pub part: &'static str,
    /// Grid side.
    pub side: usize,
    /// Cells.
    pub cells: usize,
    /// `astar` or `lstar`.
    pub algorithm: &'static str,
    /// Whether the slope rule is on.
    pub slopes: bool,
    /// Path cost, if found.
    pub cost: Option<f64>,
    /// Search counters.
    pub stats: Stats,
    /// Median search time, ms.
    pub time_ms: f64,
    /// Bytes of search state per cell.
    pub bytes_per_cell: usize,
}

impl Row {
    /// Nanoseconds per expansion.
    pub fn ns_per_expansion(&self) -> f64 {
        #[allow(clippy::cast_precision_loss)]
        let e = self.stats.expansions.max(1) as f64;
        self.time_ms * 1e6 / e
    }

    fn label(&self) -> String {
        format!(
            "{}{}",
            if self.algorithm == "lstar" {
                "L*"
            } else {
                "A*"
            },
            if self.slopes { " + slopes" } else { "" }
        )
    }
}

/// A start near the top-left corner and the reachable cell nearest the bottom-right corner.
///
/// Candidate starts walk down the diagonal until one's component (under the model's move rule)
/// reaches within a quarter of the side of the far corner, so that a start the slope rule walls in
/// does not make a trivial query.
fn corner_query(space: &TerrainSpace<'_>) -> Option<(NodeId, NodeId)> {
    let (w, h) = (space.width(), space.height());
    let near = w.min(h) / 4;
    let mut fallback = None;
    for i in 0..w.min(h) {
        let Some(start) = space.node(i, i).filter(|_| space.is_free(i, i)) else {
            continue;
        };
        let reach = reachable(space, start);
        let Some((goal, shell)) = nearest_reachable(space, &reach, w, h) else {
            continue;
        };
        if shell <= near && goal != start {
            return Some((start, goal));
        }
        fallback = fallback.or(Some((start, goal)));
    }
    fallback
}

/// The reachable cell nearest the bottom-right corner of the `w` × `h` space, and its
/// anti-diagonal distance from it; `None` if `reach` holds no cell.
#[must_use]
pub fn nearest_reachable(
    space: &TerrainSpace<'_>,
    reach: &[bool],
    w: usize,
    h: usize,
) -> Option<(NodeId, usize)> {
    for shell in 0..(w + h) {
        for dc in 0..=shell {
            let dr = shell - dc;
            if dc < w && dr < h {
                let node = space.node(w - 1 - dc, h - 1 - dr)?;
                if reach[node as usize] {
                    return Some((node, shell));
                }
            }
        }
    }
    None
}

fn measure(
    space: &TerrainSpace<'_>,
    algorithm: &Algorithm,
    query: (NodeId, NodeId),
    repeat: usize,
    scratch: &mut Scratch,
) -> Result<(Option<f64>, Stats, f64)> {
    let limits = Limits {
        max_expansions: None,
        cancel: Some(interrupt::flag()),
    };
    let mut times = Vec::with_capacity(repeat);
    let mut last = None;
    for _ in 0..repeat.max(1) {
        let t = Instant::now();
        let result = algorithm.search_with(space, query.0, query.1, scratch, &limits)?;
        times.push(t.elapsed().as_secs_f64() * 1e3);
        if interrupt::interrupted() {
            bail!("interrupted");
        }
        last = Some(result);
    }
    times.sort_unstable_by(f64::total_cmp);
    let result = last.context("no run")?;
    Ok((result.cost(), result.stats, median_sorted(&times)))
}

/// The paper part: grids of 5² to 50² in paper units (10 per orthogonal move), about 10 %
/// obstacles, and heights (the paper's cell weights) scaled so that the 0.85 rule forbids about
/// 15 % of the orthogonal moves.
fn paper_raster(side: usize, seed: u64) -> Result<Raster<f32>> {
    let spec = FractalSpec {
        lake_share: 0.1,
        steep_share: 0.15,
        ..FractalSpec::square(side, seed)
    };
    let raster = fractal(&spec).map_err(anyhow::Error::msg)?;
    // The generator tuned its metric cell size to the limit; rescale heights to 10-unit moves.
    #[allow(clippy::cast_possible_truncation)]
    let to_paper = (10.0 / raster.geotransform.pixel_x) as f32;
    Ok(raster.map(|&z| z * to_paper))
}

fn run_grid(
    part: &'static str,
    raster: &Raster<f32>,
    paper: bool,
    repeat: usize,
    rows: &mut Vec<Row>,
) -> Result<()> {
    let base = if paper {
        CostModel::paper()
    } else {
        CostModel::slope_rule()
    };
    let lstar = Algorithm::LStar(LStar::default());
    let astar = Algorithm::AStar(AStar::default());
    let mut scratch = Scratch::new();
    for slopes in [false, true] {
        let model = if slopes {
            base.clone()
        } else {
            base.clone().without_slope_limit()
        };
        let space = TerrainSpace::new(raster, Neighbourhood::Eight, model)?;
        let Some(query) = corner_query(&space) else {
            continue;
        };
        for algorithm in [&astar, &lstar] {
            let (cost, stats, time_ms) = measure(&space, algorithm, query, repeat, &mut scratch)?;
            rows.push(Row {
                part,
                side: raster.width(),
                cells: raster.len(),
                algorithm: algorithm.name(),
                slopes,
                cost,
                stats,
                time_ms,
                bytes_per_cell: Scratch::bytes_per_node(algorithm),
            });
        }
        // Same space, same query: the two must agree.
        let n = rows.len();
        if let (Some(a), Some(b)) = (rows[n - 2].cost, rows[n - 1].cost) {
            if (a - b).abs() > 1e-9 * a.abs().max(1.0) {
                bail!(
                    "A* and L* disagree on a {}² grid: {a} vs {b}",
                    raster.width()
                );
            }
        }
    }
    Ok(())
}

/// CSV of all rows.
pub fn to_csv(rows: &[Row]) -> String {
    let mut out = String::from(
        "part,side,cells,algorithm,slopes,found,cost,expansions,list_accesses,inserts,relinks,pops,sift_steps,buckets_visited,time_ms,ns_per_expansion,accesses_per_cell,bytes_per_cell\n",
    );
    for r in rows {
        let s = &r.stats;
        #[allow(clippy::cast_precision_loss)]
        let per_cell = s.list_accesses() as f64 / r.cells as f64;
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{:.4},{:.2},{:.4},{}",
            r.part,
            r.side,
            r.cells,
            r.algorithm,
            r.slopes,
            r.cost.is_some(),
            r.cost.map_or_else(String::new, |c| format!("{c:.6}")),
            s.expansions,
            s.list_accesses(),
            s.inserts,
            s.relinks,
            s.pops,
            s.sift_steps,
            s.buckets_visited,
            r.time_ms,
            r.ns_per_expansion(),
            per_cell,
            r.bytes_per_cell
        );
    }
    out
}

/// A log–log line plot as SVG: one series per label, x and y taken from each row.
pub fn plot_svg(rows: &[Row], title: &str, y_label: &str, y: impl Fn(&Row) -> f64) -> String {
    let points: Vec<(String, f64, f64)> = rows
        .iter()
        .filter_map(|r| {
            #[allow(clippy::cast_precision_loss)]
            let x = r.cells as f64;
            let v = y(r);
            (v > 0.0 && v.is_finite()).then(|| (r.label(), x.log10(), v.log10()))
        })
        .collect();
    let mut svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n<text x=\"{}\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">{title}</text>\n",
        Frame::W,
        Frame::H,
        Frame::W / 2.0
    );
    if !points.is_empty() {
        let frame = Frame::around(&points);
        frame.write_axes(&mut svg, y_label);
        frame.write_series(&mut svg, &points);
    }
    svg.push_str("</svg>\n");
    svg
}

/// The plot area of [`plot_svg`]: whole decades of log10 x and y around the points.
struct Frame {
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
}

impl Frame {
    const W: f64 = 720.0;
    const H: f64 = 440.0;
    const L: f64 = 80.0;
    const R: f64 = 170.0;
    const T: f64 = 40.0;
    const B: f64 = 60.0;

    /// The decades holding every `(label, log10 x, log10 y)` point (at least one each way).
    fn around(points: &[(String, f64, f64)]) -> Self {
        let (x0, x1) = points
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.1), b.max(p.1)));
        let (y0, y1) = points
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.2), b.max(p.2)));
        Self {
            x0: x0.floor(),
            x1: x1.ceil().max(x0.floor() + 1.0),
            y0: y0.floor(),
            y1: y1.ceil().max(y0.floor() + 1.0),
        }
    }

    fn px(&self, x: f64) -> f64 {
        Self::L + (x - self.x0) / (self.x1 - self.x0) * (Self::W - Self::L - Self::R)
    }

    fn py(&self, y: f64) -> f64 {
        Self::H - Self::B - (y - self.y0) / (self.y1 - self.y0) * (Self::H - Self::T - Self::B)
    }

    /// The box, a grid line and label per decade, and the axis titles.
    #[allow(clippy::many_single_char_names)] // the margins' usual names
    fn write_axes(&self, svg: &mut String, y_label: &str) {
        let (w, h, l, r, t, b) = (Self::W, Self::H, Self::L, Self::R, Self::T, Self::B);
        let _ = writeln!(
            svg,
            "<rect x=\"{l}\" y=\"{t}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#444\"/>",
            w - l - r,
            h - t - b
        );
        #[allow(clippy::cast_possible_truncation)]
        for e in (self.x0 as i32)..=(self.x1 as i32) {
            let x = self.px(f64::from(e));
            let _ = writeln!(svg, "<line x1=\"{x}\" y1=\"{t}\" x2=\"{x}\" y2=\"{}\" stroke=\"#ddd\"/><text x=\"{x}\" y=\"{}\" text-anchor=\"middle\">1e{e}</text>", h - b, h - b + 16.0);
        }
        #[allow(clippy::cast_possible_truncation)]
        for e in (self.y0 as i32)..=(self.y1 as i32) {
            let y = self.py(f64::from(e));
            let _ = writeln!(svg, "<line x1=\"{l}\" y1=\"{y}\" x2=\"{}\" y2=\"{y}\" stroke=\"#ddd\"/><text x=\"{}\" y=\"{}\" text-anchor=\"end\">1e{e}</text>", w - r, l - 6.0, y + 4.0);
        }
        let _ = writeln!(
            svg,
            "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">cells (nodes)</text>",
            (l + w - r) / 2.0,
            h - 18.0
        );
        let _ = writeln!(
            svg,
            "<text transform=\"translate(18,{}) rotate(-90)\" text-anchor=\"middle\">{y_label}</text>",
            (t + h - b) / 2.0
        );
    }

    /// One coloured polyline with dots per label, and its legend entry.
    fn write_series(&self, svg: &mut String, points: &[(String, f64, f64)]) {
        let colours = ["#d62728", "#1f77b4", "#ff7f0e", "#2ca02c"];
        let mut labels: Vec<String> = points.iter().map(|p| p.0.clone()).collect();
        labels.dedup();
        labels.sort();
        labels.dedup();
        for (i, label) in labels.iter().enumerate() {
            let colour = colours[i % colours.len()];
            let series: Vec<String> = points
                .iter()
                .filter(|p| &p.0 == label)
                .map(|p| format!("{:.1},{:.1}", self.px(p.1), self.py(p.2)))
                .collect();
            let _ = writeln!(
                svg,
                "<polyline fill=\"none\" stroke=\"{colour}\" stroke-width=\"2\" points=\"{}\"/>",
                series.join(" ")
            );
            for p in &series {
                let (cx, cy) = p.split_once(',').unwrap_or(("0", "0"));
                let _ = writeln!(
                    svg,
                    "<circle cx=\"{cx}\" cy=\"{cy}\" r=\"3\" fill=\"{colour}\"/>"
                );
            }
            #[allow(clippy::cast_precision_loss)]
            let ly = Self::T + 16.0 + 20.0 * i as f64;
            let x = Self::W - Self::R;
            let _ = writeln!(svg, "<line x1=\"{}\" y1=\"{ly}\" x2=\"{}\" y2=\"{ly}\" stroke=\"{colour}\" stroke-width=\"2\"/><text x=\"{}\" y=\"{}\">{label}</text>", x + 12.0, x + 36.0, x + 42.0, ly + 4.0);
        }
    }
}

fn print_table(rows: &[Row]) {
    crate::output::outln!(
        "{:<6} {:>6} {:>10} {:<12} {:>12} {:>14} {:>10} {:>9} {:>10}",
        "part",
        "side",
        "cells",
        "search",
        "expansions",
        "list accesses",
        "time ms",
        "ns/exp",
        "acc/cell"
    );
    for r in rows {
        #[allow(clippy::cast_precision_loss)]
        let per_cell = r.stats.list_accesses() as f64 / r.cells as f64;
        crate::output::outln!(
            "{:<6} {:>6} {:>10} {:<12} {:>12} {:>14} {:>10.3} {:>9.1} {:>10.3}",
            r.part,
            r.side,
            r.cells,
            r.label(),
            r.stats.expansions,
            r.stats.list_accesses(),
            r.time_ms,
            r.ns_per_expansion(),
            per_cell
        );
    }
}

/// Runs `lstar bench`.
///
/// # Errors
/// An output directory that cannot be written, or A\* and L\* disagreeing.
pub fn run(args: &BenchArgs, cli: &Cli) -> Result<Exit> {
    interrupt::flag();
    let repeat = if args.quick { 1 } else { args.repeat.max(1) };
    let rows = all_rows(args, cli, repeat)?;
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create {}", args.out.display()))?;
    let out: &Path = &args.out;
    write_atomic(&out.join("bench.csv"), to_csv(&rows).as_bytes())?;
    write_plots(out, &rows)?;
    if args.json {
        let items: Vec<_> = rows
            .iter()
            .map(|r| {
                json!({"part": r.part, "side": r.side, "cells": r.cells, "algorithm": r.algorithm,
                       "slopes": r.slopes, "cost": r.cost, "expansions": r.stats.expansions,
                       "list_accesses": r.stats.list_accesses(), "time_ms": r.time_ms,
                       "ns_per_expansion": r.ns_per_expansion(), "bytes_per_cell": r.bytes_per_cell})
            })
            .collect();
        crate::output::outln!("{}", json!(items));
    } else {
        crate::output::outln!("Generated terrain (seed {}), corner-to-corner queries, medians of {repeat} runs (paper part: {}).", args.seed, repeat.max(5));
        print_table(&rows);
        crate::output::outln!(
            "wrote {}/bench.csv, bench-accesses.svg, bench-accesses-per-cell.svg, bench-time.svg",
            out.display()
        );
    }
    Ok(Exit::Ok)
}

/// The rows of both parts: the founding paper's small grids, then doubling fractal grids.
fn all_rows(args: &BenchArgs, cli: &Cli, repeat: usize) -> Result<Vec<Row>> {
    let max_side = args.max_side.unwrap_or(if args.quick { 256 } else { 8192 });
    let paper_sides: Vec<usize> = (1..=10).map(|i| 5 * i).collect();
    let mut scale_sides = Vec::new();
    let mut side = 64;
    while side <= max_side {
        scale_sides.push(side);
        side *= 2;
    }
    let bar = progress::bar(
        (paper_sides.len() + scale_sides.len()) as u64,
        "bench",
        cli.quiet,
    );
    let mut rows = Vec::new();
    for &side in &paper_sides {
        let raster = paper_raster(side, args.seed)?;
        run_grid("paper", &raster, true, repeat.max(5), &mut rows)?;
        bar.inc(1);
    }
    for &side in &scale_sides {
        if u64::try_from(side * side).unwrap_or(u64::MAX) > cli.max_cells {
            bail!("a {side}² grid exceeds --max-cells {}", cli.max_cells);
        }
        let raster = fractal(&FractalSpec::square(side, args.seed)).map_err(anyhow::Error::msg)?;
        run_grid("scale", &raster, false, repeat, &mut rows)?;
        bar.inc(1);
    }
    bar.finish_and_clear();
    Ok(rows)
}

/// The three SVG plots into `out`.
fn write_plots(out: &Path, rows: &[Row]) -> Result<()> {
    let paper_rows: Vec<Row> = rows.iter().filter(|r| r.part == "paper").cloned().collect();
    #[allow(clippy::cast_precision_loss)]
    let accesses = plot_svg(
        &paper_rows,
        "List accesses, founding paper's grids (generated terrain)",
        "list accesses",
        |r| r.stats.list_accesses() as f64,
    );
    write_atomic(&out.join("bench-accesses.svg"), accesses.as_bytes())?;
    #[allow(clippy::cast_precision_loss)]
    let all_accesses = plot_svg(
        rows,
        "List accesses per cell (generated terrain)",
        "list accesses / cell",
        |r| r.stats.list_accesses() as f64 / r.cells as f64,
    );
    write_atomic(
        &out.join("bench-accesses-per-cell.svg"),
        all_accesses.as_bytes(),
    )?;
    let scale_rows: Vec<Row> = rows.iter().filter(|r| r.part == "scale").cloned().collect();
    let time = plot_svg(
        &scale_rows,
        "Time per expansion (generated terrain)",
        "ns per expansion",
        Row::ns_per_expansion,
    );
    write_atomic(&out.join("bench-time.svg"), time.as_bytes())?;
    Ok(())
}
