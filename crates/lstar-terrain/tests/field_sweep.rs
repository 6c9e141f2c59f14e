//! The cost field's skewed band sweep (several buckets at once, band by band) on random
//! rasters, forced onto small inputs with small bands, windows and thresholds: the costs equal
//! the plain bucket loop's to the bit and textbook Dijkstra's; every parent gives its child
//! exactly its cost; every cell is allocated to the source its parent is; the cost limit, the
//! reversed moves, the move codes and the targets rule agree with the plain loop.

#[path = "../../../testing/dijkstra.rs"]
mod dijkstra;
#[path = "../../../testing/random.rs"]
mod random;

use dijkstra::dijkstra_all;
use lstar_core::{CostField, Field, NodeId, Reversed, Space, NO_PARENT, NO_SOURCE};
use lstar_terrain::{CostModel, CostSurface, Neighbourhood, Raster, TerrainSpace};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use random::{rel, Rng};

const TOL: f64 = 1e-9;

/// A random DEM of one of four kinds: flat (many ties), hilly, flat with walls of nodata,
/// rough with scattered nodata.
#[allow(clippy::cast_possible_truncation, clippy::cast_precision_loss)]
fn dem(rng: &mut Rng, w: usize, h: usize, kind: usize) -> Raster<f32> {
    let z = (0..w * h)
        .map(|i| {
            let (x, y) = ((i % w) as f64, (i / w) as f64);
            let v = match kind {
                0 => 0.0,
                1 => 3.0 * (x / 3.7).sin() * (y / 5.3).cos() + 0.2 * rng.unit(),
                2 if rng.below(7) == 0 || (i % w == w / 2 && i / w != h / 3) => f64::NAN,
                2 => 0.0,
                _ if rng.unit() < 0.1 => f64::NAN,
                _ => rng.unit() * 1.5,
            };
            v as f32
        })
        .collect();
    Raster::new(w, h, z).unwrap()
}

fn neighbourhood(i: usize) -> Neighbourhood {
    [
        Neighbourhood::Four,
        Neighbourhood::Eight,
        Neighbourhood::Sixteen,
    ][i]
}

/// Climbing weighs 2, descending 0.5: the reversed moves cost other than the forward ones.
fn model() -> CostModel {
    CostModel::slope_rule()
        .with_up_weight(2.0)
        .unwrap()
        .with_down_weight(0.5)
        .unwrap()
}

/// A random DEM of 3 to 42 cells a side of the given kind (see [`dem`]), and its space.
fn small_space(rng: &mut Rng, nb: usize, kind: usize) -> TerrainSpace<'static> {
    let (w, h) = (3 + rng.below(40), 3 + rng.below(40));
    TerrainSpace::owned(dem(rng, w, h, kind), neighbourhood(nb), model()).unwrap()
}

/// Up to `k` distinct free cells.
fn sources(space: &TerrainSpace<'_>, rng: &mut Rng, k: usize) -> Vec<NodeId> {
    let free: Vec<NodeId> = (0..space.len())
        .map(|n| NodeId::try_from(n).unwrap())
        .filter(|&n| space.is_free_node(n))
        .collect();
    let mut out = Vec::new();
    for _ in 0..k * 4 {
        if out.len() == k || free.is_empty() {
            break;
        }
        let s = free[rng.below(free.len())];
        if !out.contains(&s) {
            out.push(s);
        }
    }
    out
}

/// A sweep forced onto small inputs: windows of 1 to 6 buckets, a lag of 2 or 3, bands of
/// one to four times the reach, from the first open entry on.
fn swept(rng: &mut Rng) -> CostField {
    CostField::new().with_band_sweep(1 + rng.below(6), 2 + rng.below(2), 1 << rng.below(7), 0)
}

/// The plain bucket loop.
fn plain() -> CostField {
    CostField::new().with_band_sweep(0, 2, 1, 0)
}

