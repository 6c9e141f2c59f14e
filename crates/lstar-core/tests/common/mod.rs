//! Test-only spaces, the independent reference Dijkstra (`testing/dijkstra.rs`) and path checks,
//! shared by the test files.
#![allow(dead_code, clippy::cast_possible_truncation, clippy::cast_sign_loss)]
#![allow(clippy::cast_precision_loss, clippy::cast_possible_wrap)]

use lstar_core::rng::SplitMix64;
use lstar_core::{NodeId, Path, SearchResult, Space};

#[path = "../../../../testing/dijkstra.rs"]
pub mod dijkstra;

/// A grid neighbourhood.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Conn {
    Four,
    Eight,
    Sixteen,
}

impl Conn {
    pub fn moves(self) -> &'static [(i32, i32)] {
        // The first 4 moves are the orthogonal ones, the first 8 the king moves.
        const M16: [(i32, i32); 16] = [
            (1, 0),
            (-1, 0),
            (0, 1),
            (0, -1),
            (1, 1),
            (1, -1),
            (-1, 1),
            (-1, -1),
            (2, 1),
            (2, -1),
            (-2, 1),
            (-2, -1),
            (1, 2),
            (1, -2),
            (-1, 2),
            (-1, -2),
        ];
        match self {
            Self::Four => &M16[..4],
            Self::Eight => &M16[..8],
            Self::Sixteen => &M16,
        }
    }
}

/// A grid whose cells carry a weight (or are blocked). A move costs its planar length times the
/// mean weight of its two cells; the heuristic is the planar metric of the neighbourhood times the
/// smallest weight, which is consistent.
#[derive(Clone, Debug)]
pub struct Grid {
    pub width: u32,
    pub height: u32,
    pub conn: Conn,
    /// `None` for a blocked cell.
    pub weight: Vec<Option<f64>>,
    pub w_min: f64,
    pub w_max: f64,
    /// Multiplies the heuristic (1.0 = the consistent metric; 0.0 = blind).
    pub h_scale: f64,
    moves: Vec<(i32, i32, f64)>,
}

impl Grid {
    pub fn new(width: u32, height: u32, conn: Conn, weight: Vec<Option<f64>>) -> Self {
        assert_eq!(weight.len(), (width * height) as usize);
        let mut w_min = f64::INFINITY;
        let mut w_max: f64 = 0.0;
        for w in weight.iter().flatten() {
            w_min = w_min.min(*w);
            w_max = w_max.max(*w);
        }
        if !w_min.is_finite() {
            w_min = 1.0;
            w_max = 1.0;
        }
        let moves = conn
            .moves()
            .iter()
            .map(|&(dx, dy)| (dx, dy, f64::from(dx * dx + dy * dy).sqrt()))
            .collect();
        Self {
            width,
            height,
            conn,
            weight,
            w_min,
            w_max,
            h_scale: 1.0,
            moves,
        }
    }

    pub fn xy(&self, node: NodeId) -> (i32, i32) {
        ((node % self.width) as i32, (node / self.width) as i32)
    }

    pub fn id(&self, x: i32, y: i32) -> NodeId {
        y as u32 * self.width + x as u32
    }

    pub fn free(&self, node: NodeId) -> bool {
        self.weight[node as usize].is_some()
    }

    /// The planar distance that no sequence of moves can beat.
    pub fn metric(&self, a: NodeId, b: NodeId) -> f64 {
        let (ax, ay) = self.xy(a);
        let (bx, by) = self.xy(b);
        let dx = f64::from((ax - bx).abs());
        let dy = f64::from((ay - by).abs());
        match self.conn {
            Conn::Four => dx + dy,
            Conn::Eight => {
                let (lo, hi) = if dx < dy { (dx, dy) } else { (dy, dx) };
                hi - lo + lo * std::f64::consts::SQRT_2
            }
            Conn::Sixteen => (dx * dx + dy * dy).sqrt(),
        }
    }

    /// The cost of the move `a → b`, if it is one.
    pub fn edge_cost(&self, a: NodeId, b: NodeId) -> Option<f64> {
        let mut best: Option<f64> = None;
        self.for_each_successor(a, |to, c| {
            if to == b {
                best = Some(best.map_or(c, |x: f64| x.min(c)));
            }
        });
        best
    }
}

impl Space for Grid {
    fn len(&self) -> usize {
        self.weight.len()
    }

