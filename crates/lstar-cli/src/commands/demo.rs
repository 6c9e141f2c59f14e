//! `lstar demo`: a plan on the embedded real DEM.
//!
//! The DEM is the USGS Jacksboro fault DEM (Tennessee, 3″ cells, public domain, redistributed in
//! matplotlib's sample data), shipped in the repository as `assets/jacksboro_fault_dem.asc`.

use anyhow::{Context, Result};
use lstar::Planner;
use lstar_io::ReadOptions;
use lstar_terrain::{CostModel, Raster};

use crate::cli::{Cli, DemoArgs};
use crate::commands::plan::{plan, print_summary, Outputs};
use crate::config::SearchConfig;
use crate::exit::Exit;
use crate::interrupt;

/// The embedded DEM, as its ESRI ASCII text.
pub const JACKSBORO_ASC: &[u8] = include_bytes!("../../assets/jacksboro_fault_dem.asc");

/// Start and goal of the demo (col, row): from the south-west valley, across the fault ridge, to
/// the north-east; the straight line would climb slopes the 0.85 rule forbids.
pub const DEMO_FROM: (usize, usize) = (20, 320);
/// Goal of the demo.
pub const DEMO_TO: (usize, usize) = (380, 25);

/// The embedded DEM as a raster.
///
/// # Errors
/// Never for the shipped file; a parse error otherwise.
pub fn jacksboro() -> Result<Raster<f32>> {
    lstar_io::asc::parse(JACKSBORO_ASC, None, &ReadOptions::default())
        .context("embedded Jacksboro DEM")
}

/// Runs `lstar demo`.
///
/// # Errors
/// An output directory that cannot be written.
pub fn run(args: &DemoArgs, _cli: &Cli) -> Result<Exit> {
    let raster = jacksboro()?;
    let limit = args.max_slope;
    let model = CostModel::slope_rule()
        .with_slope_limit(limit, limit)
        .context("--max-slope")?;
    let search = SearchConfig::from_args(&args.search, Some(interrupt::flag()))?;
    let planner = |model: CostModel| {
        Planner::builder()
            .model(model)
            .algorithm(search.algorithm)
            .limits(search.limits.clone())
            .metrics(false) // plan() measures the path
            .build_ref(&raster)
    };
    let limited = planner(model)?;
    let paper = plan(
        &planner(CostModel::slope_rule())?,
        DEMO_FROM,
        DEMO_TO,
        &Outputs::default(),
    )?;
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create {}", args.out.display()))?;
    let outputs = Outputs {
        geojson: Some(args.out.join("lstar-demo.geojson")),
        png: Some(args.out.join("lstar-demo.png")),
        png_size: args.png_size,
        title: Some(format!(
            "Jacksboro fault DEM (USGS): least-cost path, slope limit {limit}"
        )),
        // The demo's picture is meant for sharing: a 256-colour PNG is a third of the bytes.
        png_palette: true,
        ..Outputs::default()
    };
    let report = plan(&limited, DEMO_FROM, DEMO_TO, &outputs)?;
    if args.json {
        let mut value = report.to_json(limited.space());
        value["max_slope_limit"] = serde_json::json!(limit);
        value["cost_at_0_85"] = serde_json::json!(paper.metrics.as_ref().map(|m| m.cost));
        crate::output::outln!("{value}");
    } else {
        crate::output::outln!(
            "Jacksboro fault DEM (USGS, {} x {} cells, 3\" ≈ 92 m x 74 m), 8 neighbours, cost = ds + climb",
            raster.width(),
            raster.height()
        );
        print_summary(&report, &format!("slope limit {limit}"));
        if let (Some(a), Some(b)) = (&paper.metrics, &report.metrics) {
            crate::output::outln!(
                "  with the paper's 0.85 limit the route is {:.1} km for cost {:.0}; limit {limit} makes it {:.1} km ({:+.1} %) for cost {:.0}",
                a.planar_length / 1e3,
                a.cost,
                b.planar_length / 1e3,
                100.0 * (b.planar_length / a.planar_length - 1.0),
                b.cost
            );
        }
        for file in [&outputs.png, &outputs.geojson].into_iter().flatten() {
            if file.exists() {
                crate::output::outln!("  wrote {}", file.display());
            }
        }
    }
    Ok(report.exit())
}
