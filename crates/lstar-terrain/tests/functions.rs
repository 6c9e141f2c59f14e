//! The named cost functions: published values, a cross-check against the R package
//! `leastcostpath`, the `MoveCost` contract on random moves, and L*, A* and Dijkstra agreeing on
//! random DEMs with every function.

use lstar_core::{AStar, Dijkstra, LStar, NodeId, Space};
use lstar_terrain::functions::{
    Campbell2019, CostFunction, CostVisitor, Herzog, HerzogVehicle, IrmischerClarke,
    LloberaSluckin, MarquezPerez, NaismithLangmuir, Rwalk, Table, Tobler, FUNCTIONS,
};
use lstar_terrain::{CostUnit, MoveCost, SlopeLimit};
use proptest::prelude::*;

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()).max(1e-300)
}

/// Every named function, plus a speed table and a degree-multiplier table.
fn all_functions() -> Vec<CostFunction> {
    let mut fs: Vec<CostFunction> = FUNCTIONS
        .iter()
        .filter(|f| f.name != "table")
        .map(|f| f.name.parse().unwrap())
        .collect();
    fs.push(
        "rwalk:a=0.9,b=4,c=1,d=-3,slope_factor=-0.3"
            .parse()
            .unwrap(),
    );
    fs.push("herzog-vehicle:s_crit=8".parse().unwrap());
    let speed = "slope_pct,speed_kmh\n-40,1.5\n-10,5.5\n0,5\n15,3\n40,1\n";
    fs.push(CostFunction::Table(
        Table::parse(speed, "speed.csv").unwrap(),
    ));
    let vf = "# ArcGIS-style: degrees, factor\n-30 2.5\n-5 0.8\n0 1\n20 3\n";
    fs.push(CostFunction::Table(Table::parse(vf, "vf.txt").unwrap()));
    fs
}

// ---------------------------------------------------------------------------------------------
// Published values. Each row: slope s = dh/ds, cost per planar metre computed from the paper's
// formula as printed (with Python's math module, independently of this crate).

type Row = (f64, f64);

/// A published function: its name, its cost of a move (planar length, dh), and rows of its
/// published values.
type Published = (&'static str, fn(f64, f64) -> f64, &'static [Row]);

const PUBLISHED: [Published; 11] = [
    // Tobler 1993: t = 3.6 / (6·exp(−3.5·|s + 0.05|)) s/m.
    (
        "tobler",
        |ds, dh| Tobler::on_path().cost(ds, dh),
        &[
            (-0.5, 2.898_444_970_866_167),
            (-0.05, 0.6),
            (0.0, 0.714_747_729_967_414_9),
            (0.1, 1.014_275_309_027_455),
            (0.85, 14.001_638_748_565_625),
        ],
    ),
    // Tobler 1993, off path: speed × 0.6.
    (
        "tobler-offpath",
        |ds, dh| Tobler::off_path().cost(ds, dh),
        &[(-0.05, 1.0), (0.3, 3.404_166_082_790_818_7)],
    ),
    // Márquez-Pérez et al. 2017: 3.6 / (4.8·exp(−5.3·|0.7·s + 0.03|)).
    (
        "marquez-perez",
        |ds, dh| MarquezPerez.cost(ds, dh),
        &[
            (-0.5, 4.089_071_501_556_745),
            (0.0, 0.879_253_460_010_538_4),
            (0.3, 2.675_986_045_451_651),
        ],
    ),
    // Naismith 1892 / Langmuir 1984 (bands at tan 5° and tan 12°).
    (
        "naismith-langmuir",
        |ds, dh| NaismithLangmuir.cost(ds, dh),
        &[
            (-0.5, 1.72),
            (-0.2125, 0.295),
            (-0.1, 0.52),
            (-0.05, 0.72),
            (0.0, 0.72),
            (0.1, 1.32),
            (0.85, 5.82),
        ],
    ),
    // GRASS r.walk defaults (main.c): a + k·s with k = b, c or d.
    (
        "rwalk",
        |ds, dh| Rwalk::default().cost(ds, dh),
        &[
            (-0.5, 1.7199),
            (-0.2125, 0.295_042_5),
            (-0.05, 0.62001),
            (0.0, 0.72),
            (0.3, 2.52),
        ],
    ),
    // Irmischer & Clarke 2018: 1 / (0.11 + exp(−(100·s + 5)²/(2·30²))), signed slope.
    (
        "irmischer-clarke",
        |ds, dh| IrmischerClarke::on_road().cost(ds, dh),
        &[
            (-0.5, 2.300_688_653_805_682_5),
            (-0.05, 0.900_900_900_900_900_8),
            (0.0, 0.912_236_369_136_443_9),
            (0.3, 1.622_492_637_109_684_2),
        ],
    ),
    // Irmischer & Clarke 2018, off road: 0.11 + 0.67·exp(−(100·s + 2)²/(2·30²)).
    (
        "irmischer-clarke-offpath",
        |ds, dh| IrmischerClarke::off_road().cost(ds, dh),
        &[(-0.5, 3.375_128_775_845_333), (0.0, 1.284_500_455_195_685)],
    ),
    // Llobera & Sluckin 2007, kJ/m.
    (
        "llobera-sluckin",
        |ds, dh| LloberaSluckin.cost(ds, dh),
        &[
            (-0.5, 8.154_375),
            (-0.2125, 1.093_224_798_095_702_6),
            (0.0, 2.635),
            (0.3, 11.201_623),
        ],
    ),
    // Herzog 2010: the sixth-degree polynomial.
    (
        "herzog",
        |ds, dh| Herzog.cost(ds, dh),
        &[
            (-0.5, 4.729_937_5),
            (-0.1, 0.616_705_9),
            (0.0, 1.64),
            (0.85, 395.866_705_824_999_9),
        ],
    ),
    // Herzog 2013, vehicles: 1 + (100·|s|/12)².
    (
        "herzog-vehicle",
        |ds, dh| HerzogVehicle::default().cost(ds, dh),
        &[(-0.5, 18.361_111_111_111_114), (0.0, 1.0), (0.3, 7.25)],
    ),
    // Campbell et al. 2019, median Lorentz coefficients, angle in degrees.
    (
        "campbell2019",
        |ds, dh| Campbell2019.cost(ds, dh),
        &[
            (-0.5, 0.957_988_002_083_169_5),
            (0.0, 0.391_858_122_930_190_1),
            (0.85, 1.825_309_483_863_252_2),
        ],
    ),
];

