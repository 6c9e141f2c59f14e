//! Cost surfaces against independent references on random DEMs with a direction-dependent model
//! (climbing weighs 2, descending 0.5): textbook Dijkstra from each source separately, single-pair
//! L* searches for the reversed surface and the corridor, and backlink paths whose summed move
//! costs must equal the surface.

#![allow(clippy::needless_range_loop)]

#[path = "../../../testing/dijkstra.rs"]
mod dijkstra;
#[path = "../../../testing/random.rs"]
mod random;

use dijkstra::dijkstra_all;
use lstar_core::{CostField, FieldQueue, LStar, NodeId, Reversed, Space};
use lstar_terrain::{
    walk_backlinks, Corridor, CostModel, CostSurface, Neighbourhood, Raster, SurfaceError,
    TerrainSpace, BACKLINK_NONE,
};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use random::{rel, Rng};

const TOL: f64 = 1e-9;

/// A rough random DEM (unit cells) with 10 % nodata.
#[allow(clippy::cast_possible_truncation)]
fn dem(rng: &mut Rng, w: usize, h: usize) -> Raster<f32> {
    let z = (0..w * h)
        .map(|_| {
            if rng.unit() < 0.1 {
                f32::NAN
            } else {
                (rng.unit() * 1.5) as f32
            }
        })
        .collect();
    Raster::new(w, h, z).unwrap()
}

/// Climbing weighs 2, descending 0.5: up ≠ down.
fn model() -> CostModel {
    CostModel::slope_rule()
        .with_up_weight(2.0)
        .unwrap()
        .with_down_weight(0.5)
        .unwrap()
}

fn free_cells(space: &TerrainSpace<'_>, rng: &mut Rng, k: usize) -> Vec<(i64, i64)> {
    let free: Vec<NodeId> = (0..space.len())
        .map(|n| NodeId::try_from(n).unwrap())
        .filter(|&n| space.is_free_node(n))
        .collect();
    let mut out: Vec<(i64, i64)> = Vec::new();
    for _ in 0..k * 4 {
        if out.len() == k || free.is_empty() {
            break;
        }
        let (c, r) = space.cell(free[rng.below(free.len())]);
        let cell = (i64::try_from(c).unwrap(), i64::try_from(r).unwrap());
        if !out.contains(&cell) {
            out.push(cell);
        }
    }
    out
}

fn node_of(space: &TerrainSpace<'_>, (c, r): (i64, i64)) -> NodeId {
    space
        .node(usize::try_from(c).unwrap(), usize::try_from(r).unwrap())
        .unwrap()
}

/// A random DEM (see [`dem`]) with each side in `sides`, and its space.
fn random_space(
    rng: &mut Rng,
    sides: core::ops::Range<usize>,
    neighbourhood: Neighbourhood,
) -> TerrainSpace<'static> {
    let spread = sides.end - sides.start;
    let (w, h) = (
        sides.start + rng.below(spread),
        sides.start + rng.below(spread),
    );
    TerrainSpace::owned(dem(rng, w, h), neighbourhood, model()).unwrap()
}

