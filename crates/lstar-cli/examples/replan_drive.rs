//! Replanning benchmark: a rover drives across a generated DEM and discovers hidden obstacles
//! within its sensor radius; each step is replanned with D* Lite ([`Replanner`]) and, on the same
//! changed map, searched afresh with L* and with A*. Every step's three costs must agree.
//!
//! ```text
//! cargo run --release -p lstar-cli --example replan_drive -- [SIDE] [STEPS] [SENSOR] [ADVANCE]
//! ```
//! Defaults: a 2048² DEM, 200 steps, a 20-cell sensor, 8 cells driven per step.

use std::time::Instant;

use lstar_cli::commands::replan::Hidden;
use lstar_cli::generate::{fractal, FractalSpec};
use lstar_core::{AStar, LStar, Limits, Scratch};
use lstar_terrain::{CostModel, Neighbourhood, Replanner, TerrainSpace};

fn arg(i: usize, default: usize) -> usize {
    std::env::args()
        .nth(i)
        .and_then(|a| a.parse().ok())
        .unwrap_or(default)
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn percentile(v: &mut [f64], p: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    #[allow(clippy::cast_precision_loss)]
    v[((v.len() - 1) as f64 * p).round() as usize]
}

#[allow(clippy::too_many_lines)] // one linear benchmark recipe
fn main() {
    let (side, steps, sensor, advance) = (arg(1, 2048), arg(2, 200), arg(3, 20), arg(4, 8));
    let dem = fractal(&FractalSpec::square(side, 7)).expect("a DEM");
    let space = TerrainSpace::new(&dem, Neighbourhood::Eight, CostModel::slope_rule()).unwrap();
    let free = |c: usize, r: usize| {
        (0..side)
            .flat_map(|k| [(c + k, r), (c, r + k)])
            .find(|&(c, r)| space.is_free(c, r))
            .expect("a free cell")
    };
    let (from, to) = (free(16, 16), free(side - 17, side - 17));
    let goal = space.node(to.0, to.1).unwrap();
    let mut hidden = Hidden::generate(&dem, 4.0, 11, to);
    let mut planner = Replanner::new(space, from, to).unwrap();
    let t = Instant::now();
    let first = planner.replan();
    println!(
        "{side}² DEM, start {from:?}, goal {to:?}: first plan {:.1} ms, {} nodes touched",
        t.elapsed().as_secs_f64() * 1e3,
        first.stats.expansions
    );
    let mut path = first.path.expect("a first path");
    let (mut rep, mut lst, mut ast) = (Vec::new(), Vec::new(), Vec::new());
    let (mut losses, mut fresh, mut revealed) = (Vec::new(), 0, 0);
    let mut scratch = Scratch::new();
    for step in 1..=steps {
        let at = planner.space().cell(path[advance.min(path.len() - 1)]);
        let changes = hidden.reveal(at, sensor);
        revealed += changes.len();
        let t = Instant::now();
        planner.move_start(at).unwrap();
        planner.update_cells(&changes).unwrap();
        let step_result = planner.replan();
        let replan_ms = t.elapsed().as_secs_f64() * 1e3;
        let start = planner.start();
        let t = Instant::now();
        let l = LStar::default()
            .search_with(
                planner.space(),
                start,
                goal,
                &mut scratch,
                &Limits::default(),
            )
            .unwrap();
        let lstar_ms = t.elapsed().as_secs_f64() * 1e3;
        let t = Instant::now();
        let a = AStar::default()
            .search_with(
                planner.space(),
                start,
                goal,
                &mut scratch,
                &Limits::default(),
            )
            .unwrap();
        let astar_ms = t.elapsed().as_secs_f64() * 1e3;
        let (Some(c), Some(cl), Some(ca)) = (step_result.cost, l.cost(), a.cost()) else {
            assert!(step_result.cost.is_none() && l.cost().is_none() && a.cost().is_none());
            println!("step {step}: goal unreachable; stopping");
            break;
        };
        assert!(
            (c - cl).abs() <= 1e-9 * cl,
            "step {step}: replan {c} vs L* {cl}"
        );
        assert!(
            (c - ca).abs() <= 1e-9 * ca,
            "step {step}: replan {c} vs A* {ca}"
        );
        fresh += usize::from(step_result.fresh);
        if replan_ms > lstar_ms {
            losses.push((
                step,
                changes.len(),
                step_result.stats.expansions,
                replan_ms,
                lstar_ms,
            ));
        }
        rep.push(replan_ms);
        lst.push(lstar_ms);
        ast.push(astar_ms);
        path = step_result.path.expect("a path with a cost");
        if path.len() <= 1 {
            println!("arrived at step {step}");
            break;
        }
    }
    let n = rep.len();
    let (mr, ml, ma) = (median(&mut rep), median(&mut lst), median(&mut ast));
    println!("{n} steps, {revealed} obstacle cells revealed, {fresh} fresh restarts");
    println!(
        "median ms per step: replan {mr:.3}  fresh L* {ml:.3}  fresh A* {ma:.3}  (L*/replan {:.1}x, A*/replan {:.1}x)",
        ml / mr,
        ma / mr
    );
    println!(
        "p90 ms: replan {:.3}  L* {:.3}  A* {:.3};  max replan {:.3}",
        percentile(&mut rep, 0.9),
        percentile(&mut lst, 0.9),
        percentile(&mut ast, 0.9),
        percentile(&mut rep, 1.0)
    );
    println!(
        "steps where the replan was slower than a fresh L*: {}",
        losses.len()
    );
    for (step, cells, touched, r, l) in losses.iter().take(10) {
        println!("  step {step}: {cells} cells revealed, {touched} touched, replan {r:.2} ms vs L* {l:.2} ms");
    }
}
