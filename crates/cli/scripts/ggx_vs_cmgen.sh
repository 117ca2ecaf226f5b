#!/usr/bin/env bash
# GGX specular prefilter, shadeloom `bake-ibl --lobe ggx` against Filament's cmgen, in one run:
# the same input, base size, level count and sample count; RUNS alternating runs of each
# (wall, user and system time from /usr/bin/time, median printed), then the accuracy of both
# outputs mip by mip against the brute-force f64 GGX reference at cmgen's roughness per mip
# (examples/ggx_vs_cmgen.rs in shadeloom-techniques). Run from the repository root:
#   crates/cli/scripts/ggx_vs_cmgen.sh [ENV.hdr] [RUNS] [SIZE] [SAMPLES]
# cmgen: /usr/bin/cmgen (Debian libfilament-tools). With --size=S cmgen writes the levels
# S .. 16, so LEVELS = log2(S) - 3.
set -euo pipefail
ENV=${1:-assets/hdri/courtyard.hdr}
RUNS=${2:-5}
SIZE=${3:-128}
SAMPLES=${4:-512}
LEVELS=$(( $(awk -v s="$SIZE" 'BEGIN { print int(log(s) / log(2) + 0.5) }') - 3 ))
CMGEN=${CMGEN:-cmgen}
cargo build --release -q -p shadeloom-cli
cargo build --release -q -p shadeloom-techniques --example ggx_vs_cmgen
BIN=target/release/shadeloom
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
STEM=$(basename "$ENV" .hdr)
# shadeloom at equal samples, and at a quarter of them (its error is still below cmgen's).
QUARTER=$(( SAMPLES / 4 ))
ours() {
  /usr/bin/time -f "$1 %e %U %S" -a -o "$OUT/times" \
    "$BIN" bake-ibl "$ENV" -o "$OUT/$1" --lobe ggx --mapping filament --levels "$LEVELS" \
    --specular-size "$SIZE" --samples "$2" --no-irradiance --dfg-size 0 2>/dev/null
}
for i in $(seq "$RUNS"); do
  rm -rf "$OUT/cmgen" "$OUT/shadeloom" "$OUT/shadeloom-$QUARTER"
  /usr/bin/time -f "cmgen %e %U %S" -a -o "$OUT/times" \
    "$CMGEN" -q --size="$SIZE" --ibl-samples="$SAMPLES" --ibl-ld="$OUT/cmgen" -f hdr "$ENV"
  ours shadeloom "$SAMPLES"
  ours "shadeloom-$QUARTER" "$QUARTER"
done
echo "## GGX prefilter: $ENV, base $SIZE, $LEVELS levels, $SAMPLES samples, $RUNS runs each (alternating), $(nproc) cores"
echo
echo "| tool (samples) | wall (median) | CPU user+sys (median) |"
echo "|---|---|---|"
for tool in cmgen shadeloom "shadeloom-$QUARTER"; do
  grep "^$tool " "$OUT/times" | awk '{ print $2, $3 + $4 }' | sort -n > "$OUT/$tool.wall"
  wall=$(awk '{ a[NR] = $1 } END { print a[int((NR + 1) / 2)] }' "$OUT/$tool.wall")
  cpu=$(awk '{ print $2 }' "$OUT/$tool.wall" | sort -n | awk '{ a[NR] = $1 } END { print a[int((NR + 1) / 2)] }')
  echo "| $tool | ${wall} s | ${cpu} s |"
done
echo
echo "Error against the brute-force GGX reference (relative luminance error at 384 probe directions):"
echo
target/release/examples/ggx_vs_cmgen "$ENV" "$LEVELS" "cmgen=$OUT/cmgen/$STEM" \
  "shadeloom=$OUT/shadeloom" "shadeloom-$QUARTER=$OUT/shadeloom-$QUARTER"