fn neighbourhood(i: usize) -> Neighbourhood {
    [
        Neighbourhood::Four,
        Neighbourhood::Eight,
        Neighbourhood::Sixteen,
    ][i]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(150))]

    #[test]
    fn surface_allocation_and_backlinks_match_dijkstra(seed in any::<u64>(), nb in 0usize..3, k in 1usize..8) {
        let mut rng = Rng(seed);
        let space = random_space(&mut rng, 2..26, neighbourhood(nb));
        let (w, h) = (space.width(), space.height());
        let sources = free_cells(&space, &mut rng, k);
        prop_assume!(!sources.is_empty());
        let surface = CostSurface::compute(&space, &sources, &CostField::new()).unwrap();
        let per: Vec<Vec<f64>> = sources.iter().map(|&s| dijkstra_all(&space, node_of(&space, s))).collect();
        let allocation = surface.allocation();
        let backlinks = surface.backlinks();
        // Moved out of the surface (the search's own arrays, in place): the same rasters.
        let mut taken = surface.clone();
        prop_assert_eq!(&taken.take_backlinks(), &backlinks);
        prop_assert_eq!(&taken.take_allocation(), &allocation);
        for v in 0..space.len() {
            let want = per.iter().map(|d| d[v]).fold(f64::INFINITY, f64::min);
            let got = surface.cost()[v];
            prop_assert!((got.is_infinite() && want.is_infinite()) || rel(got, want) <= TOL, "cell {}: {} vs {}", v, got, want);
            if got.is_infinite() {
                prop_assert_eq!(allocation[v], 0);
                prop_assert_eq!(backlinks[v], BACKLINK_NONE);
                continue;
            }
            let s = allocation[v] as usize;
            prop_assert!(s >= 1 && rel(per[s - 1][v], got) <= TOL, "cell {} allocated to {}", v, s);
            // The backlink path starts at that source and its moves add up to the surface value.
            let (c, r) = space.cell(NodeId::try_from(v).unwrap());
            let path = walk_backlinks(&backlinks, w, h, c, r).unwrap();
            let start = path[0];
            prop_assert_eq!(node_of(&space, (i64::try_from(start.0).unwrap(), i64::try_from(start.1).unwrap())), node_of(&space, sources[s - 1]));
            let mut sum = 0.0;
            for pair in path.windows(2) {
                let a = space.node(pair[0].0, pair[0].1).unwrap();
                let b = space.node(pair[1].0, pair[1].1).unwrap();
                sum += space.move_cost(a, b).expect("an accepted move");
            }
            prop_assert!(rel(sum, got) <= TOL, "path to {} sums to {} not {}", v, sum, got);
        }
        let per_source: u64 = surface.per_source().iter().sum();
        prop_assert_eq!(per_source, surface.field().settled);
        // What `lstar cost` keeps for one source without backlinks: the cost alone, and the
        // allocation and counts still right.
        let lean = CostField::new().with_sources(false).with_parents(false);
        let one = CostSurface::compute(&space, &sources[..1], &lean).unwrap();
        let full = CostSurface::compute(&space, &sources[..1], &CostField::new()).unwrap();
        prop_assert!(one.field().parent.is_empty() && one.field().source.is_empty());
        prop_assert_eq!(one.cost(), full.cost());
        prop_assert_eq!(one.allocation(), full.allocation());
        prop_assert_eq!(one.per_source(), full.per_source());
    }

    /// Forward and over reversed moves, asking first leaves the same moves with the same costs.
    #[test]
    fn successors_if_are_the_filtered_successors(seed in any::<u64>(), nb in 0usize..3) {
        let mut rng = Rng(seed);
        let space = random_space(&mut rng, 2..18, neighbourhood(nb));
        let keep: Vec<bool> = (0..space.len()).map(|_| rng.below(2) == 0).collect();
        filtered_equals_asked(&space, &keep)?;
        filtered_equals_asked(&Reversed(&space), &keep)?;
    }

    /// Each set of outputs has its own loop: every one gives the reference costs, and the same
    /// bits as the others.
    #[test]
    fn every_output_set_equals_dijkstra(seed in any::<u64>(), nb in 0usize..3, k in 1usize..5) {
        let mut rng = Rng(seed);
        let space = random_space(&mut rng, 2..26, neighbourhood(nb));
        let cells = free_cells(&space, &mut rng, k);
        prop_assume!(!cells.is_empty());
        let nodes: Vec<NodeId> = cells.iter().map(|&c| node_of(&space, c)).collect();
        let per: Vec<Vec<f64>> = nodes.iter().map(|&s| dijkstra_all(&space, s)).collect();
        let full = CostField::new().run(&space, &nodes).unwrap();
        for (sources, parents) in [(false, false), (true, false), (false, true)] {
            let lean = CostField::new().with_sources(sources).with_parents(parents);
            let field = lean.run(&space, &nodes).unwrap();
            prop_assert_eq!(&field.g, &full.g);
            prop_assert_eq!(field.settled, full.settled);
            prop_assert_eq!(field.generated, full.generated);
        }
        let coded = CostSurface::compute(&space, &cells, &CostField::new().with_sources(false)).unwrap();
        prop_assert_eq!(coded.cost(), &full.g[..]);
        for v in 0..space.len() {
            let want = per.iter().map(|d| d[v]).fold(f64::INFINITY, f64::min);
            let got = full.g[v];
            prop_assert!((got.is_infinite() && want.is_infinite()) || rel(got, want) <= TOL, "cell {}: {} vs {}", v, got, want);
        }
    }

    /// Large DEMs, mostly flat (unit cells): the straight moves cost exactly `dg_min`, the
    /// buckets' width. Each bucket put in id order or not, the costs are the same to the bit,
    /// equal the heap's to the bit and Dijkstra's; every backlink path sums to the
    /// cost of its cell (the parents themselves may differ from the heap's on ties).
    #[test]
    fn flat_terrain_in_large_buckets_equals_dijkstra(seed in any::<u64>(), nb in 0usize..3) {
        let mut rng = Rng(seed);
        let (w, h) = (40 + rng.below(100), 40 + rng.below(100));
        let z: Vec<f32> = (0..w * h)
            .map(|_| match rng.below(40) {
                0 => f32::NAN,
                1 => 0.5,
                _ => 0.0,
            })
            .collect();
        let dem = Raster::new(w, h, z).unwrap();
        let space = TerrainSpace::new(&dem, neighbourhood(nb), CostModel::slope_rule()).unwrap();
        let k = 1 + rng.below(3);
        let cells = free_cells(&space, &mut rng, k);
        prop_assume!(!cells.is_empty());
        prop_assert_eq!(space.dg_min(), 1.0);
        let nodes: Vec<NodeId> = cells.iter().map(|&c| node_of(&space, c)).collect();
        let ordered = CostField::new().with_bucket_order_from(0);
        let surface = CostSurface::compute(&space, &cells, &ordered).unwrap();
        let unordered = CostField::new().with_bucket_order_from(usize::MAX).run(&space, &nodes).unwrap();
        prop_assert!(surface.cost().iter().zip(&unordered.g).all(|(a, b)| a.to_bits() == b.to_bits()));
        let heap = CostField::new().with_queue(FieldQueue::Heap).run(&space, &nodes).unwrap();
        prop_assert!(surface.cost().iter().zip(&heap.g).all(|(a, b)| a.to_bits() == b.to_bits()));
        let per: Vec<Vec<f64>> = nodes.iter().map(|&s| dijkstra_all(&space, s)).collect();
        let backlinks = surface.backlinks();
        for v in 0..space.len() {
            let want = per.iter().map(|d| d[v]).fold(f64::INFINITY, f64::min);
            let got = surface.cost()[v];
            prop_assert!((got.is_infinite() && want.is_infinite()) || rel(got, want) <= TOL, "cell {}: {} vs {}", v, got, want);
            if got.is_infinite() {
                continue;
            }
            let (c, r) = space.cell(NodeId::try_from(v).unwrap());
            let path = walk_backlinks(&backlinks, w, h, c, r).unwrap();
            let mut sum = 0.0;
            for pair in path.windows(2) {
                let a = space.node(pair[0].0, pair[0].1).unwrap();
                let b = space.node(pair[1].0, pair[1].1).unwrap();
                sum += space.move_cost(a, b).expect("an accepted move");
            }
            prop_assert!(rel(sum, got) <= TOL, "path to {} sums to {} not {}", v, sum, got);
        }
    }

    #[test]
    fn cost_to_b_equals_single_pair_searches(seed in any::<u64>(), nb in 0usize..3) {
        let mut rng = Rng(seed);
        let space = random_space(&mut rng, 2..26, neighbourhood(nb));
        let cells = free_cells(&space, &mut rng, 1);
        prop_assume!(!cells.is_empty());
        let b = node_of(&space, cells[0]);
        let to_b = CostSurface::compute_toward(&space, &cells[..1], &CostField::new()).unwrap();
        for _ in 0..12 {
            let u = NodeId::try_from(rng.below(space.len())).unwrap();
            if !space.is_free_node(u) {
                continue;
            }
            let single = LStar::default().search(&space, u, b).unwrap().cost();
            let got = to_b.cost()[u as usize];
            match single {
                Some(c) => prop_assert!(rel(got, c) <= TOL, "{} → b: field {} single {}", u, got, c),
                None => prop_assert!(got.is_infinite(), "{} → b unreachable but field {}", u, got),
            }
        }
    }

    #[test]
    fn cost_toward_many_equals_the_nearest_single_pair_search(seed in any::<u64>(), k in 1usize..5, nb in 0usize..3) {
        let mut rng = Rng(seed);
        let space = random_space(&mut rng, 2..24, neighbourhood(nb));
        let cells = free_cells(&space, &mut rng, k);
        prop_assume!(!cells.is_empty());
        let ends: Vec<NodeId> = cells.iter().map(|&c| node_of(&space, c)).collect();
        let toward = CostSurface::compute_toward(&space, &cells, &CostField::new()).unwrap();
        let allocation = toward.allocation();
        let lstar = LStar::default();
        for _ in 0..10 {
            let u = NodeId::try_from(rng.below(space.len())).unwrap();
            if !space.is_free_node(u) {
                continue;
            }
            let to_each: Vec<f64> = ends
                .iter()
                .map(|&d| lstar.search(&space, u, d).unwrap().cost().unwrap_or(f64::INFINITY))
                .collect();
            let want = to_each.iter().copied().fold(f64::INFINITY, f64::min);
            let got = toward.cost()[u as usize];
            prop_assert!((got.is_infinite() && want.is_infinite()) || rel(got, want) <= TOL, "{} → nearest: field {} single {}", u, got, want);
            if want.is_infinite() {
                prop_assert_eq!(allocation[u as usize], 0);
                continue;
            }
            // The allocation names a destination as near as the nearest.
            let named = allocation[u as usize] as usize;
            prop_assert!(named >= 1 && rel(to_each[named - 1], want) <= TOL, "{} allocated to {} at {:?}", u, named, to_each);
            // The walk runs from u to that destination, and its moves, priced forward, sum to the cost.
            let (c, r) = space.cell(u);
            let path = toward.walk(c, r).unwrap();
            prop_assert_eq!(path[0], (c, r));
            let last = path[path.len() - 1];
            prop_assert_eq!(node_of(&space, (i64::try_from(last.0).unwrap(), i64::try_from(last.1).unwrap())), ends[named - 1]);
            let mut sum = 0.0;
            for pair in path.windows(2) {
                let a = space.node(pair[0].0, pair[0].1).unwrap();
                let b = space.node(pair[1].0, pair[1].1).unwrap();
                sum += space.move_cost(a, b).expect("an accepted move");
            }
            prop_assert!(rel(sum, got) <= TOL, "path from {} sums to {} not {}", u, sum, got);
        }
    }

    #[test]
    fn corridor_equals_two_single_pair_searches(seed in any::<u64>()) {
        let mut rng = Rng(seed);
        let space = random_space(&mut rng, 3..23, Neighbourhood::Eight);
        let ends = free_cells(&space, &mut rng, 2);
        prop_assume!(ends.len() == 2);
        let (a, b) = (node_of(&space, ends[0]), node_of(&space, ends[1]));
        let corridor = Corridor::compute(&space, ends[0], ends[1], &CostField::new()).unwrap();
        let lstar = LStar::default();
        let opt = lstar.search(&space, a, b).unwrap().cost();
        prop_assert_eq!(opt.is_some(), corridor.optimum.is_finite());
        let mask = corridor.within(10.0);
        let Some(opt) = opt else {
            // No route from a to b passes anywhere: no cell is within any percentage.
            prop_assert!(corridor.excess.iter().all(|e| e.is_infinite()));
            prop_assert!(!mask.iter().any(|&m| m));
            return Ok(());
        };
        prop_assert!(rel(opt, corridor.optimum) <= TOL);
        for _ in 0..10 {
            let u = NodeId::try_from(rng.below(space.len())).unwrap();
            let via = lstar.search(&space, a, u).unwrap().cost()
                .zip(lstar.search(&space, u, b).unwrap().cost())
                .map(|(x, y)| x + y - opt);
            let got = corridor.excess[u as usize];
            match via {
                Some(e) => {
                    prop_assert!((got - e.max(0.0)).abs() <= TOL * opt.max(1.0), "cell {}: {} vs {}", u, got, e);
                    prop_assert_eq!(mask[u as usize], e <= 0.1 * opt + 1e-9 * opt);
                }
                None => prop_assert!(got.is_infinite() && !mask[u as usize]),
            }
        }
    }

    #[test]
    fn cost_limit_writes_nothing_beyond_it(seed in any::<u64>(), k in 1usize..4) {
        let mut rng = Rng(seed);
        let space = random_space(&mut rng, 4..24, Neighbourhood::Eight);
        let sources = free_cells(&space, &mut rng, k);
        prop_assume!(!sources.is_empty());
        let full = CostSurface::compute(&space, &sources, &CostField::new()).unwrap();
        let limit = 0.5 + 10.0 * rng.unit();
        let near = CostSurface::compute(&space, &sources, &CostField::new().with_max_cost(limit).unwrap()).unwrap();
        let links = near.backlinks();
        for v in 0..space.len() {
            let (f, g) = (full.cost()[v], near.cost()[v]);
            if f <= limit * (1.0 - TOL) {
                prop_assert!(rel(f, g) <= TOL);
            }
            if f > limit * (1.0 + TOL) || f.is_infinite() {
                prop_assert!(g.is_infinite() && links[v] == BACKLINK_NONE && near.allocation()[v] == 0);
            }
        }
    }
}

