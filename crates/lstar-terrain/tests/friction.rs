//! Friction rasters: L\*, A\* and Dijkstra agree with friction on random DEMs (checked against a
//! reference Dijkstra over `move_cost`), the heuristic stays consistent and the bounds hold, a
//! constant multiplier scales every cost, an r.walk term with zero friction changes nothing, and
//! bad rasters are refused.

use std::borrow::Cow;
use std::collections::BinaryHeap;

use lstar_core::{AStar, Dijkstra, LStar, NodeId, Space};
use lstar_terrain::functions::{Rwalk, Tobler};
use lstar_terrain::{
    CostModel, Friction, FrictionMode, GeoTransform, MoveCost, Neighbourhood, Raster, TerrainError,
    TerrainOptions, TerrainSpace,
};
use proptest::prelude::*;

struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn dem(w: usize, h: usize, rng: &mut Rng) -> Raster<f32> {
    let z = (0..w * h)
        .map(|_| {
            if rng.next() < 0.08 {
                f32::NAN
            } else {
                (rng.next() * 4.0) as f32
            }
        })
        .collect();
    Raster::new(w, h, z)
        .unwrap()
        .with_geotransform(GeoTransform::unit(5.0))
        .unwrap()
}

/// Friction in `[lo, lo + 3)`, with some NaN cells.
fn friction(w: usize, h: usize, lo: f32, rng: &mut Rng) -> Raster<f32> {
    let f = (0..w * h)
        .map(|_| {
            if rng.next() < 0.05 {
                f32::NAN
            } else {
                lo + (rng.next() * 3.0) as f32
            }
        })
        .collect();
    Raster::new(w, h, f).unwrap()
}

fn model() -> CostModel {
    CostModel::slope_rule().with_slope_limit(0.9, 1.2).unwrap()
}

fn options(f: Friction) -> TerrainOptions {
    TerrainOptions {
        friction: Some(f),
        ..TerrainOptions::default()
    }
}

/// Dijkstra over `move_cost` on every neighbourhood offset: independent of the space's
/// successor loop, heuristic and bounds.
fn reference<C: MoveCost>(space: &TerrainSpace<'_, C>, start: NodeId, goal: NodeId) -> Option<f64> {
    #[derive(PartialEq)]
    struct Entry(f64, NodeId);
    impl Eq for Entry {}
    impl PartialOrd for Entry {
        fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
            Some(self.cmp(o))
        }
    }
    impl Ord for Entry {
        fn cmp(&self, o: &Self) -> std::cmp::Ordering {
            o.0.total_cmp(&self.0)
        }
    }
    // The searches report start = goal as a one-cell path, obstacle or not.
    if start == goal {
        return Some(0.0);
    }
    if !space.is_free_node(start) {
        return None;
    }
    let mut dist = vec![f64::INFINITY; space.len()];
    dist[start as usize] = 0.0;
    let mut heap = BinaryHeap::from([Entry(0.0, start)]);
    while let Some(Entry(d, u)) = heap.pop() {
        if d > dist[u as usize] {
            continue;
        }
        if u == goal {
            return Some(d);
        }
        let (c, r) = space.cell(u);
        for &(dc, dr) in space.neighbourhood().offsets() {
            let (Some(vc), Some(vr)) = (
                c.checked_add_signed(dc as isize),
                r.checked_add_signed(dr as isize),
            ) else {
                continue;
            };
            let Some(v) = space.node(vc, vr) else {
                continue;
            };
            if let Some(cost) = space.move_cost(u, v) {
                let nd = d + cost;
                if nd < dist[v as usize] {
                    dist[v as usize] = nd;
                    heap.push(Entry(nd, v));
                }
            }
        }
    }
    None
}

