//! The moves into a cell (`ReverseSpace`, what reversed cost fields search) against
//! `TerrainSpace::move_cost` taken over every pair of cells: the same predecessors with the same
//! cost bits, on random DEMs with every part of a move's price switched on in turn (geographic
//! lengths, roughness, friction, non-linear cost functions, 4/8/16 neighbours); and the cost
//! field's test of all neighbours at once against asking them one at a time, both ways.

use std::borrow::Cow;

use lstar_core::{NodeId, ReverseSpace, Space};
use lstar_terrain::functions::{Rwalk, Tobler};
use lstar_terrain::{
    CostModel, Crs, Friction, FrictionMode, GeoTransform, MoveCost, Neighbourhood, Raster,
    Roughness, TerrainOptions, TerrainSpace,
};
use proptest::prelude::*;

#[path = "../../../testing/random.rs"]
mod random;
use random::Rng;

/// Heights in `[0, 3)` with some nodata, on metre cells or on a geographic grid.
#[allow(clippy::cast_possible_truncation)]
fn raster(w: usize, h: usize, geographic: bool, rng: &mut Rng) -> Raster<f32> {
    let z = (0..w * h)
        .map(|_| {
            if rng.unit() < 0.08 {
                f32::NAN
            } else {
                (rng.unit() * 3.0) as f32
            }
        })
        .collect();
    let raster = Raster::new(w, h, z).unwrap();
    if geographic {
        let gt = GeoTransform {
            origin_x: 10.0,
            pixel_x: 2e-5 * (1.0 + rng.unit()),
            origin_y: -50.0 + rng.unit() * 100.0,
            pixel_y: -2e-5 * (1.0 + rng.unit()),
        };
        raster.with_geotransform(gt).unwrap().with_crs(Crs::wgs84())
    } else {
        let cell = 0.5 + rng.unit() * 4.0;
        raster.with_geotransform(GeoTransform::unit(cell)).unwrap()
    }
}

/// Up ≠ down, a slope limit, and roughness when asked.
fn model(rough: bool) -> CostModel {
    let m = CostModel::slope_rule()
        .with_slope_limit(1.0, 1.3)
        .unwrap()
        .with_up_weight(2.0)
        .unwrap()
        .with_down_weight(0.5)
        .unwrap();
    if rough {
        m.with_roughness(Roughness::relief(0.3)).unwrap()
    } else {
        m
    }
}

/// No friction, a multiplying one, or r.walk's additive term (`mode` 0, 1, 2).
#[allow(clippy::cast_possible_truncation)]
fn options(w: usize, h: usize, mode: usize, rng: &mut Rng) -> TerrainOptions {
    let friction = (mode > 0).then(|| {
        let f = rng.friction_factors(w * h);
        let mode = if mode == 1 {
            FrictionMode::Multiply
        } else {
            FrictionMode::Rwalk { lambda: 1.5 }
        };
        Friction::new(Raster::new(w, h, f).unwrap(), mode).unwrap()
    });
    TerrainOptions {
        friction,
        ..TerrainOptions::default()
    }
}

/// Every cell's predecessors, asked with and without a filter, are the cells `u` whose
/// `move_cost(u, v)` exists, with its bits.
fn check<C: MoveCost>(space: &TerrainSpace<'_, C>, rng: &mut Rng) -> Result<(), TestCaseError> {
    let n = NodeId::try_from(space.len()).unwrap();
    for v in 0..n {
        let want: Vec<(NodeId, u64)> = (0..n)
            .filter_map(|u| space.move_cost(u, v).map(|c| (u, c.to_bits())))
            .collect();
        let mut got = Vec::new();
        space.for_each_predecessor(v, |u, c| got.push((u, c.to_bits())));
        got.sort_unstable();
        prop_assert_eq!(&got, &want, "moves into {}", v);
        let keep: Vec<bool> = (0..n).map(|_| rng.unit() < 0.5).collect();
        let mut asked = Vec::new();
        space.for_each_predecessor_if(v, |u| keep[u as usize], |u, c| asked.push((u, c.to_bits())));
        asked.sort_unstable();
        let kept: Vec<_> = want
            .into_iter()
            .filter(|&(u, _)| keep[u as usize])
            .collect();
        prop_assert_eq!(asked, kept, "moves into {} asked first", v);
    }
    check_above(space, rng)
}

/// The cost field's test of all neighbours at once (`for_each_*_above`) makes the calls that
/// asking one neighbour at a time (`for_each_*_if` with `bar < cost`) makes, in the same order,
/// and counts every neighbour asked.
fn check_above<C: MoveCost>(
    space: &TerrainSpace<'_, C>,
    rng: &mut Rng,
) -> Result<(), TestCaseError> {
    let n = NodeId::try_from(space.len()).unwrap();
    // Settled (negative), open, equal to the bar, and unseen costs.
    let mut costs: Vec<f64> = (0..n)
        .map(|_| match rng.below(4) {
            0 => -rng.unit(),
            1 => 1.0,
            2 => f64::INFINITY,
            _ => rng.unit() * 2.0,
        })
        .collect();
    let costs = std::cell::Cell::from_mut(&mut costs[..]).as_slice_of_cells();
    let bar = 1.0;
    let above = |u: NodeId| bar < costs[u as usize].get();
    for v in 0..n {
        let (mut asked, mut want) = (0, Vec::new());
        let wanted = |u| {
            asked += 1;
            above(u)
        };
        space.for_each_successor_if(v, wanted, |u, c| want.push((u, c.to_bits())));
        let mut got = Vec::new();
        let tested =
            space.for_each_successor_above(v, costs, bar, |u, c| got.push((u, c.to_bits())));
        prop_assert_eq!(&got, &want, "moves from {}", v);
        prop_assert_eq!(tested, asked, "moves from {} tested", v);
        let (mut asked, mut want) = (0, Vec::new());
        let wanted = |u| {
            asked += 1;
            above(u)
        };
        space.for_each_predecessor_if(v, wanted, |u, c| want.push((u, c.to_bits())));
        let mut got = Vec::new();
        let tested =
            space.for_each_predecessor_above(v, costs, bar, |u, c| got.push((u, c.to_bits())));
        prop_assert_eq!(&got, &want, "moves into {}", v);
        prop_assert_eq!(tested, asked, "moves into {} tested", v);
    }
    Ok(())
}

fn space<'a, C: MoveCost>(
    raster: &'a Raster<f32>,
    nb: Neighbourhood,
    rough: bool,
    cost: C,
    options: &TerrainOptions,
) -> TerrainSpace<'a, C> {
    TerrainSpace::with_cost(Cow::Borrowed(raster), nb, model(rough), cost, options).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn moves_into_a_cell_are_the_forward_moves(
        w in 1usize..13, h in 1usize..13, seed in any::<u64>(), nb in 0usize..3,
        geographic in any::<bool>(), rough in any::<bool>(), friction in 0usize..3,
    ) {
        let mut rng = Rng(seed);
        let raster = raster(w, h, geographic, &mut rng);
        let nb = [Neighbourhood::Four, Neighbourhood::Eight, Neighbourhood::Sixteen][nb];
        let options = options(w, h, friction, &mut rng);
        let slope = model(rough).slope_cost();
        check(&space(&raster, nb, rough, slope, &options), &mut rng)?;
        check(&space(&raster, nb, rough, Tobler::on_path(), &options), &mut rng)?;
        check(&space(&raster, nb, rough, Rwalk::default(), &options), &mut rng)?;
    }
}