#[test]
fn up_and_down_differ_on_a_slope() {
    // A ramp rising eastwards: reaching the top costs more than coming down from it.
    let dem = Raster::new(6, 1, (0..6).map(|i| 0.5 * i as f32).collect()).unwrap();
    let space = TerrainSpace::new(&dem, Neighbourhood::Eight, model()).unwrap();
    let to_top = CostSurface::compute_toward(&space, &[(5, 0)], &CostField::new()).unwrap();
    let from_top = CostSurface::compute(&space, &[(5, 0)], &CostField::new()).unwrap();
    // Five unit moves climbing 0.5 each: 5·(1 + 2·0.5) = 10; descending: 5·(1 + 0.5·0.5) = 6.25.
    assert_eq!(to_top.cost()[0], 10.0);
    assert_eq!(from_top.cost()[0], 6.25);
    let single = LStar::default().search(&space, 0, 5).unwrap();
    assert_eq!(single.cost(), Some(10.0));
    // Reversed backlinks point towards the target: the walk runs in travel order, up the ramp.
    assert!(to_top.is_toward() && !from_top.is_toward());
    assert_eq!(
        to_top.walk(0, 0).unwrap(),
        (0..6).map(|c| (c, 0)).collect::<Vec<_>>()
    );
    assert_eq!(
        from_top.walk(0, 0).unwrap(),
        (0..6).rev().map(|c| (c, 0)).collect::<Vec<_>>()
    );
}

