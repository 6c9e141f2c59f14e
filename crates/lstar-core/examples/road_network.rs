//! A general graph: a small road network with junction coordinates, searched by L*, A* and
//! Dijkstra through the adjacency-list adapter, and an implicit graph through closures.
//!
//! Run with `cargo run -p lstar-core --example road_network`.

use lstar_core::{AStar, CsrGraph, Dijkstra, FnSpace, LStar, NodeId};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // Junctions (x, y) in km, and two-way roads whose length is at least the straight line.
    let junctions = [
        ("depot", 0.0, 0.0),
        ("mill", 2.0, 0.5),
        ("ford", 1.0, 2.0),
        ("pass", 3.0, 2.5),
        ("quarry", 4.5, 1.0),
        ("camp", 5.0, 3.0),
    ];
    let roads = [
        (0, 1, 2.3),
        (0, 2, 2.5),
        (1, 3, 2.2),
        (2, 3, 2.1),
        (1, 4, 2.6),
        (3, 5, 2.1),
        (4, 5, 2.1),
    ];
    let mut edges = Vec::new();
    for &(a, b, km) in &roads {
        edges.push((a, b, km));
        edges.push((b, a, km));
    }
    let xy: Vec<(f64, f64)> = junctions.iter().map(|&(_, x, y)| (x, y)).collect();
    // Straight-line distance never exceeds a road's length, so it is admissible and consistent.
    let graph = CsrGraph::from_edges(junctions.len(), &edges)?.with_heuristic(
        move |a: NodeId, b: NodeId| {
            let (p, q) = (xy[a as usize], xy[b as usize]);
            (p.0 - q.0).hypot(p.1 - q.1)
        },
    );

    let (depot, camp) = (0, 5);
    let lstar = LStar::default().search(&graph, depot, camp)?;
    let path = lstar.path().ok_or("camp is unreachable")?;
    let names: Vec<&str> = path
        .nodes
        .iter()
        .map(|&n| junctions[n as usize].0)
        .collect();
    println!(
        "L*: {} ({:.1} km, {} list accesses)",
        names.join(" -> "),
        path.cost,
        lstar.stats.list_accesses()
    );
    let astar = AStar::default().search(&graph, depot, camp)?;
    let dijkstra = Dijkstra.search(&graph, depot, camp)?;
    assert_eq!(astar.cost(), Some(path.cost));
    assert_eq!(dijkstra.cost(), Some(path.cost));
    println!("A* and Dijkstra agree: {:.1} km", path.cost);

    // An implicit graph: a ring of 1,000 stops where each links to the next (1 km) and to the
    // one ten ahead (9 km, an express road). Nothing is stored; edges come from the closure.
    let n = 1000u32;
    let ring = FnSpace::new(
        n as usize,
        move |node, visit: &mut dyn FnMut(NodeId, f64)| {
            visit((node + 1) % n, 1.0);
            visit((node + 10) % n, 9.0);
        },
        |_, _| 0.0,
        1.0,
    );
    let express = LStar::default().search(&ring, 0, 125)?;
    println!("ring: 0 -> 125 costs {:?} km", express.cost());
    assert_eq!(express.cost(), Some(12.0 * 9.0 + 5.0));
    Ok(())
}
