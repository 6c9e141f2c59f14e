#!/usr/bin/env bash
# GRASS GIS r.walk parity: lstar's `rwalk` cost function against r.walk's accumulated cost on the
# LiDAR DEM of LSTAR_DATA, 8 and 16 neighbours, within 1e-6 relative.
#
# Installs GRASS (Debian package grass-core) when `grass` is missing and apt-get can be used,
# then runs the Rust test that drives GRASS (crates/lstar-terrain/tests/grass_rwalk.rs).
# Without GRASS or LSTAR_DATA: skips with a message, or fails when CI=true.
#
# Usage: LSTAR_DATA=/path/to/data scripts/grass-rwalk-parity.sh
set -euo pipefail
cd "$(dirname "$0")/.."

fail_or_skip() {
    if [[ "${CI:-}" == "true" ]]; then
        echo "error: $1" >&2
        exit 1
    fi
    echo "skipped: $1"
    exit 0
}

[[ -n "${LSTAR_DATA:-}" ]] || fail_or_skip "LSTAR_DATA is not set"
[[ -f "$LSTAR_DATA/dem/lidar_dem_1m.tif" ]] || fail_or_skip "$LSTAR_DATA/dem/lidar_dem_1m.tif is missing"

if ! command -v grass >/dev/null 2>&1; then
    if command -v apt-get >/dev/null 2>&1 && [[ "$(id -u)" == "0" ]]; then
        echo "installing GRASS GIS (grass-core)..."
        apt-get update -qq && DEBIAN_FRONTEND=noninteractive \
            apt-get install -y -qq --no-install-recommends grass-core >/dev/null \
            || fail_or_skip "could not install grass-core"
    else
        fail_or_skip "GRASS GIS is not installed and apt-get (as root) is not available"
    fi
fi
echo "GRASS GIS: $(command -v grass)"

cargo test -p lstar-terrain --test grass_rwalk -- --nocapture
