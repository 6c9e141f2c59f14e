//! GRASS GIS r.walk parity: `rwalk` with r.walk's default coefficients and a zero friction map
//! gives r.walk's accumulated cost from one start on the LiDAR DEM of `LSTAR_DATA`, within
//! 1e-6 relative, with 8 and 16 neighbours.
//!
//! Runs GRASS (`grass` on the PATH; `scripts/grass-rwalk-parity.sh` installs it) in a
//! throw-away location. Skips with a message without `LSTAR_DATA` or GRASS, fails under
//! `CI=true`.
//!
//! The accumulated cost on the lstar side comes from a plain Dijkstra from the start until every
//! cell is settled, over the successors and costs of a `TerrainSpace<Rwalk>` (no slope limit:
//! r.walk has none; no corner rule matters, as this DEM has no nodata cell).

#[path = "../../../testing/dijkstra.rs"]
mod dijkstra;
#[path = "../../../testing/external.rs"]
mod external;

use std::borrow::Cow;
use std::path::Path;
use std::process::Command;

use dijkstra::dijkstra_all;
use lstar_terrain::functions::Rwalk;
use lstar_terrain::{CostModel, GeoTransform, Neighbourhood, Raster, TerrainOptions, TerrainSpace};

/// A GRASS ASCII grid (`r.out.ascii`): header `north: … cols:` then rows of values, `*` null.
struct Grid {
    north: f64,
    west: f64,
    res: f64,
    cols: usize,
    rows: usize,
    v: Vec<f64>,
}

fn read_grid(path: &Path) -> Grid {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut head = std::collections::HashMap::new();
    let mut v = Vec::new();
    for line in text.lines() {
        if let Some((k, val)) = line.split_once(':') {
            head.insert(k.trim().to_string(), val.trim().parse::<f64>().unwrap());
        } else {
            v.extend(line.split_whitespace().map(|t| {
                if t == "*" {
                    f64::NAN
                } else {
                    t.parse().unwrap()
                }
            }));
        }
    }
    let (north, south, west) = (head["north"], head["south"], head["west"]);
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let (rows, cols) = (head["rows"] as usize, head["cols"] as usize);
    assert_eq!(v.len(), rows * cols, "{}", path.display());
    #[allow(clippy::cast_precision_loss)]
    let res = (north - south) / rows as f64;
    Grid {
        north,
        west,
        res,
        cols,
        rows,
        v,
    }
}

/// Runs one GRASS module in the location.
fn grass(location: &Path, args: &[&str]) {
    succeed(
        Command::new("grass")
            .arg(location.join("PERMANENT"))
            .arg("--exec")
            .args(args),
    );
}

