//! Corner-to-corner queries on a generated 2048×2048, 8-connected grid with float costs:
//! L\* against A\* (both heaps) and Dijkstra on the same space, and L\* over a range of `w`.
//!
//! Run with `cargo bench -p lstar-core --bench grid -- --warm-up-time 1 --measurement-time 5`.
//! Throughput is reported in expansions per second.

use criterion::{criterion_group, BenchmarkId, Criterion, Throughput};
use lstar_core::rng::SplitMix64;
use lstar_core::{AStar, Algorithm, Dijkstra, HeapKind, LStar, Limits, NodeId, Scratch, Space};

const SIDE: u32 = 2048;
const SHIFT: u32 = 11;
const W_MIN: f32 = 1.0;
const W_MAX: f32 = 3.0;

/// A 2048×2048 grid whose outermost ring of cells is blocked, so that neighbour ids need no
/// bounds test: a cell's neighbours are `node + offset` for eight precomputed offsets. A free cell
/// has a weight in `[1, 3]`; a move costs its length (1 or √2) times the mean of the two weights.
/// The heuristic is the octile distance times the smallest weight (consistent).
struct BenchGrid {
    /// 0.0 marks a blocked cell.
    weight: Vec<f32>,
    moves: [(u32, f64); 8],
}

impl BenchGrid {
    fn generate(seed: u64, blocked: f64) -> Self {
        let mut rng = SplitMix64::new(seed);
        // u64::MAX rather than 2^64 as the divisor keeps the grid of the published figures.
        #[allow(clippy::cast_precision_loss)]
        let mut next = move || rng.next_u64() as f64 / u64::MAX as f64;
        let mut weight = vec![0.0f32; (SIDE * SIDE) as usize];
        for y in 1..SIDE - 1 {
            for x in 1..SIDE - 1 {
                let free = next() >= blocked;
                #[allow(clippy::cast_possible_truncation)]
                let w = W_MIN + (W_MAX - W_MIN) * next() as f32;
                weight[(y << SHIFT | x) as usize] = if free { w } else { 0.0 };
            }
        }
        let s = std::f64::consts::SQRT_2;
        let row = SIDE;
        let moves = [
            (1, 1.0),
            (1u32.wrapping_neg(), 1.0),
            (row, 1.0),
            (row.wrapping_neg(), 1.0),
            (row + 1, s),
            (row - 1, s),
            ((row - 1).wrapping_neg(), s),
            ((row + 1).wrapping_neg(), s),
        ];
        let corners = [Self::id(1, 1), Self::id(SIDE - 2, SIDE - 2)];
        for c in corners {
            weight[c as usize] = W_MIN;
        }
        Self { weight, moves }
    }

    fn id(x: u32, y: u32) -> NodeId {
        y << SHIFT | x
    }
}

impl Space for BenchGrid {
    fn len(&self) -> usize {
        self.weight.len()
    }

    #[inline]
    fn for_each_successor<F: FnMut(NodeId, f64)>(&self, node: NodeId, mut visit: F) {
        let wa = self.weight[node as usize];
        for &(offset, len) in &self.moves {
            let to = node.wrapping_add(offset);
            let wb = self.weight[to as usize];
            if wb > 0.0 {
                visit(to, len * 0.5 * f64::from(wa + wb));
            }
        }
    }

    #[inline]
    fn heuristic(&self, node: NodeId, goal: NodeId) -> f64 {
        let dx = (node & (SIDE - 1)).abs_diff(goal & (SIDE - 1));
        let dy = (node >> SHIFT).abs_diff(goal >> SHIFT);
        let (lo, hi) = if dx < dy { (dx, dy) } else { (dy, dx) };
        f64::from(W_MIN) * (f64::from(hi - lo) + std::f64::consts::SQRT_2 * f64::from(lo))
    }

    fn dg_min(&self) -> f64 {
        f64::from(W_MIN)
    }

    fn dg_max(&self) -> Option<f64> {
        Some(std::f64::consts::SQRT_2 * f64::from(W_MAX))
    }
}

fn query(
    grid: &BenchGrid,
    algorithm: &Algorithm,
    scratch: &mut Scratch,
) -> lstar_core::SearchResult {
    let (start, goal) = (BenchGrid::id(1, 1), BenchGrid::id(SIDE - 2, SIDE - 2));
    algorithm
        .search_with(grid, start, goal, scratch, &Limits::default())
        .expect("valid query")
}

fn bench(c: &mut Criterion) {
    let grid = BenchGrid::generate(0x5EED, 0.2);
    let mut scratch = Scratch::new();
    let reference = query(&grid, &Algorithm::Dijkstra(Dijkstra), &mut scratch)
        .cost()
        .expect("the corners are connected");

    let mut run = |group_name: &str, cases: &[(String, Algorithm)]| {
        let mut group = c.benchmark_group(group_name);
        group.sample_size(10);
        for (name, algorithm) in cases {
            let r = query(&grid, algorithm, &mut scratch);
            let cost = r.cost().expect("found");
            assert!(
                (cost - reference).abs() <= 1e-9 * reference,
                "{name}: {cost} vs {reference}"
            );
            eprintln!(
                "{group_name}/{name}: cost {cost:.3}, expansions {}, list accesses {}, \
                 reexpansions {}, bytes/node {}",
                r.stats.expansions,
                r.stats.list_accesses(),
                r.stats.reexpansions,
                Scratch::bytes_per_node(algorithm),
            );
            group.throughput(Throughput::Elements(r.stats.expansions));
            group.bench_function(BenchmarkId::from_parameter(name), |b| {
                b.iter(|| query(&grid, algorithm, &mut scratch));
            });
        }
        group.finish();
    };

    run(
        "grid2048_corner",
        &[
            ("lstar".into(), Algorithm::LStar(LStar::default())),
            (
                "astar_decrease_key".into(),
                Algorithm::AStar(AStar {
                    heap: HeapKind::DecreaseKey,
                }),
            ),
            (
                "astar_lazy".into(),
                Algorithm::AStar(AStar {
                    heap: HeapKind::Lazy,
                }),
            ),
            ("dijkstra".into(), Algorithm::Dijkstra(Dijkstra)),
        ],
    );
    let ws: Vec<(String, Algorithm)> = [0.0, 0.5, 0.7, 0.8, 0.9, 0.95, 0.99]
        .iter()
        .map(|&w| {
            (
                format!("w={w}"),
                Algorithm::LStar(LStar::new(w).expect("valid w")),
            )
        })
        .collect();
    run("grid2048_lstar_w", &ws);
}

criterion_group!(benches, bench);

/// `LSTAR_PROFILE=lstar|astar|lazy|dijkstra|w=<x>` runs one query and exits, for callgrind.
fn main() {
    if let Ok(which) = std::env::var("LSTAR_PROFILE") {
        let algorithm = match which.as_str() {
            "lstar" => Algorithm::LStar(LStar::default()),
            "astar" => Algorithm::AStar(AStar {
                heap: HeapKind::DecreaseKey,
            }),
            "lazy" => Algorithm::AStar(AStar {
                heap: HeapKind::Lazy,
            }),
            "dijkstra" => Algorithm::Dijkstra(Dijkstra),
            w => Algorithm::LStar(
                LStar::new(w.trim_start_matches("w=").parse().expect("w=<number>"))
                    .expect("valid w"),
            ),
        };
        let grid = BenchGrid::generate(0x5EED, 0.2);
        let r = query(&grid, &algorithm, &mut Scratch::new());
        println!("{which}: {:?}", r.stats);
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