#[test]
fn published_values() {
    for (name, cost, rows) in PUBLISHED {
        for &(s, want) in rows {
            for ds in [1.0, 7.5, 30.0] {
                let got = cost(ds, s * ds) / ds;
                assert!(
                    close(got, want, 1e-12),
                    "{name} at s = {s}: {got} != {want}"
                );
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Cross-check against R leastcostpath: its `cost.R` returns each function's conductance
// (speed, or the reciprocal of a cost); the closures below are its R expressions transcribed
// term by term, and the time or cost per metre is their reciprocal.

/// `leastcostpath`'s conductances, its R expressions transcribed term by term (`x` the slope).
mod leastcostpath {
    use std::f64::consts::PI;

    pub fn slope2deg(x: f64) -> f64 {
        x.atan() * 180.0 / PI
    }
    fn deg2rad(d: f64) -> f64 {
        d * PI / 180.0
    }
    /// "tobler": (6 * exp(-3.5 * abs(x + 0.05))) / 3.6, in m/s.
    pub fn tobler(x: f64) -> f64 {
        (6.0 * (-3.5 * (x + 0.05).abs()).exp()) / 3.6
    }
    /// "tobler offpath": ((6 * exp(-3.5 * abs(x + 0.05))) * 0.6) / 3.6.
    pub fn offpath(x: f64) -> f64 {
        ((6.0 * (-3.5 * (x + 0.05).abs()).exp()) * 0.6) / 3.6
    }
    /// "modified tobler": (4.8 * exp(-5.3 * abs((x * 0.7) + 0.03))), in km/h.
    pub fn modified(x: f64) -> f64 {
        4.8 * (-5.3 * ((x * 0.7) + 0.03).abs()).exp() / 3.6
    }
    /// "llobera-sluckin": 1/(2.635 + 17.37x + 42.37x^2 - 21.43x^3 + 14.93x^4).
    pub fn llobera(x: f64) -> f64 {
        1.0 / (2.635 + (17.37 * x) + (42.37 * x.powi(2)) - (21.43 * x.powi(3))
            + (14.93 * x.powi(4)))
    }
    /// "herzog".
    pub fn herzog(x: f64) -> f64 {
        1.0 / ((1337.8 * x.powi(6)) + (278.19 * x.powi(5))
            - (517.39 * x.powi(4))
            - (78.199 * x.powi(3))
            + (93.419 * x.powi(2))
            + (19.825 * x)
            + 1.64)
    }
    /// "wheeled transport", crit_slope = 12.
    pub fn wheeled(x: f64) -> f64 {
        1.0 / (1.0 + ((x.abs() * 100.0) / 12.0).powi(2))
    }
    /// "campbell 2019", percentile = 0.5.
    pub fn campbell(x: f64) -> f64 {
        let (a, b, c, d, e) = (-2.171, 10.064, 63.66, 0.628, -0.00463);
        (c * (1.0 / (PI * b * (1.0 + ((slope2deg(x) - a) / b).powi(2)))) + d) + e * slope2deg(x)
    }
    /// "naismith": four bands on the angle; 1.40 m/s in the (−5°, 0] band.
    pub fn naismith(x: f64) -> f64 {
        let (d, r) = (slope2deg(x), deg2rad(slope2deg(x)));
        if d > 0.0 {
            1.0 / (0.72 + 6.0 * r.tan())
        } else if d <= -12.0 {
            1.0 / (0.72 - 2.0 * r.tan())
        } else if d > -12.0 && d <= -5.0 {
            1.0 / (0.72 + 2.0 * r.tan())
        } else {
            1.40
        }
    }
    /// "irmischer-clarke male": (0.11 + exp(-(abs(x) * 100 + 5)^2/(2 * 30^2))): |S|.
    pub fn irmischer_clarke(x: f64) -> f64 {
        0.11 + (-((x.abs() * 100.0 + 5.0).powi(2)) / (2.0 * 30f64.powi(2))).exp()
    }
}

/// Where one of our functions and `leastcostpath`'s part ways, and what holds there instead.
#[derive(Clone, Copy)]
enum Differs {
    /// Equal on every slope.
    Never,
    /// Naismith: equal outside the (−5°, 0] band, where we keep 0.72 s/m and `leastcostpath`
    /// 1.40 m/s.
    FlatBand,
    /// Irmischer-Clarke: equal on climbs; on gentle descents our signed slope is faster than
    /// `leastcostpath`'s |S|.
    Descents,
}

impl Differs {
    /// Checks our cost per metre `ours` against `leastcostpath`'s `theirs` at slope `s`.
    fn check(self, s: f64, ours: f64, theirs: f64) -> Result<(), String> {
        let deg = leastcostpath::slope2deg(s);
        let (holds, what) = match self {
            Self::FlatBand if deg > -5.0 && deg <= 0.0 => (
                close(ours, 0.72, 1e-15) && close(theirs, 1.0 / 1.40, 1e-15),
                "0.72 s/m against 1.40 m/s",
            ),
            Self::Descents if s < 0.0 && s > -0.1 => (ours < theirs, "faster downhill"),
            Self::Descents if s < 0.0 => return Ok(()),
            _ => (close(ours, theirs, 1e-12), "equal"),
        };
        if holds {
            Ok(())
        } else {
            Err(format!("{ours} vs leastcostpath {theirs}: not {what}"))
        }
    }
}

/// A function of [`PUBLISHED`] that `leastcostpath` also has: our name, its conductance, where
/// the two differ.
type SameAsLeastcostpath = (&'static str, fn(f64) -> f64, Differs);

const SAME_AS_LEASTCOSTPATH: [SameAsLeastcostpath; 9] = [
    ("tobler", leastcostpath::tobler, Differs::Never),
    ("tobler-offpath", leastcostpath::offpath, Differs::Never),
    ("marquez-perez", leastcostpath::modified, Differs::Never),
    ("llobera-sluckin", leastcostpath::llobera, Differs::Never),
    ("herzog", leastcostpath::herzog, Differs::Never),
    ("herzog-vehicle", leastcostpath::wheeled, Differs::Never),
    ("campbell2019", leastcostpath::campbell, Differs::Never),
    (
        "naismith-langmuir",
        leastcostpath::naismith,
        Differs::FlatBand,
    ),
    (
        "irmischer-clarke",
        leastcostpath::irmischer_clarke,
        Differs::Descents,
    ),
];

#[test]
fn matches_leastcostpath_formulas() {
    for (name, conductance, differs) in SAME_AS_LEASTCOSTPATH {
        let (_, cost, _) = PUBLISHED
            .iter()
            .find(|(n, ..)| *n == name)
            .unwrap_or_else(|| panic!("{name} is not in PUBLISHED"));
        for s in (-40..=40).map(|i| f64::from(i) * 0.02) {
            let ours = cost(10.0, 10.0 * s) / 10.0;
            let theirs = 1.0 / conductance(s);
            if let Err(e) = differs.check(s, ours, theirs) {
                panic!("{name} at {s}: {e}");
            }
        }
    }
}

/// Dijkstra, A* and L* find the same cost from `s` to `g` (or all find no path).
fn three_searches_agree<S: Space>(space: &S, s: NodeId, g: NodeId) -> Result<(), String> {
    let cost = |r: Result<lstar_core::SearchResult, lstar_core::SearchError>| {
        r.map(|r| r.cost()).map_err(|e| e.to_string())
    };
    let d = cost(Dijkstra.search(space, s, g))?;
    let a = cost(AStar::default().search(space, s, g))?;
    let l = cost(LStar::default().search(space, s, g))?;
    let same = |x: Option<f64>| match (x, d) {
        (Some(x), Some(d)) => close(x, d, 1e-9),
        (None, None) => true,
        _ => false,
    };
    if same(a) && same(l) {
        Ok(())
    } else {
        Err(format!("{s} → {g}: Dijkstra {d:?}, A* {a:?}, L* {l:?}"))
    }
}

// ---------------------------------------------------------------------------------------------
// The contract of move_cost.rs, on random moves, for every function.

/// Checks the five contract points and heuristic consistency on one random case.
struct Contract {
    limit: SlopeLimit,
    /// (ds, s) pairs with s inside the limit.
    moves: Vec<(f64, f64)>,
    lambda: f64,
    /// Random points (x, y, z) for the consistency check.
    points: Vec<(f64, f64, f64)>,
}

fn allowed(limit: SlopeLimit, ds: f64, dh: f64) -> bool {
    dh <= limit.max_up * ds && -dh <= limit.max_down * ds
}

impl CostVisitor<Result<(), String>> for &Contract {
    fn visit<C: MoveCost + 'static>(self, f: C) -> Result<(), String> {
        let m = f.min_cost_per_metre(self.limit);
        if !(m.is_finite() && m > 0.0) {
            return Err(format!("min_cost_per_metre = {m}"));
        }
        for &(ds, s) in &self.moves {
            let dh = s * ds;
            if !allowed(self.limit, ds, dh) || !f.allows(ds, dh) {
                continue;
            }
            let c = f.cost(ds, dh);
            // 1. finite and positive.
            if !(c.is_finite() && c > 0.0) {
                return Err(format!("cost({ds}, {dh}) = {c}"));
            }
            // 2. positively homogeneous.
            let scaled = f.cost(self.lambda * ds, self.lambda * dh);
            if !close(scaled, self.lambda * c, 1e-9) {
                return Err(format!(
                    "cost(λ·) = {scaled} != λ·cost = {}",
                    self.lambda * c
                ));
            }
            // 3. lower bound below the cost (up to rounding: 1e-12 relative).
            if f.lower_bound(ds, dh, self.limit) > c * (1.0 + 1e-12) {
                return Err(format!("lower_bound above cost({ds}, {dh}) = {c}"));
            }
            // 4. least cost per metre (up to the rounding of c / ds).
            if m > c / ds * (1.0 + 1e-12) {
                return Err(format!(
                    "min_cost_per_metre {m} > cost/ds {} at s = {s}",
                    c / ds
                ));
            }
            // 5. max_cost above every move in the range (climb and descent from this move).
            let (climb, descent) = (dh.max(0.0) * 1.5, (-dh).max(0.0) * 1.5);
            let bound = f.max_cost(ds, climb, descent);
            if bound < c {
                return Err(format!(
                    "max_cost({ds}, {climb}, {descent}) = {bound} < {c}"
                ));
            }
        }
        // Consistency: h(u) ≤ c(u, v) + h(v) for the heuristic towards the last point.
        let &(gx, gy, gz) = self.points.last().expect("points");
        let h = |(x, y, z): (f64, f64, f64)| {
            f.lower_bound(
                ((gx - x).powi(2) + (gy - y).powi(2)).sqrt(),
                gz - z,
                self.limit,
            )
        };
        for w in self.points.windows(2) {
            let (u, v) = (w[0], w[1]);
            let ds = ((v.0 - u.0).powi(2) + (v.1 - u.1).powi(2)).sqrt();
            let dh = v.2 - u.2;
            if ds <= 0.0 || !allowed(self.limit, ds, dh) || !f.allows(ds, dh) {
                continue;
            }
            let c = f.cost(ds, dh);
            if h(u) > c + h(v) + 1e-9 * c {
                return Err(format!(
                    "inconsistent: h(u) {} > c {c} + h(v) {}",
                    h(u),
                    h(v)
                ));
            }
        }
        Ok(())
    }
}

fn limit_strategy() -> impl Strategy<Value = SlopeLimit> {
    let side = prop_oneof![Just(f64::INFINITY), 0.0f64..2.0, Just(0.85), Just(0.1)];
    (side.clone(), side).prop_map(|(max_up, max_down)| SlopeLimit { max_up, max_down })
}

/// A random valid slope table.
fn table_strategy() -> impl Strategy<Value = CostFunction> {
    (
        prop::collection::vec((0.01f64..0.5, 0.05f64..10.0), 2..8),
        -1.0f64..0.0,
        0usize..3,
    )
        .prop_map(|(rows, first, kind)| {
            let header = ["slope,multiplier", "slope_pct,speed_kmh", "slope,speed_ms"][kind];
            let scale = if kind == 1 { 100.0 } else { 1.0 };
            let mut x = first;
            let mut text = format!("{header}\n");
            for (step, v) in rows {
                text.push_str(&format!("{},{v}\n", x * scale));
                x += step;
            }
            CostFunction::Table(Table::parse(&text, "random.csv").unwrap())
        })
}

fn function_strategy() -> impl Strategy<Value = CostFunction> {
    let named = all_functions();
    prop_oneof![
        3 => (0..named.len()).prop_map(move |i| named[i].clone()),
        1 => table_strategy(),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn contract_holds(
        f in function_strategy(),
        limit in limit_strategy(),
        raw in prop::collection::vec((0.05f64..50.0, -3.0f64..3.0), 1..40),
        lambda in 0.01f64..100.0,
        pts in prop::collection::vec((0.0f64..100.0, 0.0f64..100.0, 0.0f64..60.0), 2..30),
    ) {
        // Keep the slopes inside the limit, with some exactly at it.
        let moves = raw
            .into_iter()
            .enumerate()
            .map(|(i, (ds, s))| {
                let s = s.clamp(-limit.max_down, limit.max_up);
                match i % 7 {
                    0 => (ds, limit.max_up.min(3.0)),
                    1 => (ds, -limit.max_down.min(3.0)),
                    _ => (ds, s),
                }
            })
            .collect();
        let case = Contract { limit, moves, lambda, points: pts };
        if let Err(e) = f.with_cost(&case) {
            return Err(TestCaseError::fail(format!("{f}: {e}")));
        }
    }

    /// The least cost per metre is tight: some allowed slope costs no more than the bound plus
    /// 0.2 % (sampled every 1e-4). Tables are left out: their least value is at a row or at a
    /// limit by construction, tested exactly in `table_interpolates_and_cuts`.
    #[test]
    fn min_cost_per_metre_is_attained(
        f in (0..all_functions().len() - 2).prop_map(|i| all_functions()[i].clone()),
        limit in limit_strategy(),
    ) {
        struct Tight(SlopeLimit);
        impl CostVisitor<Result<(), String>> for Tight {
            fn visit<C: MoveCost + 'static>(self, f: C) -> Result<(), String> {
                let m = f.min_cost_per_metre(self.0);
                let lo = (-self.0.max_down).max(-3.0);
                let hi = self.0.max_up.min(3.0);
                let best = (0..=60_000)
                    .map(|i| lo + (hi - lo) * f64::from(i) / 60_000.0)
                    .filter(|&s| f.allows(1.0, s))
                    .map(|s| f.cost(1.0, s))
                    .fold(f64::INFINITY, f64::min);
                if best.is_finite() && best > m * (1.0 + 2e-3) + 1e-9 {
                    return Err(format!("bound {m} far below the sampled least cost {best}"));
                }
                Ok(())
            }
        }
        if let Err(e) = f.with_cost(Tight(limit)) {
            return Err(TestCaseError::fail(format!("{f}: {e}")));
        }
    }
}

// ---------------------------------------------------------------------------------------------
// L*, A* and Dijkstra on random DEMs, with a search space built from each function alone.

/// A DEM as a search space: 8 or 16 neighbours, every move allowed by the slope limit and the
/// function, heuristic `lower_bound(Euclidean planar distance, height to the goal)`.
struct Dem<C> {
    w: usize,
    h: usize,
    z: Vec<f64>,
    cell: f64,
    dirs: Vec<(i64, i64)>,
    cost: C,
    limit: SlopeLimit,
    dg_min: f64,
    dg_max: f64,
}

impl<C: MoveCost> Dem<C> {
    fn new(
        w: usize,
        h: usize,
        z: Vec<f64>,
        cell: f64,
        n: usize,
        cost: C,
        limit: SlopeLimit,
    ) -> Self {
        let dirs: Vec<(i64, i64)> = lstar_terrain::Neighbourhood::from_count(n)
            .expect("8 or 16 neighbours")
            .offsets()
            .iter()
            .map(|&(c, r)| (i64::from(c), i64::from(r)))
            .collect();
        let len = |(a, b): (i64, i64)| cell * ((a * a + b * b) as f64).sqrt();
        let shortest = dirs.iter().copied().map(len).fold(f64::INFINITY, f64::min);
        let relief = z.iter().fold(f64::NEG_INFINITY, |a, &b| a.max(b))
            - z.iter().fold(f64::INFINITY, |a, &b| a.min(b));
        let dg_min = shortest * cost.min_cost_per_metre(limit);
        // Per move length: a shorter move with the same height change is steeper, and for a
        // non-linear function may cost more than the longest move.
        let dg_max = dirs
            .iter()
            .map(|&d| {
                let ds = len(d);
                let climb = relief.min(limit.max_up * ds);
                let descent = relief.min(limit.max_down * ds);
                cost.max_cost(ds, climb, descent)
            })
            .fold(0.0, f64::max);
        Self {
            w,
            h,
            z,
            cell,
            dirs,
            cost,
            limit,
            dg_min,
            dg_max,
        }
    }

    fn moves(&self, node: usize, mut visit: impl FnMut(usize, f64, f64)) {
        let (c, r) = ((node % self.w) as i64, (node / self.w) as i64);
        for &(dc, dr) in &self.dirs {
            let (tc, tr) = (c + dc, r + dr);
            if tc < 0 || tr < 0 || tc >= self.w as i64 || tr >= self.h as i64 {
                continue;
            }
            let j = tr as usize * self.w + tc as usize;
            let ds = self.cell * ((dc * dc + dr * dr) as f64).sqrt();
            let dh = self.z[j] - self.z[node];
            if allowed(self.limit, ds, dh) && self.cost.allows(ds, dh) {
                visit(j, ds, dh);
            }
        }
    }
}

impl<C: MoveCost> Space for Dem<C> {
    fn len(&self) -> usize {
        self.z.len()
    }

    fn for_each_successor<F: FnMut(NodeId, f64)>(&self, node: NodeId, mut visit: F) {
        self.moves(node as usize, |j, ds, dh| {
            visit(j as NodeId, self.cost.cost(ds, dh))
        });
    }

    fn heuristic(&self, node: NodeId, goal: NodeId) -> f64 {
        let (u, g) = (node as usize, goal as usize);
        let dx = (u % self.w) as f64 - (g % self.w) as f64;
        let dy = (u / self.w) as f64 - (g / self.w) as f64;
        let planar = self.cell * (dx * dx + dy * dy).sqrt();
        self.cost
            .lower_bound(planar, self.z[g] - self.z[u], self.limit)
    }

    fn dg_min(&self) -> f64 {
        self.dg_min
    }

    fn dg_max(&self) -> Option<f64> {
        Some(self.dg_max)
    }
}

struct Agree {
    w: usize,
    h: usize,
    z: Vec<f64>,
    cell: f64,
    n: usize,
    limit: SlopeLimit,
    pairs: Vec<(usize, usize)>,
}

impl CostVisitor<Result<(), String>> for &Agree {
    fn visit<C: MoveCost + 'static>(self, f: C) -> Result<(), String> {
        let dem = Dem::new(
            self.w,
            self.h,
            self.z.clone(),
            self.cell,
            self.n,
            f,
            self.limit,
        );
        // dg_min and dg_max bound every edge.
        for u in 0..dem.len() {
            let mut bad = None;
            dem.for_each_successor(u as NodeId, |_, c| {
                if c < dem.dg_min * (1.0 - 1e-12) || c > dem.dg_max * (1.0 + 1e-12) {
                    bad = Some(c);
                }
            });
            if let Some(c) = bad {
                return Err(format!("edge {c} outside [{}, {}]", dem.dg_min, dem.dg_max));
            }
        }
        for &(s, g) in &self.pairs {
            let (s, g) = ((s % dem.len()) as NodeId, (g % dem.len()) as NodeId);
            three_searches_agree(&dem, s, g)?;
        }
        Ok(())
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(120))]

    #[test]
    fn searches_agree(
        f in function_strategy(),
        (w, h) in (2usize..14, 2usize..14),
        seed in any::<u64>(),
        amplitude in 0.0f64..20.0,
        cell in 0.5f64..30.0,
        n in prop_oneof![Just(8usize), Just(16usize)],
        // Finite limits: without one, steep random moves make exponential functions' cost
        // ratios exceed L*'s ring budget (a documented refusal, not what this test checks).
        (up, down) in (prop_oneof![Just(0.85), 0.05f64..2.0], prop_oneof![Just(0.85), 0.05f64..2.0]),
        pairs in prop::collection::vec((0usize..200, 0usize..200), 1..4),
    ) {
        let mut rng = lstar_core::rng::SplitMix64::new(seed);
        let z = (0..w * h).map(|_| amplitude * rng.next_f64()).collect();
        let limit = SlopeLimit { max_up: up, max_down: down };
        let case = Agree { w, h, z, cell, n, limit, pairs };
        if let Err(e) = f.with_cost(&case) {
            return Err(TestCaseError::fail(format!("{f}: {e}")));
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The registry: names, units, parameters and errors.

#[test]
fn every_listed_name_parses_with_its_unit() {
    for info in FUNCTIONS.iter().filter(|f| f.name != "table") {
        let f: CostFunction = info.name.parse().unwrap();
        assert_eq!(f.name(), info.name);
        assert_eq!(f.unit().symbol(), info.unit, "{}", info.name);
        assert_eq!(f.to_string().parse::<CostFunction>().unwrap(), f);
        assert!(!info.source.is_empty() && !info.summary.is_empty());
    }
    let r: CostFunction = "rwalk:a=0.8,b=7,c=1,d=-2,slope_factor=-0.25"
        .parse()
        .unwrap();
    assert_eq!(r.to_string().parse::<CostFunction>().unwrap(), r);
    assert_eq!(r.unit(), CostUnit::Seconds);
    assert_eq!(
        "LLOBERA-SLUCKIN".parse::<CostFunction>().unwrap().unit(),
        CostUnit::Kilojoules
    );
}

#[test]
fn bad_specifications_are_clear_errors() {
    let err = |s: &str| s.parse::<CostFunction>().unwrap_err().to_string();
    let unknown = err("toblr");
    for name in [
        "tobler",
        "rwalk",
        "herzog-vehicle",
        "campbell2019",
        "table:FILE",
    ] {
        assert!(unknown.contains(name), "{unknown}");
    }
    for (spec, needle) in [
        ("herzog-vehicle:s_crit=0", "s_crit"),
        ("herzog-vehicle:s_crit=-3", "s_crit"),
        ("herzog-vehicle:s_crit=NaN", "finite"),
        ("herzog-vehicle:s_crit=abc", "a number"),
        ("herzog-vehicle:s_crit=5,s_crit=6", "once"),
        ("herzog-vehicle:slope=5", "s_crit"),
        ("tobler:k=2", "none"),
        ("rwalk:a=0", "`a`"),
        ("rwalk:d=1", "`d`"),
        ("rwalk:c=4", "`c`"),
        ("rwalk:slope_factor=0.1", "slope_factor"),
        ("rwalk:e=1", "a, b, c, d, slope_factor"),
        ("table:", "FILE"),
        ("table:/nonexistent/vf.csv", "/nonexistent/vf.csv"),
    ] {
        let e = err(spec);
        assert!(e.contains(needle), "{spec}: {e}");
    }
}

#[test]
fn table_errors_name_the_line() {
    for (text, line, needle) in [
        ("slope,multiplier\n0,1\n", 0, "at least two rows"),
        ("", 0, "at least two rows"),
        ("0,1\n0.1,2\n0.1,3\n", 3, "not above"),
        ("0,1\n# comment\n\n-1,2\n", 4, "not above"),
        ("0,1\n1,-2\n", 2, "> 0"),
        ("0,1\n1,0\n", 2, "> 0"),
        ("0,1\n1,inf\n", 2, "> 0"),
        ("0,1\n1\n", 2, "two numbers"),
        ("0,1\n1,2,3\n", 2, "two numbers"),
        ("slope,wrong\n0,1\n1,2\n", 1, "header"),
        ("slope_deg,multiplier\n0,1\n95,2\n", 3, "(-90, 90)"),
        ("0,1\nslope,multiplier\n", 2, "two numbers"),
    ] {
        let e = Table::parse(text, "t.csv").unwrap_err().to_string();
        assert!(e.contains("t.csv") && e.contains(needle), "{text:?}: {e}");
        if line > 0 {
            assert!(e.contains(&format!("line {line}")), "{text:?}: {e}");
        }
    }
}

#[test]
fn table_interpolates_and_cuts() {
    let dir = std::env::temp_dir().join(format!("lstar-table-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("vf.csv");
    std::fs::write(&path, "slope_deg,multiplier\n-30,3\n0,1\n30,4\n").unwrap();
    let f: CostFunction = format!("table:{}", path.display()).parse().unwrap();
    let CostFunction::Table(t) = &f else {
        panic!("{f:?}")
    };
    assert_eq!(t.unit(), CostUnit::Cost);
    // 15° up: halfway between 1 and 4.
    let s = 15f64.to_radians().tan();
    assert!(close(t.cost(10.0, 10.0 * s), 25.0, 1e-12));
    assert!(t.allows(10.0, 10.0 * 30f64.to_radians().tan() * 0.999));
    assert!(!t.allows(10.0, 10.0 * 31f64.to_radians().tan()));
    assert!(!t.allows(10.0, -10.0 * 31f64.to_radians().tan()));
    // The least multiplier over ±10° is 1 (the 0° row), less a few ulps for the rounding of
    // the interpolation.
    let least = t.min_cost_per_metre(SlopeLimit::symmetric(10f64.to_radians().tan()));
    assert!(least <= 1.0 && close(least, 1.0, 1e-14), "{least}");
    let up_only = SlopeLimit {
        max_up: 10f64.to_radians().tan(),
        max_down: 0.0,
    };
    assert!(close(t.min_cost_per_metre(up_only), 1.0, 1e-14));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn tobler_bound_is_the_peak_speed_clamped_to_the_limit() {
    let t = Tobler::on_path();
    assert!(close(
        t.min_cost_per_metre(SlopeLimit::default()),
        0.6,
        1e-15
    ));
    // Descents limited to 2 %: the best allowed slope is −0.02.
    let l = SlopeLimit {
        max_up: 0.85,
        max_down: 0.02,
    };
    assert!(close(
        t.min_cost_per_metre(l),
        0.6 * (3.5f64 * 0.03).exp(),
        1e-15
    ));
    let n = NaismithLangmuir;
    assert!(close(
        n.min_cost_per_metre(SlopeLimit::default()),
        0.72 - 2.0 * 12f64.to_radians().tan(),
        1e-12
    ));
    assert!(close(
        n.min_cost_per_metre(SlopeLimit::symmetric(0.05)),
        0.72,
        1e-15
    ));
    let r = Rwalk::default();
    assert!(close(
        r.min_cost_per_metre(SlopeLimit::default()),
        0.72 - 1.9998 * 0.2125,
        1e-15
    ));
    assert!(close(
        r.min_cost_per_metre(SlopeLimit::symmetric(0.1)),
        0.72 - 0.19998,
        1e-15
    ));
}

// ---------------------------------------------------------------------------------------------
// The same on `TerrainSpace<C>`: its moves, heuristic and bounds with every function.

struct OnTerrain {
    dem: lstar_terrain::Raster<f32>,
    n: lstar_terrain::Neighbourhood,
    model: lstar_terrain::CostModel,
    pairs: Vec<(usize, usize)>,
}

impl CostVisitor<Result<(), String>> for &OnTerrain {
    fn visit<C: MoveCost + 'static>(self, f: C) -> Result<(), String> {
        let space = lstar_terrain::TerrainSpace::with_cost(
            std::borrow::Cow::Borrowed(&self.dem),
            self.n,
            self.model.clone(),
            f,
            &lstar_terrain::TerrainOptions::default(),
        )
        .map_err(|e| e.to_string())?;
        let len = space.len();
        let (dg_min, dg_max) = (space.dg_min(), space.dg_max().unwrap_or(f64::INFINITY));
        let goal = (self.pairs[0].1 % len) as NodeId;
        let h = space.heuristic_to(goal);
        for u in 0..len as NodeId {
            let mut bad = None;
            space.for_each_successor(u, |v, c| {
                if c < dg_min * (1.0 - 1e-12) || c > dg_max * (1.0 + 1e-12) {
                    bad = Some(format!("edge {c} outside [{dg_min}, {dg_max}]"));
                }
                if h(u) > c + h(v) + 1e-9 * c {
                    bad = Some(format!("h({u}) {} > c {c} + h({v}) {}", h(u), h(v)));
                }
            });
            if let Some(e) = bad {
                return Err(e);
            }
        }
        for &(s, g) in &self.pairs {
            let (s, g) = ((s % len) as NodeId, (g % len) as NodeId);
            if !space.is_free_node(s) || !space.is_free_node(g) {
                continue;
            }
            three_searches_agree(&space, s, g)?;
        }
        Ok(())
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(120))]

    #[test]
    fn terrain_space_searches_agree(
        f in function_strategy(),
        (w, h) in (2usize..14, 2usize..14),
        seed in any::<u64>(),
        amplitude in 0.0f64..20.0,
        holes in 0.0f64..0.2,
        cell in 0.5f64..30.0,
        n in prop_oneof![Just(4usize), Just(8usize), Just(16usize)],
        (up, down) in (0.05f64..2.0, 0.05f64..2.0),
        pairs in prop::collection::vec((0usize..200, 0usize..200), 1..4),
    ) {
        let mut rng = lstar_core::rng::SplitMix64::new(seed);
        let mut next = move || rng.next_f64();
        #[allow(clippy::cast_possible_truncation)]
        let z = (0..w * h)
            .map(|_| if next() < holes { f32::NAN } else { (amplitude * next()) as f32 })
            .collect();
        let dem = lstar_terrain::Raster::new(w, h, z)
            .unwrap()
            .with_geotransform(lstar_terrain::GeoTransform::unit(cell))
            .unwrap();
        let model = lstar_terrain::CostModel::slope_rule().with_slope_limit(up, down).unwrap();
        let n = lstar_terrain::Neighbourhood::from_count(n).unwrap();
        let case = OnTerrain { dem, n, model, pairs };
        if let Err(e) = f.with_cost(&case) {
            return Err(TestCaseError::fail(format!("{f}: {e}")));
        }
    }
}

/// The model's weights belong to the slope function alone: a function that never reads them
/// builds and plans with a NaN weight, the slope function refuses it, naming the field.
#[test]
fn weights_are_checked_by_the_slope_function_only() {
    use lstar_terrain::{CostModel, Neighbourhood, Raster, SlopeCost, TerrainError, TerrainSpace};
    use std::borrow::Cow;
    let z: Vec<f32> = (0..64u8)
        .map(|i| f32::from(i % 8) * 0.7 + f32::from(i / 8))
        .collect();
    let dem = Raster::new(8, 8, z).unwrap();
    let options = lstar_terrain::TerrainOptions::default();
    let plain = CostModel::slope_rule();
    let nan_up = CostModel {
        up_weight: f64::NAN,
        ..plain.clone()
    };
    let tobler = |model: &CostModel| {
        TerrainSpace::with_cost(
            Cow::Borrowed(&dem),
            Neighbourhood::Eight,
            model.clone(),
            Tobler::on_path(),
            &options,
        )
    };
    let space = tobler(&nan_up).expect("Tobler reads no weight");
    three_searches_agree(&space, 0, 63).unwrap();
    let with_nan = LStar::default().search(&space, 0, 63).unwrap().cost();
    let with_plain = LStar::default()
        .search(&tobler(&plain).unwrap(), 0, 63)
        .unwrap()
        .cost();
    assert!(with_nan.is_some_and(f64::is_finite), "{with_nan:?}");
    assert_eq!(with_nan, with_plain);

    let refused = |result: Result<TerrainSpace<'_, SlopeCost>, TerrainError>, field: &str| {
        let e = result.expect_err("the slope function reads the weights");
        assert!(
            matches!(e, TerrainError::InvalidParameter { field: f, .. } if f == field),
            "{e:?}"
        );
        let text = e.to_string();
        assert!(
            text.contains(field) && text.contains("a finite number >= 0"),
            "{text}"
        );
    };
    let slope_space = |model: &CostModel| {
        TerrainSpace::with_options(
            Cow::Borrowed(&dem),
            Neighbourhood::Eight,
            model.clone(),
            &options,
        )
    };
    refused(slope_space(&nan_up), "up_weight");
    let negative_down = CostModel {
        down_weight: -1.0,
        ..plain.clone()
    };
    refused(slope_space(&negative_down), "down_weight");
    // A slope function given directly is checked too, whatever the model says.
    let direct = SlopeCost {
        up_weight: f64::INFINITY,
        ..plain.slope_cost()
    };
    refused(
        TerrainSpace::with_cost(
            Cow::Borrowed(&dem),
            Neighbourhood::Eight,
            plain,
            direct,
            &options,
        ),
        "up_weight",
    );
}
