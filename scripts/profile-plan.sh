#!/bin/sh
# Instructions of one terrain plan, split into preparation (per cell) and search (per expansion):
# the plan_profile example under callgrind. Arguments as the example's: [SIDE] [COST] [ALGORITHM].
# Needs valgrind. Prints the two inclusive counts and the ratios; CG_OUT=FILE keeps the profile
# for callgrind_annotate.
set -eu
cd "$(dirname "$0")/.."
cargo build -q --release -p lstar-cli --example plan_profile
bin=${CARGO_TARGET_DIR:-target}/release/examples/plan_profile
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
valgrind --tool=callgrind --callgrind-out-file="${CG_OUT:-$out/cg}" "$bin" "$@" >"$out/stdout" 2>"$out/stderr" \
    || { cat "$out/stderr"; exit 1; }
cat "$out/stdout"
callgrind_annotate --inclusive=yes "${CG_OUT:-$out/cg}" >"$out/annotated"
ir() { grep -E "plan_profile::$1[^:]*( |$)" "$out/annotated" | grep -v ' \* ' | head -1 | awk '{gsub(",", "", $1); print $1}'; }
prep=$(ir profile_prepare)
search=$(ir profile_search)
generic=$(ir profile_generic)
total=$(grep 'PROGRAM TOTALS' "$out/annotated" | awk '{gsub(",", "", $1); print $1}')
cells=$(sed -n 's/^cells \([0-9]*\) .*/\1/p' "$out/stdout")
exp=$(sed -n 's/.* expansions \([0-9]*\) .*/\1/p' "$out/stdout")
awk -v p="$prep" -v s="$search" -v g="$generic" -v t="$total" -v c="$cells" -v e="$exp" 'BEGIN {
    printf "Ir: prepare %d (%.1f per cell), search %d (%.1f per expansion), generic engine %d (%.1f per expansion), program %d\n", p, p / c, s, s / e, g, g / e, t
}'