    fn for_each_successor<F: FnMut(NodeId, f64)>(&self, node: NodeId, mut visit: F) {
        let Some(wa) = self.weight[node as usize] else {
            return;
        };
        let (x, y) = self.xy(node);
        for &(dx, dy, len) in &self.moves {
            let (nx, ny) = (x + dx, y + dy);
            if nx < 0 || ny < 0 || nx >= self.width as i32 || ny >= self.height as i32 {
                continue;
            }
            let to = self.id(nx, ny);
            if let Some(wb) = self.weight[to as usize] {
                visit(to, len * ((wa + wb) / 2.0));
            }
        }
    }

    fn heuristic(&self, node: NodeId, goal: NodeId) -> f64 {
        self.h_scale * self.metric(node, goal) * self.w_min
    }

    fn dg_min(&self) -> f64 {
        self.w_min
    }

    fn dg_max(&self) -> Option<f64> {
        let longest = self.moves.iter().map(|m| m.2).fold(0.0, f64::max);
        Some(longest * self.w_max)
    }
}

/// The workspace's generator (`lstar_core::rng`), with the `u32` draws the test spaces need.
#[derive(Clone, Debug)]
pub struct Rng(SplitMix64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(SplitMix64::new(seed))
    }
    /// Uniform in `[0, 1)`.
    pub fn unit(&mut self) -> f64 {
        self.0.next_f64()
    }
    pub fn below(&mut self, n: u32) -> u32 {
        u32::try_from(self.0.below(u64::from(n))).expect("below n <= u32::MAX")
    }
}

/// A random grid: `blocked` is the probability of an obstacle; weights are `lo·(hi/lo)^u`.
pub fn random_grid(
    rng: &mut Rng,
    width: u32,
    height: u32,
    conn: Conn,
    blocked: f64,
    lo: f64,
    hi: f64,
) -> Grid {
    let ratio = hi / lo;
    let weight = (0..width * height)
        .map(|_| {
            if rng.unit() < blocked {
                None
            } else {
                Some(lo * ratio.powf(rng.unit()))
            }
        })
        .collect();
    Grid::new(width, height, conn, weight)
}

/// Relative difference, with an absolute floor for costs near zero.
pub fn rel_diff(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(1e-300)
}

/// Cheapest edge `a → b` of a space, if any.
pub fn cheapest_edge<S: Space>(space: &S, a: NodeId, b: NodeId) -> Option<f64> {
    let mut best: Option<f64> = None;
    space.for_each_successor(a, |to, c| {
        if to == b {
            best = Some(best.map_or(c, |x: f64| x.min(c)));
        }
    });
    best
}

/// Checks that `path` runs from `start` to `goal` along edges of `space` and that its step costs
/// add up to its reported cost.
pub fn check_path<S: Space>(
    space: &S,
    path: &Path,
    start: NodeId,
    goal: NodeId,
) -> Result<(), String> {
    if path.nodes.first() != Some(&start) || path.nodes.last() != Some(&goal) {
        return Err(format!(
            "path does not run {start} → {goal}: {:?}",
            path.nodes
        ));
    }
    let mut sum = 0.0;
    for pair in path.nodes.windows(2) {
        let Some(c) = cheapest_edge(space, pair[0], pair[1]) else {
            return Err(format!("{} → {} is not an edge", pair[0], pair[1]));
        };
        sum += c;
    }
    if rel_diff(sum, path.cost) > 1e-9 {
        return Err(format!("steps sum to {sum}, reported {}", path.cost));
    }
    Ok(())
}

/// Checks one result against the reference cost: same reachability, cost within 1e-9 relative
/// (or, with `slack > 0`, within `[reference, reference + slack)`), valid path.
pub fn check_result<S: Space>(
    space: &S,
    start: NodeId,
    goal: NodeId,
    reference: Option<f64>,
    result: &SearchResult,
    slack: f64,
    label: &str,
) -> Result<(), String> {
    match (reference, result.path()) {
        (None, None) => {
            if result.outcome == lstar_core::Outcome::Unreachable {
                Ok(())
            } else {
                Err(format!(
                    "{label}: expected Unreachable, got {:?}",
                    result.outcome
                ))
            }
        }
        (Some(c), None) => Err(format!("{label}: reference cost {c}, search found nothing")),
        (None, Some(p)) => Err(format!("{label}: unreachable, search found {p:?}")),
        (Some(c), Some(p)) => {
            check_path(space, p, start, goal).map_err(|e| format!("{label}: {e}"))?;
            let ok = if slack > 0.0 {
                p.cost >= c * (1.0 - 1e-9) && p.cost < c + slack
            } else {
                rel_diff(c, p.cost) <= 1e-9
            };
            if ok {
                Ok(())
            } else {
                Err(format!(
                    "{label}: cost {} vs reference {c} (slack {slack})",
                    p.cost
                ))
            }
        }
    }
}
