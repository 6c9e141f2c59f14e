//! W2 Moving AI

#[allow(clippy::wildcard_imports)]
use super::*;

/// Digits after the decimal point of the last field of each problem line.
pub(super) fn printed_decimals(path: &Path) -> Vec<usize> {
    let text = std::fs::read_to_string(path).expect("scenario text");
    text.lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with("version"))
        .map(|l| {
            let last = l.split_whitespace().last().unwrap_or("");
            last.split_once('.').map_or(0, |(_, d)| d.len())
        })
        .collect()
}

#[derive(Default)]
pub(super) struct W2Stats {
    times_us: Vec<f64>,
    mismatches: usize,
    examples: Vec<String>,
}

pub(super) fn w2(opts: &Opts) {
    header("W2 Moving AI", &command(opts, "w2"));
    out("Octile moves (1, √2), no corner cutting, distance cost. Tolerance per problem: half a unit \
         of the printed decimals of the optimum + 1e-4. A zero optimum with start ≠ goal marks an \
         unreachable problem: no path expected. Each query timed alone (scratch reused for ours; \
         pathfinding allocates per call), maps loaded and spaces built outside the timing.\n");
    out("| set | maps | problems | contender | mean µs | median µs | total s | mismatches | unreachable |");
    out("|---|---:|---:|---|---:|---:|---:|---:|---:|");
    let root = opts.data.join("movingai");
    let contenders = [Contender::lstar(), Contender::astar(), Contender::PfAstar];
    let mut total_mismatches = 0;
    let mut ratio_lines = String::new();
    for set in ["dao", "random"] {
        let scen_dir = root.join("scenarios").join(set);
        let Some(scens) = scen_files(&scen_dir, opts.quick) else {
            out(&format!("> skipped {}: not found", scen_dir.display()));
            continue;
        };
        let mut stats: Vec<W2Stats> = contenders.iter().map(|_| W2Stats::default()).collect();
        let (mut problems, mut unreachable) = (0usize, 0usize);
        let maps_dir = root.join("maps");
        for scen_path in &scens {
            let (p, u) = run_scen(scen_path, &maps_dir, opts.quick, &contenders, &mut stats);
            problems += p;
            unreachable += u;
        }
        for (c, st) in contenders.iter().zip(&mut stats) {
            let total: f64 = st.times_us.iter().sum();
            let mean = total / st.times_us.len().max(1) as f64;
            let med = median(&mut st.times_us);
            out(&format!(
                "| {set} | {} | {} | {} | {:.1} | {:.1} | {:.2} | {} | {} |",
                scens.len(),
                fmt_int(problems as u64),
                c.name(),
                mean,
                med,
                total / 1e6,
                st.mismatches,
                unreachable
            ));
            total_mismatches += st.mismatches;
            for ex in &st.examples {
                out(&format!("> mismatch: {ex}"));
            }
        }
        ratio_line(&mut ratio_lines, set, &stats);
    }
    out(&format!("\n{ratio_lines}"));
    assert_eq!(total_mismatches, 0, "W2: mismatches against the optima");
}

/// The `.scen` files of a directory, sorted (the first three when quick); `None` if it is missing.
fn scen_files(dir: &Path, quick: bool) -> Option<Vec<PathBuf>> {
    let rd = std::fs::read_dir(dir).ok()?;
    let mut scens: Vec<PathBuf> = rd
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "scen"))
        .collect();
    scens.sort();
    if quick {
        scens.truncate(3);
    }
    Some(scens)
}

/// Runs every problem of one scenario file with every contender, adding to `stats`. Returns the
/// problems run and how many of them have no path.
fn run_scen(
    scen_path: &Path,
    maps_dir: &Path,
    quick: bool,
    contenders: &[Contender],
    stats: &mut [W2Stats],
) -> (usize, usize) {
    let scen = Scenario::read(scen_path).expect("scenario");
    let decimals = printed_decimals(scen_path);
    assert_eq!(
        decimals.len(),
        scen.entries.len(),
        "{}",
        scen_path.display()
    );
    let map_path = find_scen_map(scen_path, Some(maps_dir)).expect("map of scenario");
    let map = MovingAiMap::read(&map_path, ReadOptions::DEFAULT_MAX_CELLS).expect("map");
    let raster = map.to_raster().expect("raster");
    let space =
        TerrainSpace::new(&raster, Neighbourhood::Eight, CostModel::distance()).expect("space");
    let mut entries: Vec<_> = scen.entries.iter().zip(&decimals).collect();
    if quick {
        entries.truncate(200);
    }
    let mut unreachable = 0;
    for (ci, &c) in contenders.iter().enumerate() {
        let mut scratch = Scratch::new();
        let st = &mut stats[ci];
        for (e, &dec) in &entries {
            let start = space.node(e.start.0, e.start.1).expect("start inside");
            let goal = space.node(e.goal.0, e.goal.1).expect("goal inside");
            let t = Instant::now();
            let r = run_query(c, &space, (start, goal), &mut scratch);
            st.times_us.push(t.elapsed().as_secs_f64() * 1e6);
            let expect_none = e.optimal_length == 0.0 && start != goal;
            if ci == 0 && expect_none {
                unreachable += 1;
            }
            let tol = 0.5 * 10f64.powi(-(dec as i32)) + 1e-4;
            let ok = match r.cost {
                None => expect_none,
                Some(cost) => !expect_none && (cost - e.optimal_length).abs() <= tol,
            };
            if !ok {
                st.mismatches += 1;
                if st.examples.len() < 5 {
                    st.examples.push(format!(
                        "{} {}: {:?}→{:?} optimum {} got {:?}",
                        c.name(),
                        scen_path.file_name().unwrap_or_default().to_string_lossy(),
                        e.start,
                        e.goal,
                        e.optimal_length,
                        r.cost
                    ));
                }
            }
        }
    }
    (entries.len(), unreachable)
}

/// How much faster L* (stats 0) is than our A* (1) and pathfinding's (2), by mean and median
/// (the times are sorted).
fn ratio_line(lines: &mut String, set: &str, stats: &[W2Stats]) {
    let mean = |i: usize| stats[i].times_us.iter().sum::<f64>();
    let _ = writeln!(
        lines,
        "- {set}: by mean, L* is {:.2}× faster than our A*, {:.2}× than pathfinding::astar; \
         by median {:.2}× and {:.2}×",
        mean(1) / mean(0),
        mean(2) / mean(0),
        stats[1].times_us[stats[1].times_us.len() / 2]
            / stats[0].times_us[stats[0].times_us.len() / 2],
        stats[2].times_us[stats[2].times_us.len() / 2]
            / stats[0].times_us[stats[0].times_us.len() / 2],
    );
}
