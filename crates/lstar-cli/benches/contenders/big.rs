//! big: 16384² within 24 GiB

#[allow(clippy::wildcard_imports)]
use super::*;

pub(super) fn big(opts: &Opts) {
    header("16384² corner to corner", &command(opts, "big"));
    let side = if opts.quick { 2048 } else { 16384 };
    let t = Instant::now();
    let raster = generated(side);
    let gen = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let space =
        TerrainSpace::new(&raster, Neighbourhood::Eight, CostModel::slope_rule()).expect("space");
    let build = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let (q, reach) = corner_query(&space).expect("corner query");
    drop(reach);
    let pick = t.elapsed().as_secs_f64();
    let before = status_kib("VmRSS:");
    let t = Instant::now();
    // As the Planner searches: the grid loop (exact L* is one it serves).
    let lstar = Algorithm::LStar(LStar::default());
    let r = space
        .search_grid(&lstar, q.0, q.1, &mut Scratch::new(), &Limits::default())
        .expect("the grid loop serves exact L*");
    let search = t.elapsed().as_secs_f64();
    let hwm = status_kib("VmHWM:");
    out(&format!(
        "fractal {side}² (generated, seed {SEED:#x}), {} cells, slope rule. generate {gen:.1} s, \
         build space {build:.1} s, pick query (flood fill) {pick:.1} s, L* search {search:.1} s, \
         {} expansions, cost {:?}. Resident before the search {:.2} GiB; peak RSS of the whole \
         process (VmHWM, including generation) {:.2} GiB.",
        fmt_int(space.len() as u64),
        fmt_int(r.stats.expansions),
        r.cost(),
        before as f64 / 1024.0 / 1024.0,
        hwm as f64 / 1024.0 / 1024.0
    ));
    assert!(r.is_found(), "no path corner to corner");
}
