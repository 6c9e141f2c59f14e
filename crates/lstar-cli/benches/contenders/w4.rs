//! W4 throughput

#[allow(clippy::wildcard_imports)]
use super::*;

pub(super) fn w4(opts: &Opts) {
    header("W4 throughput", &command(opts, "w4"));
    let (side, n) = if opts.quick {
        (256, 500)
    } else {
        (1024, 10_000)
    };
    // 10,000 long queries take minutes per pass: one run per mode unless --repeat is given.
    let repeat = if opts.repeat_set || opts.quick {
        opts.repeat
    } else {
        1
    };
    let raster = generated(side);
    let space =
        TerrainSpace::new(&raster, Neighbourhood::Eight, CostModel::slope_rule()).expect("space");
    let (_, reach) = corner_query(&space).expect("a component");
    let queries = random_pairs(&reach, n, QUERY_SEED ^ 0x44);
    drop(reach);
    out(&format!(
        "fractal {side}² (generated, seed {SEED:#x}), slope rule, {n} random pairs of the main \
         component. Sequential: one Scratch reused. rayon: `par_iter().map_init(Scratch::new, ..)` \
         in a pool of 1 or 2 threads. Median of {repeat} run(s) per mode (the sequential one is the \
         reference); every parallel result checked bit-for-bit against it.\n"
    ));
    out(
        "| contender | mode | threads | median s | queries/s | expansions | speed-up vs 1 thread |",
    );
    out("|---|---|---:|---:|---:|---:|---:|");
    // A* doubles the run time of the full run: L* only there.
    let contenders: &[Contender] = if opts.quick {
        &[Contender::lstar(), Contender::astar()]
    } else {
        &[Contender::lstar()]
    };
    for &c in contenders {
        let (seq, t_seq) = sequential(c, &space, &queries, repeat);
        let expansions: u64 = seq.iter().map(|r| r.expansions).sum();
        out(&format!(
            "| {} | sequential | 1 | {:.3} | {:.0} | {} | – |",
            c.name(),
            t_seq,
            n as f64 / t_seq,
            fmt_int(expansions)
        ));
        let mut t1 = None;
        for threads in [1usize, 2] {
            let t = parallel(c, &space, &queries, &seq, threads, repeat);
            let base = *t1.get_or_insert(t);
            out(&format!(
                "| {} | rayon | {threads} | {:.3} | {:.0} | {} | {:.2}× |",
                c.name(),
                t,
                n as f64 / t,
                fmt_int(expansions),
                base / t
            ));
        }
    }
}

/// The queries one after the other with one scratch: the results of the first run, and the
/// median seconds of `repeat` runs (each later run checked against the first).
fn sequential(
    c: Contender,
    space: &TerrainSpace<'_>,
    queries: &[(NodeId, NodeId)],
    repeat: usize,
) -> (Vec<QueryResult>, f64) {
    let mut scratch = Scratch::new();
    let t = Instant::now();
    let seq: Vec<QueryResult> = queries
        .iter()
        .map(|&q| run_query(c, space, q, &mut scratch))
        .collect();
    let mut times = vec![t.elapsed().as_secs_f64()];
    for _ in 1..repeat {
        let t = Instant::now();
        for (q, r) in queries.iter().zip(&seq) {
            assert_eq!(&run_query(c, space, *q, &mut scratch), r);
        }
        times.push(t.elapsed().as_secs_f64());
    }
    (seq, median(&mut times))
}

/// The median seconds of `repeat` runs of the queries on a rayon pool of `threads`, each run's
/// results checked bit-for-bit against the sequential ones.
fn parallel(
    c: Contender,
    space: &TerrainSpace<'_>,
    queries: &[(NodeId, NodeId)],
    seq: &[QueryResult],
    threads: usize,
    repeat: usize,
) -> f64 {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("pool");
    let mut times = Vec::new();
    for _ in 0..repeat {
        let t = Instant::now();
        let par: Vec<QueryResult> = pool.install(|| {
            queries
                .par_iter()
                .map_init(Scratch::new, |s, &q| run_query(c, space, q, s))
                .collect()
        });
        times.push(t.elapsed().as_secs_f64());
        assert_eq!(par, seq, "{} with {threads} threads differs", c.name());
    }
    median(&mut times)
}