fn check<C: MoveCost>(space: &TerrainSpace<'_, C>, start: NodeId, goal: NodeId) {
    let want = reference(space, start, goal);
    let l = LStar::default().search(space, start, goal).unwrap();
    let a = AStar::default().search(space, start, goal).unwrap();
    let d = Dijkstra.search(space, start, goal).unwrap();
    for (name, got) in [("L*", l.cost()), ("A*", a.cost()), ("Dijkstra", d.cost())] {
        match (got, want) {
            (Some(g), Some(w)) => assert!((g - w).abs() <= 1e-9 * w.max(1.0), "{name} {g} vs {w}"),
            (None, None) => {}
            _ => panic!("{name} found {got:?}, reference {want:?}"),
        }
    }
    let h = space.heuristic_to(goal);
    for u in 0..space.len() as NodeId {
        space.for_each_successor(u, |v, c| {
            assert!(
                c >= space.dg_min() * (1.0 - 1e-12),
                "{c} below dg_min {}",
                space.dg_min()
            );
            assert!(
                c <= space.dg_max().unwrap() * (1.0 + 1e-12),
                "{c} above dg_max"
            );
            assert!(h(u) <= c + h(v) + 1e-9, "h({u}) > c({u},{v}) + h({v})");
            assert_eq!(space.move_cost(u, v), Some(c));
        });
    }
}

fn space_with<C: MoveCost>(
    raster: &Raster<f32>,
    nb: Neighbourhood,
    cost: C,
    f: Friction,
) -> TerrainSpace<'_, C> {
    TerrainSpace::with_cost(Cow::Borrowed(raster), nb, model(), cost, &options(f)).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn searches_agree_with_friction(
        w in 2usize..20, h in 2usize..20, seed in any::<u64>(), nb in 0usize..3,
        lambda in 0.0f64..3.0, s in any::<prop::sample::Index>(), g in any::<prop::sample::Index>(),
    ) {
        let mut rng = Rng(seed | 1);
        let raster = dem(w, h, &mut rng);
        let nb = [Neighbourhood::Four, Neighbourhood::Eight, Neighbourhood::Sixteen][nb];
        let (start, goal) = (s.index(w * h) as NodeId, g.index(w * h) as NodeId);
        // Multipliers below 1 test the lowered bounds.
        let mul = Friction::new(friction(w, h, 0.2, &mut rng), FrictionMode::Multiply).unwrap();
        let add = Friction::new(friction(w, h, 0.0, &mut rng), FrictionMode::Rwalk { lambda }).unwrap();
        check(&space_with(&raster, nb, model().slope_cost(), mul.clone()), start, goal);
        check(&space_with(&raster, nb, Tobler::on_path(), mul.clone()), start, goal);
        check(&space_with(&raster, nb, Rwalk::default(), mul), start, goal);
        check(&space_with(&raster, nb, Rwalk::default(), add.clone()), start, goal);
        check(&space_with(&raster, nb, Tobler::on_path(), add), start, goal);
    }
}

#[test]
fn a_constant_two_doubles_every_cost_and_zero_rwalk_friction_changes_nothing() {
    let mut rng = Rng(12_345);
    let raster = dem(12, 9, &mut rng);
    let plain = TerrainSpace::with_cost(
        Cow::Borrowed(&raster),
        Neighbourhood::Sixteen,
        model(),
        Rwalk::default(),
        &TerrainOptions::default(),
    )
    .unwrap();
    let two = Friction::new(
        Raster::filled(12, 9, 2.0f32).unwrap(),
        FrictionMode::Multiply,
    )
    .unwrap();
    let zero = Friction::new(
        Raster::filled(12, 9, 0.0f32).unwrap(),
        FrictionMode::Rwalk { lambda: 1.0 },
    )
    .unwrap();
    let doubled = space_with(&raster, Neighbourhood::Sixteen, Rwalk::default(), two);
    let same = space_with(&raster, Neighbourhood::Sixteen, Rwalk::default(), zero);
    let mut moves = 0;
    for u in 0..plain.len() as NodeId {
        plain.for_each_successor(u, |v, c| {
            moves += 1;
            assert_eq!(doubled.move_cost(u, v), Some(2.0 * c));
            assert_eq!(same.move_cost(u, v), Some(c));
        });
    }
    assert!(moves > 100, "only {moves} moves");
    let goal = plain.len() as NodeId - 1;
    let (a, b) = (
        LStar::default().search(&plain, 0, goal).unwrap().cost(),
        LStar::default().search(&doubled, 0, goal).unwrap().cost(),
    );
    if let (Some(a), Some(b)) = (a, b) {
        assert!((b - 2.0 * a).abs() <= 1e-9 * b);
    } else {
        assert_eq!(a.is_some(), b.is_some());
    }
}

