#!/usr/bin/env bash
# GRASS GIS r.walk + r.path on lstar's generated 1024² DEM, next to lstar's L*. Not run by CI.
#
#   apt-get install -y grass-core            # Debian; GRASS 8.2 here
#   CARGO_TARGET_DIR=/work/target-bench cargo bench -p lstar-cli --bench contenders -- \
#       --export-npy /work/target-bench/peers
#   bash bench/peers/grass_rwalk.sh /work/target-bench/peers
#
# Model. r.walk with walk_coeff=1,K,0,0 and lambda=0 charges a move a·ΔS + b·ΔH_uphill
# (+ c, d on descents, here 0): ΔS + K·max(0, dh) between cell centres, with no slope cutoff and
# no friction. lstar's equivalent is CostModel::slope_rule().without_slope_limit() with
# up_weight K (query.json: walk_8_ignore_corners, walk_16_ignore_corners). r.walk has no corner
# rule (a diagonal may pass between two lakes), hence Corners::Ignore on our side; -k adds the
# knight's moves (16 neighbours). Lakes are NaN (nodata) in the DEM: null cells are not entered.
set -euo pipefail
dir=$(cd "${1:-/work/target-bench/peers}" && pwd)
json="$dir/query.json"
eval "$(python3 - "$json" <<'PY'
import json, sys
q = json.load(open(sys.argv[1]))
c = q["cell_size"]; h = q["height"]
(sc, sr), (gc, gr) = q["start"], q["goal"]
print(f'ASC={q["asc"]} CELL={c!r} K={q["up_weight_k"]!r}')
print(f'SX={(sc + 0.5) * c!r} SY={(h - sr - 0.5) * c!r} GX={(gc + 0.5) * c!r} GY={(h - gr - 0.5) * c!r}')
print(f'OURS8={q["walk_8_ignore_corners"]["cost"]!r} OURS16={q["walk_16_ignore_corners"]["cost"]!r}')
print(f'MS8={q["walk_8_ignore_corners"]["lstar_ms"]!r} MS16={q["walk_16_ignore_corners"]["lstar_ms"]!r}')
print(f'AMS8={q["walk_8_ignore_corners"]["astar_ms"]!r} AMS16={q["walk_16_ignore_corners"]["astar_ms"]!r}')
print(f'STEPS8={q["walk_8_ignore_corners"]["steps"]} STEPS16={q["walk_16_ignore_corners"]["steps"]}')
PY
)"
db=$(mktemp -d)
trap 'rm -rf "$db"' EXIT
grass -e -c XY "$db/loc" >/dev/null 2>&1
export ASC CELL K SX SY GX GY OURS8 OURS16 MS8 MS16 AMS8 AMS16 STEPS8 STEPS16
cat > "$db/inner.sh" <<'INNER'
set -euo pipefail
r.in.gdal -o --quiet input="$ASC" output=dem
g.region raster=dem
r.mapcalc --quiet "friction = 0"
echo "GRASS $(g.version | head -1); region: $(g.region -g | tr '\n' ' ')"
echo
echo "| planner | neighbours | time ms | cost | path cells | Δ vs L* |"
echo "|---|---:|---:|---:|---:|---:|"
for mode in 8 16; do
  flag=""; ours=$OURS8; ms=$MS8; ams=$AMS8; steps=$STEPS8
  if [ "$mode" = 16 ]; then flag="-k"; ours=$OURS16; ms=$MS16; ams=$AMS16; steps=$STEPS16; fi
  t0=$(date +%s.%N)
  r.walk $flag --quiet --overwrite elevation=dem friction=friction output=cost outdir=dirs \
    start_coordinates="$SX,$SY" stop_coordinates="$GX,$GY" walk_coeff="1,$K,0,0" lambda=0 memory=2000
  t1=$(date +%s.%N)
  r.path --quiet --overwrite input=dirs format=auto start_coordinates="$GX,$GY" raster_path=path
  t2=$(date +%s.%N)
  cost=$(r.what --quiet map=cost coordinates="$GX,$GY" -f separator=pipe | cut -d'|' -f4)
  cells=$(r.univar -g map=path | sed -n 's/^n=//p')
  python3 - "$mode" "$t0" "$t1" "$t2" "$cost" "$cells" "$ours" "$ms" "$ams" "$steps" <<'PY'
import sys
mode, t0, t1, t2, cost, cells, ours, ms, ams, steps = sys.argv[1:]
t0, t1, t2, cost, ours, ms, ams = map(float, (t0, t1, t2, cost, ours, ms, ams))
print(f"| lstar L* (walk model, Corners::Ignore) | {mode} | {ms:.1f} | {ours:.4f} | {int(steps) + 1} | – |")
print(f"| lstar A* (same space) | {mode} | {ams:.1f} | {ours:.4f} | {int(steps) + 1} | 0 |")
print(f"| GRASS r.walk{' -k' if mode == '16' else ''} (+ r.path {1e3 * (t2 - t1):.0f} ms) | {mode} | "
      f"{1e3 * (t1 - t0):.0f} | {cost:.4f} | {cells} | {cost - ours:+.3e} ({(cost - ours) / ours:+.1e} rel.) |")
PY
done
INNER
grass "$db/loc/PERMANENT" --exec bash "$db/inner.sh"
