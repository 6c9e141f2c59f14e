//! Long plans on real DEMs from `LSTAR_DATA` (see the data README): the SRTM3 tile N44W072
//! (geographic, White Mountains) and swisstopo's Aletsch DHM at 200 m (EPSG:2056). Skipped with
//! a message when `LSTAR_DATA` is not set or a file is missing.

#[path = "../../../testing/external.rs"]
mod external;

use std::path::PathBuf;

use lstar_core::{AStar, Dijkstra, LStar, Limits, NodeId, Scratch};
use lstar_terrain::{
    reachable, CostModel, Crs, GeoTransform, Neighbourhood, PathMetrics, Raster, TerrainInfo,
    TerrainSpace,
};

fn data_file(rel: &str) -> Option<PathBuf> {
    external::lstar_data(rel)
}

/// An SRTM `.hgt` tile: square, raw big-endian i16, −32768 void, cell centres on whole degrees,
/// named after its south-west corner.
fn load_hgt(path: &PathBuf, lat_sw: f64, lon_sw: f64) -> Raster<f32> {
    let bytes = std::fs::read(path).unwrap();
    let n = ((bytes.len() / 2) as f64).sqrt() as usize;
    assert_eq!(n * n * 2, bytes.len(), "not a square tile");
    let z: Vec<f32> = bytes
        .chunks_exact(2)
        .map(|b| match i16::from_be_bytes([b[0], b[1]]) {
            -32768 => f32::NAN,
            v => f32::from(v),
        })
        .collect();
    let step = 1.0 / (n - 1) as f64;
    Raster::new(n, n, z)
        .unwrap()
        .with_geotransform(GeoTransform {
            origin_x: lon_sw - step / 2.0,
            origin_y: lat_sw + 1.0 + step / 2.0,
            pixel_x: step,
            pixel_y: -step,
        })
        .unwrap()
        .with_crs(Crs::wgs84())
}

/// A float32 GeoTIFF with ModelPixelScale and ModelTiepoint tags.
fn load_geotiff_f32(path: &PathBuf, epsg: u32) -> Raster<f32> {
    use tiff::decoder::{Decoder, DecodingResult};
    use tiff::tags::Tag;
    let mut dec = Decoder::new(std::fs::File::open(path).unwrap()).unwrap();
    let (w, h) = dec.dimensions().unwrap();
    let scale = dec.get_tag_f64_vec(Tag::ModelPixelScaleTag).unwrap();
    let tie = dec.get_tag_f64_vec(Tag::ModelTiepointTag).unwrap();
    let nodata: Option<f64> = dec
        .get_tag_ascii_string(Tag::GdalNodata)
        .ok()
        .and_then(|s| s.trim_matches(char::from(0)).trim().parse().ok());
    let DecodingResult::F32(mut z) = dec.read_image().unwrap() else {
        panic!("not float32");
    };
    for v in &mut z {
        if nodata.is_some_and(|nd| f64::from(*v) == nd) {
            *v = f32::NAN;
        }
    }
    Raster::new(w as usize, h as usize, z)
        .unwrap()
        .with_geotransform(GeoTransform {
            origin_x: tie[3] - tie[0] * scale[0],
            origin_y: tie[4] + tie[1] * scale[1],
            pixel_x: scale[0],
            pixel_y: -scale[1],
        })
        .unwrap()
        .with_crs(Crs::epsg(epsg, false))
}

/// The free cell nearest to (`col`, `row`) along a diagonal walk.
fn free_near(space: &TerrainSpace<'_>, col: usize, row: usize) -> NodeId {
    (0..200)
        .map(|k| (col + k, row + k))
        .find(|&(c, r)| space.is_free(c, r) && space.move_mask(space.node(c, r).unwrap()) != 0)
        .map(|(c, r)| space.node(c, r).unwrap())
        .expect("a free cell")
}

/// Plans with the three searches, checks agreement and the rule along the path; returns the cost.
fn plan(space: &TerrainSpace<'_>, start: NodeId, goal: NodeId, limit: f64) -> Option<f64> {
    let mut scratch = Scratch::new();
    let limits = Limits::default();
    let t = std::time::Instant::now();
    let l = LStar::default()
        .search_with(space, start, goal, &mut scratch, &limits)
        .unwrap();
    let tl = t.elapsed();
    let a = AStar::default()
        .search_with(space, start, goal, &mut scratch, &limits)
        .unwrap();
    let d = Dijkstra
        .search_with(space, start, goal, &mut scratch, &limits)
        .unwrap();
    assert_eq!(l.is_found(), reachable(space, start)[goal as usize]);
    assert_eq!(l.is_found(), a.is_found());
    assert_eq!(l.is_found(), d.is_found());
    let path = l.path()?;
    for other in [a.cost().unwrap(), d.cost().unwrap()] {
        assert!(
            (other - path.cost).abs() <= 1e-9 * path.cost,
            "{other} vs {}",
            path.cost
        );
    }
    let m = PathMetrics::compute(space, &path.nodes).unwrap();
    assert!((m.cost - path.cost).abs() <= 1e-9 * path.cost);
    assert!(m.max_slope <= limit + 1e-12, "max slope {}", m.max_slope);
    assert!(m.steps.iter().all(|s| s.slope.abs() <= limit + 1e-12));
    eprintln!(
        "limit {limit}: cost {:.1}, planar {:.0} m, ascent {:.0} m, descent {:.0} m, {} steps, \
         L* {} expansions in {:.0} ms",
        path.cost,
        m.planar_length,
        m.ascent,
        m.descent,
        path.nodes.len(),
        l.stats.expansions,
        tl.as_secs_f64() * 1e3
    );
    Some(path.cost)
}

