"""Routes across the Aletsch glacier DEM, plotted with matplotlib (notebook-style example).

Run:  LSTAR_DATA=/path/to/data python examples/python/route_and_surface.py [OUT.png]

Needs the `lstar` package (pip install ./crates/lstar-py), numpy and matplotlib. It reads
swisstopo's DHM25 200 m DEM (EPSG:2056), plans one route under the founding paper's slope limit
and a stricter one, fans out 24 routes from one village with plan_many, computes the
accumulated-cost surface from that village and the 5 % corridor of the main route, and draws it
all over a hillshade (cost contours in black, the corridor in orange) with the elevation profile
of the main route.
"""

# %% Setup: headless plotting, the DEM
import os
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt
import numpy as np

import lstar

data = Path(os.environ.get("LSTAR_DATA", "../shared/data"))
out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path("route_and_surface.png")
dem = lstar.read(data / "dem" / "aletsch_200m.tif")
print(dem)

# %% One route, two slope limits
start, goal = (40, 250), (320, 40)  # (col, row)
easy = lstar.plan(dem, start, goal)  # max_slope=0.85, the paper's limit
strict = lstar.plan(dem, start, goal, max_slope=0.35, uphill_weight=2.0)
for name, route in [("max_slope 0.85", easy), ("max_slope 0.35", strict)]:
    print(f"{name}: {route}, ascent {route.metrics['ascent']:.0f} m, "
          f"{route.stats['expansions']} expansions in {route.stats['search_ms']:.1f} ms")

# %% Many routes from one place, in parallel
angles = np.linspace(0, 2 * np.pi, 24, endpoint=False)
rows, cols = dem.shape
targets = [(int(180 + 150 * np.cos(a)), int(155 + 130 * np.sin(a))) for a in angles]
targets = [(min(max(c, 0), cols - 1), min(max(r, 0), rows - 1)) for c, r in targets]
free = [t for t in targets if not np.isnan(dem.array[t[1], t[0]])]
fan = lstar.plan_many(dem, [((180, 155), t) for t in free], max_slope=0.5)
print(f"fan: {sum(r.found for r in fan)} of {len(fan)} targets reachable")

# %% The accumulated cost from the same place (one search, every cell)
surface = lstar.cost_surface(dem, [(180, 155)], max_slope=0.5)
reachable = np.isfinite(surface.cost)
print(f"surface: {reachable.sum()} cells reachable, max cost {surface.cost[reachable].max():.0f}")

# %% The corridor of the main route: cells whose best route through them costs <= 5 % more
corridor = lstar.corridor(dem, start, goal)
near = corridor.within(5.0)
print(f"corridor: {near.sum()} cells within 5 % of the optimum {corridor.optimum:.0f}")

# %% Plot: hillshade, routes, cost surface, corridor, profile
z = np.nan_to_num(dem.array, nan=np.nanmin(dem.array))
gy, gx = np.gradient(z, dem.cell_size[1], dem.cell_size[0])
shade = 0.5 + 0.5 * (-gx - gy) / np.sqrt(1 + gx**2 + gy**2)
x0, dx, _, y0, _, dy = dem.transform
extent = (x0, x0 + cols * dx, y0 + rows * dy, y0)

fig, (ax, prof) = plt.subplots(1, 2, figsize=(13, 6), gridspec_kw={"width_ratios": [3, 2]})
ax.imshow(shade, cmap="gray", extent=extent)
ax.imshow(dem.array, cmap="terrain", alpha=0.45, extent=extent)
levels = np.linspace(0, np.nanpercentile(surface.cost[reachable], 95), 9)[1:]
ax.contour(np.where(reachable, surface.cost, np.nan), levels=levels, extent=extent,
           origin="upper", colors="black", linewidths=0.6, alpha=0.7)
ax.imshow(np.where(near, 1.0, np.nan), cmap="autumn", alpha=0.35, extent=extent)
for route in fan:
    if route.found:
        ax.plot(route.xy[:, 0], route.xy[:, 1], color="white", lw=0.8, alpha=0.8)
ax.plot(easy.xy[:, 0], easy.xy[:, 1], color="tab:red", lw=2, label="max slope 0.85")
if strict.found:
    ax.plot(strict.xy[:, 0], strict.xy[:, 1], color="tab:blue", lw=2, label="max slope 0.35, K_up 2")
ax.set_title(f"lstar routes, Aletsch DHM25 200 m (EPSG:{dem.crs})")
ax.set_xlabel("E (m)")
ax.set_ylabel("N (m)")
ax.legend(loc="lower right")

for route, color in [(easy, "tab:red"), (strict, "tab:blue")]:
    if route.found:
        heights = dem.array[route.cells[:, 1], route.cells[:, 0]]
        steps = np.r_[0, np.cumsum(np.hypot(*np.diff(route.xy, axis=0).T))]
        prof.plot(steps / 1000, heights, color=color)
prof.set_xlabel("distance along the route (km)")
prof.set_ylabel("elevation (m)")
prof.set_title("profile")
fig.tight_layout()
fig.savefig(out, dpi=110)
print(f"wrote {out}")
