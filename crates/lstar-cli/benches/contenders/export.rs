//! Export for the peers

#[allow(clippy::wildcard_imports)]
use super::*;

pub(super) fn write_asc(path: &Path, raster: &Raster<f32>, cell: f64) {
    let mut s = format!(
        "ncols {}\nnrows {}\nxllcorner 0\nyllcorner 0\ncellsize {cell:?}\nNODATA_value -9999\n",
        raster.width(),
        raster.height()
    );
    for row in raster.data().chunks(raster.width()) {
        for (i, v) in row.iter().enumerate() {
            if i > 0 {
                s.push(' ');
            }
            if v.is_finite() {
                let _ = write!(s, "{v:?}");
            } else {
                s.push_str("-9999");
            }
        }
        s.push('\n');
    }
    std::fs::write(path, s).expect("write asc");
}

/// Runs one query with L\* on a space built with `neighbourhood`, `corners` and `model`, timing
/// the median of `repeat` runs.
pub(super) fn ours_on(
    raster: &Raster<f32>,
    neighbourhood: Neighbourhood,
    corners: Corners,
    model: CostModel,
    q: (NodeId, NodeId),
    repeat: usize,
) -> (f64, usize, f64, f64) {
    let options = TerrainOptions {
        corners,
        obstacles: None,
        friction: None,
    };
    let space = TerrainSpace::with_options(
        std::borrow::Cow::Borrowed(raster),
        neighbourhood,
        model,
        &options,
    )
    .expect("space");
    let m = measure(Contender::lstar(), &space, &[q], repeat);
    let a = measure(Contender::astar(), &space, &[q], repeat);
    check_agreement("export", &[m.clone(), a.clone()]);
    let r = &m.results[0];
    (r.cost.expect("path"), r.steps, m.median, a.median)
}

pub(super) fn export(opts: &Opts, dir: &Path) {
    std::fs::create_dir_all(dir).expect("export dir");
    let side = if opts.quick { 256 } else { 1024 };
    let raster = generated(side);
    let cell = raster.geotransform.pixel_x;
    let space =
        TerrainSpace::new(&raster, Neighbourhood::Eight, CostModel::slope_rule()).expect("space");
    let (q, reach) = corner_query(&space).expect("corner query");
    drop(reach);
    let (s, g) = (space.cell(q.0), space.cell(q.1));
    drop(space);
    let npy = dir.join(format!("fractal{side}.npy"));
    let asc = dir.join(format!("fractal{side}.asc"));
    std::fs::write(&npy, lstar_io::npy::to_npy(&raster)).expect("write npy");
    write_asc(&asc, &raster, cell);
    let k = 1.0;
    let walk = CostModel::slope_rule()
        .without_slope_limit()
        .with_up_weight(k)
        .expect("model");
    let configs = export_configs(walk);
    let runs: Vec<String> = configs
        .into_iter()
        .map(|(key, neighbourhood, corners, model)| {
            let (cost, steps, t, ta) = ours_on(&raster, neighbourhood, corners, model, q, opts.repeat);
            format!(
                "  \"{key}\": {{\"cost\": {cost:?}, \"steps\": {steps}, \"lstar_ms\": {:.3}, \"astar_ms\": {:.3}}}",
                t * 1e3,
                ta * 1e3
            )
        })
        .collect();
    let json = format!(
        "{{\n  \"dem\": \"fractal {side}² (generated, seed {SEED:#x})\",\n  \"npy\": {:?},\n  \"asc\": {:?},\n  \
         \"width\": {side},\n  \"height\": {side},\n  \"cell_size\": {cell:?},\n  \
         \"start\": [{}, {}],\n  \"goal\": [{}, {}],\n  \"up_weight_k\": {k:?},\n{}\n}}\n",
        npy.display().to_string(),
        asc.display().to_string(),
        s.0,
        s.1,
        g.0,
        g.1,
        runs.join(",\n"),
    );
    std::fs::write(dir.join("query.json"), &json).expect("write json");
    out(&format!(
        "Exported {} and {} (cell size {cell} m); query and our costs in {}:\n\n```json\n{json}```",
        npy.display(),
        asc.display(),
        dir.join("query.json").display()
    ));
}

/// Each way of planning the exported query, under its key in query.json (`walk`: the slope
/// rule's cost without its limit).
fn export_configs(walk: CostModel) -> [(&'static str, Neighbourhood, Corners, CostModel); 6] {
    [
        (
            "distance_8_ignore_corners",
            Neighbourhood::Eight,
            Corners::Ignore,
            CostModel::distance(),
        ),
        (
            "distance_8_no_cutting",
            Neighbourhood::Eight,
            Corners::NoCutting,
            CostModel::distance(),
        ),
        (
            "walk_8_ignore_corners",
            Neighbourhood::Eight,
            Corners::Ignore,
            walk.clone(),
        ),
        (
            "walk_16_ignore_corners",
            Neighbourhood::Sixteen,
            Corners::Ignore,
            walk.clone(),
        ),
        (
            "walk_8_no_cutting",
            Neighbourhood::Eight,
            Corners::NoCutting,
            walk,
        ),
        (
            "slope_rule_8",
            Neighbourhood::Eight,
            Corners::NoCutting,
            CostModel::slope_rule(),
        ),
    ]
}