#[test]
fn srtm_tile_long_plans() {
    let Some(path) = data_file("dem/N44W072.hgt") else {
        return;
    };
    let dem = load_hgt(&path, 44.0, -72.0);
    assert_eq!((dem.width(), dem.height()), (1201, 1201));
    // 3" cells: about 92.6 m north-south, 66 m east-west at 44.5N, narrower to the north.
    let (dx_n, dy_n) = dem.metric_cell_size(0.0);
    let (dx_s, _) = dem.metric_cell_size(1200.0);
    assert!(
        (dy_n - 92.6).abs() < 0.1 && dx_n < dx_s && (dx_s - 66.7).abs() < 0.2,
        "{dx_n} {dx_s} {dy_n}"
    );
    let loose_space =
        TerrainSpace::new(&dem, Neighbourhood::Eight, CostModel::slope_rule()).unwrap();
    let start = free_near(&loose_space, 60, 1100);
    let goal = free_near(&loose_space, 1100, 60);
    let loose = plan(&loose_space, start, goal, 0.85).expect("the 0.85 limit connects the tile");
    let info = TerrainInfo::of(&loose_space);
    eprintln!(
        "obstacles {:.4}, forbidden moves at 0.85: {:.4}",
        info.obstacle_share(),
        info.forbidden_share()
    );
    let strict_model = CostModel::slope_rule().with_slope_limit(0.3, 0.3).unwrap();
    let strict_space = TerrainSpace::new(&dem, Neighbourhood::Eight, strict_model).unwrap();
    let strict_info = TerrainInfo::of(&strict_space);
    assert!(strict_info.forbidden_moves > info.forbidden_moves);
    if let Some(strict) = plan(&strict_space, start, goal, 0.3) {
        assert!(
            strict >= loose,
            "stricter limit is cheaper: {strict} < {loose}"
        );
    }
    // 16 neighbours are never worse than 8 (they include them, under the same corner rule).
    let s16 = TerrainSpace::new(&dem, Neighbourhood::Sixteen, CostModel::slope_rule()).unwrap();
    let c16 = plan(&s16, start, goal, 0.85).unwrap();
    assert!(c16 <= loose * (1.0 + 1e-12));
}

#[test]
fn aletsch_long_plans() {
    let Some(path) = data_file("dem/aletsch_200m.tif") else {
        return;
    };
    let dem = load_geotiff_f32(&path, 2056);
    assert!((dem.geotransform.pixel_x - 200.0).abs() < 1e-6);
    let (x, y) = dem.cell_to_map(0, 0);
    assert!(
        x > 2_400_000.0 && y > 1_000_000.0,
        "LV95 coordinates: {x} {y}"
    );
    let loose_space =
        TerrainSpace::new(&dem, Neighbourhood::Eight, CostModel::slope_rule()).unwrap();
    let (w, h) = (dem.width(), dem.height());
    let start = free_near(&loose_space, 5, 5);
    let goal = free_near(&loose_space, w - 60, h - 60);
    let loose = plan(&loose_space, start, goal, 0.85);
    let strict_model = CostModel::slope_rule().with_slope_limit(0.3, 0.3).unwrap();
    let strict_space = TerrainSpace::new(&dem, Neighbourhood::Eight, strict_model).unwrap();
    let strict = plan(&strict_space, start, goal, 0.3);
    match (loose, strict) {
        (Some(l), Some(s)) => assert!(s >= l, "stricter limit is cheaper: {s} < {l}"),
        (None, Some(_)) => panic!("the stricter limit connects what the looser did not"),
        _ => {}
    }
    assert!(loose.is_some(), "the 0.85 limit connects the two corners");
    let surface = CostModel::surface();
    let s = TerrainSpace::new(&dem, Neighbourhood::Sixteen, surface).unwrap();
    plan(&s, start, goal, 0.85).unwrap();
}
