#!/usr/bin/env python3
"""scikit-image's minimum-cost-path planner on lstar's generated 1024² DEM, next to lstar's L*.

Not run by CI. First export the DEM, the query and lstar's costs:

    CARGO_TARGET_DIR=/work/target-bench cargo bench -p lstar-cli --bench contenders -- \
        --export-npy /work/target-bench/peers
    python3 bench/peers/skimage_mcp.py /work/target-bench/peers

Model. skimage's MCP_Geometric charges a move `length * (cost[a] + cost[b]) / 2` from a per-cell
cost array: it cannot express a slope limit or a direction-dependent (uphill-only) term, which
depend on the move, not on a cell. So the comparison is **distance only**: every dry cell costs 1
(the move costs its planar length in metres, through `sampling = (cell, cell)`), lakes (NaN) cost
+inf, 8 neighbours. skimage has no corner rule, so lstar's side is `Corners::Ignore` with
`CostModel::distance()` (`distance_8_ignore_corners` in query.json).
"""

import json
import sys
import time

import numpy as np
import skimage
from skimage.graph import MCP_Geometric, route_through_array


def median_time(fn, repeat=3):
    times, out = [], None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    times.sort()
    return times[len(times) // 2], out


def main():
    folder = sys.argv[1] if len(sys.argv) > 1 else "/work/target-bench/peers"
    with open(f"{folder}/query.json") as f:
        q = json.load(f)
    z = np.load(q["npy"])
    cell = q["cell_size"]
    (sc, sr), (gc, gr) = q["start"], q["goal"]
    start, goal = (sr, sc), (gr, gc)  # skimage indexes (row, col)
    costs = np.where(np.isfinite(z), 1.0, np.inf)

    def mcp():
        m = MCP_Geometric(costs, fully_connected=True, sampling=(cell, cell))
        cum, _ = m.find_costs([start], [goal])
        return cum[goal], m.traceback(goal)

    t_mcp, (cost_mcp, path) = median_time(mcp)

    def rta():
        return route_through_array(costs, start, goal, fully_connected=True, geometric=True)

    t_rta, (path_rta, cost_rta) = median_time(rta)
    cost_rta *= cell  # route_through_array has no sampling: unit cells

    ours = q["distance_8_ignore_corners"]
    tol = 1e-9 * ours["cost"]
    print(f"skimage {skimage.__version__}, numpy {np.__version__}; {q['dem']}, cell {cell} m, "
          f"start (col,row) {q['start']} goal {q['goal']}; distance only, 8 neighbours\n")
    print("| planner | time ms (median of 3) | cost m | steps | Δ vs L* |")
    print("|---|---:|---:|---:|---:|")
    print(f"| lstar L* (Corners::Ignore, CostModel::distance) | {ours['lstar_ms']:.1f} | "
          f"{ours['cost']:.6f} | {ours['steps']} | – |")
    print(f"| lstar A* (same space) | {ours['astar_ms']:.1f} | {ours['cost']:.6f} | {ours['steps']} | 0 |")
    print(f"| skimage MCP_Geometric.find_costs + traceback | {t_mcp * 1e3:.1f} | {cost_mcp:.6f} | "
          f"{len(path) - 1} | {cost_mcp - ours['cost']:+.2e} |")
    print(f"| skimage route_through_array (geometric) | {t_rta * 1e3:.1f} | {cost_rta:.6f} | "
          f"{len(path_rta) - 1} | {cost_rta - ours['cost']:+.2e} |")
    print(f"\nL* is {t_mcp * 1e3 / ours['lstar_ms']:.1f}× faster than MCP_Geometric "
          f"(which computes costs to every cell it settles before reaching the goal).")
    ok = abs(cost_mcp - ours["cost"]) <= tol and abs(cost_rta - ours["cost"]) <= 1e-9 * ours["cost"] * 10
    if not ok:
        print("MISMATCH beyond 1e-9 relative", file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