/// Runs `cmd`, panicking with its stderr if it fails.
fn succeed(cmd: &mut Command) {
    let out = cmd.output().unwrap_or_else(|e| panic!("{cmd:?}: {e}"));
    assert!(
        out.status.success(),
        "{cmd:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// r.walk's accumulated cost (and the DEM as GRASS read it) from the cell (`col`, `row`).
fn run_rwalk(dir: &Path, dem: &Path, col: usize, row: usize) -> (Grid, Grid, Grid) {
    let loc = dir.join("loc");
    succeed(Command::new("grass").arg("-c").arg(dem).arg(&loc).arg("-e"));
    let dem_in = format!("input={}", dem.display());
    grass(&loc, &["r.in.gdal", &dem_in, "output=dem"]);
    grass(&loc, &["g.region", "raster=dem"]);
    grass(
        &loc,
        &[
            "r.mapcalc",
            "expression=friction = if(isnull(dem), null(), double(0))",
        ],
    );
    grass(
        &loc,
        &["r.out.ascii", "input=dem", &out(dir, "dem"), "precision=17"],
    );
    let g = read_grid(&dir.join("dem.asc"));
    #[allow(clippy::cast_precision_loss)]
    let start = format!(
        "start_coordinates={},{}",
        g.west + (col as f64 + 0.5) * g.res,
        g.north - (row as f64 + 0.5) * g.res
    );
    let common = ["elevation=dem", "friction=friction", start.as_str()];
    grass(&loc, &[&["r.walk", "output=walk8"], &common[..]].concat());
    grass(
        &loc,
        &[&["r.walk", "-k", "output=walk16"], &common[..]].concat(),
    );
    for name in ["walk8", "walk16"] {
        let input = format!("input={name}");
        grass(
            &loc,
            &["r.out.ascii", &input, &out(dir, name), "precision=17"],
        );
    }
    (
        g,
        read_grid(&dir.join("walk8.asc")),
        read_grid(&dir.join("walk16.asc")),
    )
}

fn out(dir: &Path, name: &str) -> String {
    format!("output={}", dir.join(format!("{name}.asc")).display())
}

/// The DEM as GRASS read it, as an lstar raster.
fn raster(g: &Grid) -> Raster<f32> {
    #[allow(clippy::cast_possible_truncation)] // FCELL values, printed exactly
    let z = g.v.iter().map(|&v| v as f32).collect();
    let t = GeoTransform {
        origin_x: g.west,
        origin_y: g.north,
        pixel_x: g.res,
        pixel_y: -g.res,
    };
    Raster::new(g.cols, g.rows, z)
        .unwrap()
        .with_geotransform(t)
        .unwrap()
}

fn rwalk_space(dem: &Raster<f32>, n: Neighbourhood, f: Rwalk) -> TerrainSpace<'_, Rwalk> {
    let model = CostModel::slope_rule().without_slope_limit();
    TerrainSpace::with_cost(Cow::Borrowed(dem), n, model, f, &TerrainOptions::default()).unwrap()
}

/// The largest relative difference between two accumulated-cost grids (both finite or both
/// null per cell; the start, 0 in both, is skipped).
fn max_rel_diff(ours: &[f64], theirs: &[f64]) -> f64 {
    ours.iter()
        .zip(theirs)
        .map(|(&a, &b)| {
            if !a.is_finite() || b.is_nan() {
                assert!(
                    !a.is_finite() && b.is_nan(),
                    "reachability differs: {a} vs {b}"
                );
                0.0
            } else if a == 0.0 && b == 0.0 {
                0.0
            } else {
                (a - b).abs() / a.abs().max(b.abs())
            }
        })
        .fold(0.0, f64::max)
}

#[test]
fn rwalk_matches_grass_r_walk() {
    let Some(dem) = external::lstar_data("dem/lidar_dem_1m.tif") else {
        return;
    };
    if Command::new("grass").arg("--version").output().is_err() {
        return external::missing("GRASS GIS (`grass`) is not installed");
    }
    let dir = std::env::temp_dir().join(format!("lstar-rwalk-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let (col, row) = (137, 251);
    let (g, walk8, walk16) = run_rwalk(&dir, &dem, col, row);
    let dem = raster(&g);
    let f = Rwalk::default();
    for (n, theirs) in [
        (Neighbourhood::Eight, &walk8),
        (Neighbourhood::Sixteen, &walk16),
    ] {
        let space = rwalk_space(&dem, n, f);
        let ours = dijkstra_all(&space, space.node(col, row).unwrap());
        let diff = max_rel_diff(&ours, &theirs.v);
        let peak = ours
            .iter()
            .copied()
            .filter(|v| v.is_finite())
            .fold(0.0, f64::max);
        eprintln!(
            "{} neighbours: max relative difference {diff:.3e}, peak cost {peak:.3} s",
            n.len()
        );
        assert!(diff <= 1e-6, "{} neighbours: {diff:e}", n.len());
    }
    // The comparison can tell functions apart: r.walk with another climb coefficient differs.
    let space = rwalk_space(&dem, Neighbourhood::Eight, Rwalk { b: 6.5, ..f });
    let diff = max_rel_diff(
        &dijkstra_all(&space, space.node(col, row).unwrap()),
        &walk8.v,
    );
    assert!(
        diff > 1e-3,
        "b = 6.5 should not match r.walk's b = 6: {diff:e}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
