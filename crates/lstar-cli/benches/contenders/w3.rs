//! W3 scaling

#[allow(clippy::wildcard_imports)]
use super::*;

pub(super) fn w3(opts: &Opts) {
    header("W3 scaling", &command(opts, "w3"));
    out(&format!(
        "Generated fractal DEMs (seed {SEED:#x}), slope rule, 8 neighbours, corner-to-corner query. \
         Median of {} warm runs (up to 30 on small maps: {} × 10⁶ / cells), wall and CPU time of \
         the searching thread; the scaling column uses CPU time, less disturbed by other \
         processes. Peak: rise of VmHWM over the resident size before the search (scratch \
         allocated in the cold run), per cell.\n",
        opts.repeat, opts.repeat
    ));
    out("| cells | side | contender | median ms | CPU ms | expansions | ns/expansion | CPU ns/expansion | list accesses/expansion | peak B/cell | CPU ns/exp vs 10⁵ |");
    out("|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|");
    let sides: &[usize] = if opts.quick {
        &[100, 316, 1000]
    } else {
        &[100, 316, 1000, 3162, 10000]
    };
    let mut reference: [Option<f64>; 2] = [None, None];
    for &side in sides {
        let raster = generated(side);
        let space = TerrainSpace::new(&raster, Neighbourhood::Eight, CostModel::slope_rule())
            .expect("space");
        let Some((q, reach)) = corner_query(&space) else {
            continue;
        };
        drop(reach);
        // Small maps get more runs (up to 30), so that each size is timed for a similar while.
        let repeat = (opts.repeat * 1_000_000 / space.len().max(1)).clamp(opts.repeat, 30);
        let all: Vec<Measured> = [Contender::lstar(), Contender::astar()]
            .iter()
            .map(|&c| measure(c, &space, &[q], repeat))
            .collect();
        check_agreement(&format!("W3 {side}²"), &all);
        for (i, m) in all.iter().enumerate() {
            let e = m.expansions().max(1) as f64;
            let ns_wall = m.median * 1e9 / e;
            let ns = m.cpu * 1e9 / e;
            if side == 316 {
                reference[i] = Some(ns);
            }
            out(&format!(
                "| {} | {side} | {} | {} | {} | {} | {:.1} | {:.1} | {:.2} | {:.1} | {} |",
                fmt_int(space.len() as u64),
                m.contender.name(),
                fmt_ms(m.median),
                fmt_ms(m.cpu),
                fmt_int(m.expansions()),
                ns_wall,
                ns,
                m.list_accesses() as f64 / e,
                m.peak_delta as f64 * 1024.0 / space.len() as f64,
                reference[i].map_or("–".into(), |r| format!("{:.2}×", ns / r)),
            ));
        }
    }
    out(&format!(
        "\nSearch state per cell (Scratch::bytes_per_node): L* {} B, A* {} B.",
        Scratch::bytes_per_node(&Algorithm::LStar(LStar::default())),
        Scratch::bytes_per_node(&Algorithm::AStar(AStar::default()))
    ));
}