fn same_bits(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

/// Each settled non-source node's parent is settled, from the same source, and gives it exactly
/// its cost through the move `parent → node` (`forward`) or `node → parent` (reversed).
fn check_links(
    space: &TerrainSpace<'_>,
    field: &Field,
    sources: &[NodeId],
    forward: bool,
) -> Result<(), TestCaseError> {
    for v in 0..space.len() {
        let node = NodeId::try_from(v).unwrap();
        let g = field.g[v];
        if g.is_infinite() {
            prop_assert_eq!(field.parent[v], NO_PARENT);
            prop_assert_eq!(field.source[v], NO_SOURCE);
            continue;
        }
        if let Some(k) = sources.iter().position(|&s| s == node) {
            prop_assert_eq!(field.parent[v], NO_PARENT);
            prop_assert_eq!(field.source[v] as usize, k);
            continue;
        }
        let p = field.parent[v];
        prop_assert!(p != NO_PARENT, "settled node {} has no parent", v);
        let step = if forward {
            space.move_cost(p, node)
        } else {
            space.move_cost(node, p)
        };
        let step = step.expect("an accepted move");
        let through = field.g[p as usize] + step;
        prop_assert_eq!(through.to_bits(), g.to_bits(), "node {}: parent {}", v, p);
        prop_assert_eq!(
            field.source[v],
            field.source[p as usize],
            "node {} allocation",
            v
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Forward, several sources, parents and sources kept: the costs equal the plain loop's to
    /// the bit and Dijkstra's; the parents and allocation are consistent.
    #[test]
    fn sweep_equals_plain_loop_and_dijkstra(seed in any::<u64>(), nb in 0usize..3, kind in 0usize..4, k in 1usize..5) {
        let mut rng = Rng(seed);
        let space = small_space(&mut rng, nb, kind);
        let nodes = sources(&space, &mut rng, k);
        prop_assume!(!nodes.is_empty());
        let field = swept(&mut rng).run(&space, &nodes).unwrap();
        let base = plain().run(&space, &nodes).unwrap();
        prop_assert!(same_bits(&field.g, &base.g));
        prop_assert_eq!(field.settled, base.settled);
        let per: Vec<Vec<f64>> = nodes.iter().map(|&s| dijkstra_all(&space, s)).collect();
        for v in 0..space.len() {
            let want = per.iter().map(|d| d[v]).fold(f64::INFINITY, f64::min);
            let got = field.g[v];
            prop_assert!((got.is_infinite() && want.is_infinite()) || rel(got, want) <= TOL, "cell {}: {} vs {}", v, got, want);
        }
        check_links(&space, &field, &nodes, true)?;
    }

    /// Over reversed moves and with a cost limit: the same cells settled, with the same bits.
    #[test]
    fn reversed_and_limited_sweeps_equal_plain_loop(seed in any::<u64>(), nb in 0usize..3, kind in 0usize..4, k in 1usize..4) {
        let mut rng = Rng(seed);
        let space = small_space(&mut rng, nb, kind);
        let nodes = sources(&space, &mut rng, k);
        prop_assume!(!nodes.is_empty());
        let sweep = swept(&mut rng);
        let field = sweep.run(&Reversed(&space), &nodes).unwrap();
        let base = plain().run(&Reversed(&space), &nodes).unwrap();
        prop_assert!(same_bits(&field.g, &base.g));
        check_links(&space, &field, &nodes, false)?;
        let limit = 0.5 + rng.unit() * 10.0;
        let near = sweep.clone().with_max_cost(limit).unwrap().run(&space, &nodes).unwrap();
        let near_base = plain().with_max_cost(limit).unwrap().run(&space, &nodes).unwrap();
        prop_assert!(same_bits(&near.g, &near_base.g));
        prop_assert_eq!(near.settled, near_base.settled);
        prop_assert!(near.g.iter().all(|&g| g.is_infinite() || g <= limit));
        check_links(&space, &near, &nodes, true)?;
    }

    /// Large flat DEMs (ties everywhere, straight moves cost exactly the buckets' width) with
    /// the parents as move codes, as `lstar cost --backlinks` keeps them: the same costs to the
    /// bit, and every backlink path sums to its cell's cost.
    #[test]
    fn flat_sweep_with_move_codes_equals_plain_loop(seed in any::<u64>(), nb in 0usize..3) {
        let mut rng = Rng(seed);
        let (w, h) = (30 + rng.below(90), 30 + rng.below(90));
        let kind = if rng.below(2) == 0 { 0 } else { 2 };
        let dem = dem(&mut rng, w, h, kind);
        let space = TerrainSpace::new(&dem, neighbourhood(nb), CostModel::slope_rule()).unwrap();
        let k = 1 + rng.below(3);
        let nodes = sources(&space, &mut rng, k);
        prop_assume!(!nodes.is_empty());
        let cells: Vec<(i64, i64)> = nodes
            .iter()
            .map(|&n| {
                let (c, r) = space.cell(n);
                (i64::try_from(c).unwrap(), i64::try_from(r).unwrap())
            })
            .collect();
        let surface = CostSurface::compute(&space, &cells, &swept(&mut rng)).unwrap();
        let base = CostSurface::compute(&space, &cells, &plain()).unwrap();
        prop_assert!(same_bits(surface.cost(), base.cost()));
        // On ties between sources the allocation may differ from the plain loop's: each cell
        // goes to the source its backlink path starts at.
        let allocation = surface.allocation();
        let field = surface.field();
        for v in 0..space.len() {
            let node = NodeId::try_from(v).unwrap();
            let path = field.path_to(node);
            if field.g[v].is_infinite() {
                prop_assert!(path.is_empty());
                continue;
            }
            prop_assert_eq!(path[0], nodes[allocation[v] as usize - 1]);
            let mut sum = 0.0;
            for pair in path.windows(2) {
                sum += space.move_cost(pair[0], pair[1]).expect("an accepted move");
            }
            prop_assert_eq!(sum.to_bits(), field.g[v].to_bits(), "path to {}", v);
        }
    }

    /// With targets the plain loop runs (the set settled when the last target is reached
    /// depends on the order): exactly the plain loop's field.
    #[test]
    fn targets_rule_keeps_the_plain_loop(seed in any::<u64>(), nb in 0usize..3, kind in 0usize..4) {
        let mut rng = Rng(seed);
        let space = small_space(&mut rng, nb, kind);
        let nodes = sources(&space, &mut rng, 2);
        let targets = sources(&space, &mut rng, 3);
        prop_assume!(!nodes.is_empty() && !targets.is_empty());
        let field = swept(&mut rng).with_targets(&targets).run(&space, &nodes).unwrap();
        let base = plain().with_targets(&targets).run(&space, &nodes).unwrap();
        prop_assert_eq!(field, base);
    }
}