#[test]
fn bad_sources_are_named() {
    let mut z = vec![0.0f32; 12];
    z[5] = f32::NAN;
    let dem = Raster::new(4, 3, z).unwrap();
    let space = TerrainSpace::new(&dem, Neighbourhood::Eight, model()).unwrap();
    let run = |s: &[(i64, i64)]| CostSurface::compute(&space, s, &CostField::new()).unwrap_err();
    assert_eq!(run(&[]), SurfaceError::NoSource);
    assert_eq!(
        run(&[(0, 0), (4, 0)]).to_string(),
        "source 2 (4, 0) is outside the 4 x 3 raster"
    );
    assert_eq!(
        run(&[(-1, 0)]).to_string(),
        "source 1 (-1, 0) is outside the 4 x 3 raster"
    );
    assert_eq!(
        run(&[(1, 1)]).to_string(),
        "source 1 (1, 1) is an obstacle (nodata or masked)"
    );
    assert_eq!(
        run(&[(0, 0), (2, 2), (0, 0)]).to_string(),
        "sources 1 and 3 are the same cell (0, 0)"
    );
}

#[test]
fn bad_backlinks_are_refused() {
    let err = |codes: &[u8], w, h, c, r| walk_backlinks(codes, w, h, c, r).unwrap_err().to_string();
    assert!(err(&[0, 1], 3, 1, 0, 0).contains("2 codes for a 3 x 1 raster"));
    assert!(err(&[0, 255], 2, 1, 1, 0).contains("(1, 0) was not reached"));
    assert!(err(&[0, 1], 2, 1, 2, 0).contains("outside"));
    assert!(err(&[0, 40], 2, 1, 1, 0).contains("code 40"));
    // West of column 0.
    assert!(err(&[1, 0], 2, 1, 0, 0).contains("leaves the raster"));
    // 1 (came from the west) and 3 (came from the east) point at each other.
    assert!(err(&[3, 1], 2, 1, 1, 0).contains("loop"));
    assert_eq!(
        walk_backlinks(&[0, 1, 1], 3, 1, 2, 0).unwrap(),
        vec![(0, 0), (1, 0), (2, 0)]
    );
}

/// `for_each_successor_if` gives what `for_each_successor` gives for the wanted nodes (cost bits
/// included), and asks about each successor once.
fn filtered_equals_asked<S: Space>(space: &S, keep: &[bool]) -> Result<(), TestCaseError> {
    for node in 0..space.len() {
        let node = NodeId::try_from(node).unwrap();
        let mut all = Vec::new();
        space.for_each_successor(node, |next, cost| {
            if keep[next as usize] {
                all.push((next, cost.to_bits()));
            }
        });
        let mut asked = Vec::new();
        let mut filtered = Vec::new();
        space.for_each_successor_if(
            node,
            |next| {
                asked.push(next);
                keep[next as usize]
            },
            |next, cost| filtered.push((next, cost.to_bits())),
        );
        prop_assert_eq!(&filtered, &all, "node {}", node);
        let mut every = Vec::new();
        space.for_each_successor(node, |next, _| every.push(next));
        prop_assert_eq!(asked, every, "node {} asks about each successor once", node);
    }
    Ok(())
}
