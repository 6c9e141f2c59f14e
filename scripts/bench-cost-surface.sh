#!/usr/bin/env bash
# Accumulated cost of a whole flat N x N DEM (isotropic: every move costs its length, 8
# neighbours) from one source, with lstar cost, GRASS r.cost (-k off: 8 neighbours; constant
# cost map of 1) and scikit-image MCP_Geometric.find_costs; then 100 sources, and --to 100
# targets against 100 single-pair `lstar plan`s. Checks that the costs agree (max relative
# difference) and prints medians of 3 runs: wall-clock seconds and, because the machine may be
# shared, CPU seconds (user + system, children included). Installs nothing system-wide; skips
# what is missing.
#
#   scripts/bench-cost-surface.sh [N]        (default N = 2048; work files in target/bench-cost;
#                                            LSTAR=path picks another lstar binary;
#                                            PLAN_RUNS=1 times the 100 plans once, not 3 times)
set -euo pipefail
N=${1:-2048}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
WORK=$ROOT/target/bench-cost
LSTAR=${LSTAR:-$ROOT/target/release/lstar}
mkdir -p "$WORK"
cd "$WORK"

median() { sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
# "WALL s wall, CPU s CPU" of a command: medians of RUNS (default 3) runs each.
time3() {
  local runs=${RUNS:-3} log
  log=$(mktemp)
  for _ in $(seq "$runs"); do
    /usr/bin/time -a -o "$log" -f "%e %U %S" "$@" >/dev/null 2>&1
  done
  echo "$(awk '{print $1}' "$log" | median) s wall, $(awk '{print $2 + $3}' "$log" | median) s CPU"
  rm -f "$log"
}

[ -x "$LSTAR" ] || cargo build --release -p lstar-cli --bin lstar --manifest-path "$ROOT/Cargo.toml"
command -v gdal_create >/dev/null || { echo "SKIP: gdal_create (gdal-bin) is needed for the DEM"; exit 0; }

# A flat DEM in UTM 11N, 1 m cells: the slope rule never binds and every move costs its length.
DEM=flat$N.tif
[ -f "$DEM" ] || gdal_create -q -of GTiff -ot Float32 -outsize "$N" "$N" -bands 1 -burn 100 \
  -a_srs EPSG:32611 -a_ullr 500000 $((4000000 + N)) $((500000 + N)) 4000000 "$DEM"
SRC_C=$((N / 3)); SRC_R=$((N / 2))
CELLS=$((N * N))

echo "== one source, $N x $N ($CELLS cells)"
LS=$(time3 "$LSTAR" cost "$DEM" --from $SRC_C,$SRC_R --out lstar.tif --quiet --json)
"$LSTAR" cost "$DEM" --from $SRC_C,$SRC_R --out lstar.tif --quiet --json > lstar.json
echo "lstar cost: ${LS} (medians of 3); one run's phases: $(python3 -c "import json;d=json.load(open('lstar.json'));print('read %.3f s, terrain %.3f s, search %.3f s = %.1f M cells/s, write %.3f s' % (d['read_ms']/1e3, d['terrain_ms']/1e3, d['search_ms']/1e3, d['cells_per_second']/1e6, d['write_ms']/1e3))")"

L1=$(RAYON_NUM_THREADS=1 time3 "$LSTAR" cost "$DEM" --from $SRC_C,$SRC_R --out lstar.tif --quiet --json)
echo "lstar cost on one thread (RAYON_NUM_THREADS=1: the writer compresses on one core): ${L1}"
L32=$(time3 "$LSTAR" cost "$DEM" --from $SRC_C,$SRC_R --out lstar32.tif --cost-type f32 --quiet --json)
echo "lstar cost --cost-type f32: ${L32}"

if command -v grass >/dev/null; then
  # r.cost: start at the source's map coordinates; a constant cost map of 1 (cost per metre).
  X=$(echo "500000 + $SRC_C + 0.5" | bc -l); Y=$(echo "4000000 + $N - $SRC_R - 0.5" | bc -l)
  cat > rcost.sh <<EOF
r.in.gdal -o input=$WORK/$DEM output=dem --overwrite --quiet
g.region raster=dem
r.mapcalc "one = 1" --overwrite --quiet
r.cost input=one output=acc start_coordinates=$X,$Y --overwrite --quiet
r.out.gdal input=acc output=$WORK/grass.tif format=GTiff type=Float64 --overwrite --quiet
EOF
  rm -rf /tmp/bench-cost-loc
  grass -c EPSG:32611 /tmp/bench-cost-loc --exec bash rcost.sh >/dev/null 2>&1
  cat > rcost_only.sh <<EOF
r.cost input=one output=acc start_coordinates=$X,$Y --overwrite --quiet
EOF
  GR=$(time3 grass /tmp/bench-cost-loc/PERMANENT --exec bash rcost_only.sh)
  echo "GRASS r.cost: ${GR} (medians of 3, including GRASS session start)"
  echo "g.region -p" > rsession.sh
  GS=$(time3 grass /tmp/bench-cost-loc/PERMANENT --exec bash rsession.sh)
  echo "GRASS session start alone (g.region -p): ${GS}"
else
  echo "SKIP: GRASS (grass) not installed"
fi

PY=$ROOT/target/python-env/bin/python
[ -x "$PY" ] || PY=$ROOT/target/bench-venv/bin/python
if [ -x "$PY" ] && "$PY" -c "import skimage, rasterio" 2>/dev/null; then
  cat > mcp.py <<EOF
import sys, time, numpy as np, rasterio
from skimage.graph import MCP_Geometric
n = $N
costs = np.ones((n, n))
times, cpu = [], []
for _ in range(3):
    t, c = time.perf_counter(), time.process_time()
    acc, _ = MCP_Geometric(costs, fully_connected=True).find_costs([($SRC_R, $SRC_C)])
    times.append(time.perf_counter() - t)
    cpu.append(time.process_time() - c)
print("scikit-image MCP_Geometric.find_costs: %.3f s wall, %.3f s CPU (medians of 3), %.1f M cells/s on the CPU"
      % (sorted(times)[1], sorted(cpu)[1], n * n / sorted(cpu)[1] / 1e6))
ours = rasterio.open("lstar.tif").read(1)
print("max relative difference lstar vs scikit-image: %.3g"
      % np.max(np.abs(ours - acc) / np.maximum(acc, 1e-12)))
try:
    grass = rasterio.open("grass.tif").read(1)
    print("max relative difference lstar vs GRASS r.cost: %.3g"
          % np.max(np.abs(ours - grass) / np.maximum(grass, 1e-12)))
except rasterio.errors.RasterioIOError:
    pass
EOF
  "$PY" mcp.py
else
  echo "SKIP: scikit-image/rasterio (python -m venv target/bench-venv && target/bench-venv/bin/pip install scikit-image rasterio)"
fi

echo "== 100 sources"
SOURCES=()
for k in $(seq 0 99); do SOURCES+=(--from "$(( (k * 7919) % N )),$(( (k * 104729) % N ))"); done
L100=$(time3 "$LSTAR" cost "$DEM" "${SOURCES[@]}" --out lstar100.tif --quiet --json)
echo "lstar cost, 100 sources: ${L100} (medians of 3)"

echo "== --to 100 targets against 100 single-pair plans"
TARGETS=()
for k in $(seq 0 99); do TARGETS+=(--to "$(( (k * 6007 + 11) % N )),$(( (k * 3001 + 17) % N ))"); done
LT=$(time3 "$LSTAR" cost "$DEM" --from $SRC_C,$SRC_R "${TARGETS[@]}" --out lstar_to.tif --quiet --json)
echo "lstar cost --to x100: ${LT} (medians of 3)"
plans() {
  for k in $(seq 0 99); do
    "$LSTAR" plan "$DEM" --from $SRC_C,$SRC_R --to "$(( (k * 6007 + 11) % N )),$(( (k * 3001 + 17) % N ))" --quiet --json
  done
}
export -f plans
export LSTAR DEM SRC_C SRC_R N
LP=$(RUNS=${PLAN_RUNS:-3} time3 bash -c plans)
echo "100 x lstar plan: ${LP} (medians of ${PLAN_RUNS:-3})"