#[test]
fn rwalk_mode_adds_lambda_times_mean_friction_times_length() {
    let raster = Raster::new(2, 1, vec![0.0f32, 0.0])
        .unwrap()
        .with_geotransform(GeoTransform::unit(10.0))
        .unwrap();
    let f = Friction::new(
        Raster::new(2, 1, vec![1.0f32, 3.0]).unwrap(),
        FrictionMode::Rwalk { lambda: 0.5 },
    )
    .unwrap();
    let space = space_with(&raster, Neighbourhood::Four, Rwalk::default(), f);
    // 0.72 s/m · 10 m + 0.5 · 2 · 10 m.
    assert!((space.move_cost(0, 1).unwrap() - (7.2 + 10.0)).abs() < 1e-12);
}

#[test]
fn nan_friction_is_an_obstacle() {
    let raster = Raster::filled(3, 1, 0.0f32)
        .unwrap()
        .with_geotransform(GeoTransform::unit(1.0))
        .unwrap();
    let f = Friction::new(
        Raster::new(3, 1, vec![1.0f32, f32::NAN, 1.0]).unwrap(),
        FrictionMode::Multiply,
    )
    .unwrap();
    let space = space_with(&raster, Neighbourhood::Four, model().slope_cost(), f);
    assert!(!space.is_free(1, 0));
    assert!(space.is_free(0, 0));
    assert!(!LStar::default().search(&space, 0, 2).unwrap().is_found());
}

#[test]
fn bad_friction_is_refused() {
    let neg = Raster::new(3, 2, vec![1.0f32, 1.0, 1.0, 1.0, -0.5, 1.0]).unwrap();
    let e = Friction::new(neg, FrictionMode::Rwalk { lambda: 1.0 }).unwrap_err();
    assert!(
        matches!(e, TerrainError::BadCell { col: 1, row: 1, .. }),
        "{e}"
    );
    assert!(e.to_string().contains("(1, 1)"), "{e}");
    let zero = Raster::new(2, 1, vec![1.0f32, 0.0]).unwrap();
    assert!(Friction::new(zero.clone(), FrictionMode::Multiply).is_err());
    assert!(Friction::new(zero.clone(), FrictionMode::Rwalk { lambda: 1.0 }).is_ok());
    let inf = Raster::new(2, 1, vec![f32::INFINITY, 1.0]).unwrap();
    assert!(Friction::new(inf, FrictionMode::Multiply).is_err());
    for lambda in [-1.0, f64::NAN, f64::INFINITY] {
        assert!(Friction::new(zero.clone(), FrictionMode::Rwalk { lambda }).is_err());
    }
    // Wrong size.
    let raster = Raster::filled(3, 3, 0.0f32).unwrap();
    let f = Friction::new(
        Raster::filled(3, 2, 1.0f32).unwrap(),
        FrictionMode::Multiply,
    )
    .unwrap();
    let e = TerrainSpace::with_cost(
        Cow::Borrowed(&raster),
        Neighbourhood::Eight,
        model(),
        model().slope_cost(),
        &options(f),
    )
    .err()
    .unwrap();
    assert!(
        matches!(
            e,
            TerrainError::Misaligned {
                what: "friction raster",
                ..
            }
        ),
        "{e}"
    );
}
