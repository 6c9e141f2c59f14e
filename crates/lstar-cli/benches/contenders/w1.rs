//! W1 terrain

#[allow(clippy::wildcard_imports)]
use super::*;

pub(super) struct Terrain {
    label: String,
    raster: Raster<f32>,
    /// Random pairs to ask on it.
    pairs: usize,
}

pub(super) fn generated(side: usize) -> Raster<f32> {
    fractal(&FractalSpec::square(side, SEED)).expect("generated DEM")
}

pub(super) fn w1_maps(opts: &Opts) -> Vec<Terrain> {
    let mut maps = Vec::new();
    let dem = opts.data.join("dem");
    let real: &[(&str, &str)] = if opts.quick || !opts.sides.is_empty() {
        &[]
    } else {
        &[
            ("N44W072.hgt", "N44W072.hgt (SRTM3, real)"),
            (
                "topotoolbox_bigtujunga_30m.tif",
                "bigtujunga 30 m (SRTM-1, real)",
            ),
        ]
    };
    for (file, label) in real {
        let path = dem.join(file);
        match read_raster(&path, &ReadOptions::default()) {
            Ok(raster) => maps.push(Terrain {
                label: (*label).to_owned(),
                raster,
                pairs: 20,
            }),
            Err(e) => out(&format!(
                "> skipped {}: {e} (set LSTAR_DATA)",
                path.display()
            )),
        }
    }
    let chosen: Vec<(usize, usize)> = opts
        .sides
        .iter()
        .map(|&side| (side, if side > 4096 { 3 } else { 20 }))
        .collect();
    let sides: &[(usize, usize)] = if opts.quick {
        &[(128, 5), (256, 5)]
    } else if !chosen.is_empty() {
        &chosen
    } else {
        &[(1024, 20), (4096, 20), (8192, 3)]
    };
    for &(side, pairs) in sides {
        maps.push(Terrain {
            label: format!("fractal {side}² (generated, seed {SEED:#x})"),
            raster: generated(side),
            pairs,
        });
    }
    maps
}

pub(super) fn w1(opts: &Opts) {
    header(
        "W1 terrain: same map, same cost, five planners",
        &command(opts, "w1"),
    );
    out(&format!(
        "Slope rule (0.85 up/down, cost ds + 1·climb), 8 neighbours, no corner cutting. \
         pathfinding gets fixed-point costs, S = {S:.0e}: edges ceil(cost·S), heuristic floor(h·S). \
         Time: median of {} warm runs (scratch reused); cold = first run, scratch allocated; a \
         contender whose first run exceeds {SLOW_RUN_S} s gets 2 more runs and the median of the 3. \
         Dijkstra (both) runs only the corner query on maps above 2²² cells, and not at all above 2²⁴. Peak: rise of VmHWM over the resident size before the contender (its search state), \
         one process, VmHWM reset through /proc/self/clear_refs.\n",
        opts.repeat
    ));
    out("| map | cells | query | contender | median ms | CPU ms | cold ms | expansions | M exp/s (CPU) | list accesses | peak MiB | cost |");
    out("|---|---:|---|---|---:|---:|---:|---:|---:|---:|---:|---:|");
    let contenders = [
        Contender::lstar(),
        Contender::astar(),
        Contender::dijkstra(),
        Contender::PfAstar,
        Contender::PfDijkstra,
    ];
    let mut ratios = String::new();
    for map in w1_maps(opts) {
        let space = TerrainSpace::new(&map.raster, Neighbourhood::Eight, CostModel::slope_rule())
            .expect("terrain space");
        let Some((corner, reach)) = corner_query(&space) else {
            out(&format!("> {}: no corner query", map.label));
            continue;
        };
        let pairs = random_pairs(&reach, map.pairs, QUERY_SEED);
        drop(reach);
        let (sc, sr) = space.cell(corner.0);
        let (gc, gr) = space.cell(corner.1);
        for (qlabel, queries) in [
            (format!("corner ({sc},{sr})→({gc},{gr})"), vec![corner]),
            (format!("{} random pairs", pairs.len()), pairs),
        ] {
            // Dijkstra settles most of the map per query: on the large maps it runs on the corner
            // query only (its expansion count is known from it), to keep the run within reach.
            let with_dijkstra =
                (queries.len() == 1 && space.len() <= 1 << 24) || space.len() <= 1 << 22;
            let all: Vec<Measured> = contenders
                .iter()
                .filter(|c| with_dijkstra || !is_dijkstra(**c))
                .map(|&c| measure(c, &space, &queries, opts.repeat))
                .collect();
            check_agreement(&format!("{} {qlabel}", map.label), &all);
            let cells = space.len() as u64;
            for m in &all {
                out(&w1_row(&map.label, cells, &qlabel, queries.len(), m));
            }
            ratio_line(&mut ratios, &format!("{} / {qlabel}", map.label), &all);
        }
    }
    out(&format!(
        "\nRatios (median wall time, and CPU time, of the contender / L*'s):\n\n{ratios}"
    ));
}

/// One table row: a contender's times, counts and cost (the sum of costs for several queries).
fn w1_row(map: &str, cells: u64, qlabel: &str, queries: usize, m: &Measured) -> String {
    let cost = if queries == 1 {
        m.results[0]
            .cost
            .map_or("none".into(), |c| format!("{c:.3}"))
    } else {
        format!(
            "Σ {:.1}",
            m.results.iter().filter_map(|r| r.cost).sum::<f64>()
        )
    };
    let la = m.list_accesses();
    format!(
        "| {} | {} | {} | {} | {} | {} | {} | {} | {:.1} | {} | {:.0} | {} |",
        map,
        fmt_int(cells),
        qlabel,
        m.contender.name(),
        fmt_ms(m.median),
        fmt_ms(m.cpu),
        fmt_ms(m.cold),
        fmt_int(m.expansions()),
        m.expansions() as f64 / m.cpu / 1e6,
        if la == 0 { "–".into() } else { fmt_int(la) },
        mib(m.peak_delta),
        cost
    )
}

/// How much slower than L* (the first) each other contender is, in wall and CPU time.
fn ratio_line(ratios: &mut String, what: &str, all: &[Measured]) {
    let _ = write!(ratios, "- {what}: L* is");
    for m in &all[1..] {
        let _ = write!(
            ratios,
            " {:.2}× ({:.2}× CPU) faster than {};",
            m.median / all[0].median,
            m.cpu / all[0].cpu,
            m.contender.name()
        );
    }
    ratios.push('\n');
}
