#!/usr/bin/env bash
# shadeloom's IBL bakes against Filament's cmgen, in one run: the same input, sizes, level
# count and sample count; RUNS alternating runs of each (wall, user and system time from
# /usr/bin/time, median printed), then the accuracy of both outputs against brute-force f64
# references of this project (examples/ggx_vs_cmgen.rs in shadeloom-techniques):
# - the GGX specular chain (`bake-ibl --lobe ggx`, and at a quarter of the samples) against
#   cmgen --ibl-ld, mip by mip at cmgen's roughness per mip;
# - the Phong chain (`bake-ibl`, the lecture's lobe) timed at the same sizes, levels and
#   samples (its lobe is not GGX's, so only its time is set beside cmgen's);
# - the irradiance cube (IRR_SIZE a side) against cmgen --ibl-irradiance (SAMPLES samples);
# - SH9 irradiance (`bake-sh`) against cmgen --sh=3 --sh-irradiance, with its default window
#   and with -w no.
# Run from the repository root:
#   crates/cli/scripts/ggx_vs_cmgen.sh [ENV.hdr] [RUNS] [SIZE] [SAMPLES] [IRR_SIZE]
# cmgen: /usr/bin/cmgen (Debian libfilament-tools). With --size=S cmgen writes the levels
# S .. 16, so LEVELS = log2(S) - 3.
set -euo pipefail
ENV=${1:-assets/hdri/courtyard.hdr}
RUNS=${2:-5}
SIZE=${3:-128}
SAMPLES=${4:-512}
IRR_SIZE=${5:-32}
LEVELS=$(( $(awk -v s="$SIZE" 'BEGIN { print int(log(s) / log(2) + 0.5) }') - 3 ))
CMGEN=${CMGEN:-cmgen}
# --workspace: the same feature set as the workspace's tests, so nothing builds twice.
cargo build --release -q --workspace --bin shadeloom --example ggx_vs_cmgen
BIN=target/release/shadeloom
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
STEM=$(basename "$ENV" .hdr)
# shadeloom at equal samples, and at a quarter of them (its error is still below cmgen's).
QUARTER=$(( SAMPLES / 4 ))
GGX=(--lobe ggx --mapping filament --levels "$LEVELS" --specular-size "$SIZE" --no-irradiance
  --dfg-size 0)
timed() {
  local name=$1
  shift
  /usr/bin/time -f "$name %e %U %S" -a -o "$OUT/times" "$@" >/dev/null 2>&1
}
for i in $(seq "$RUNS"); do
  rm -rf "$OUT/cmgen" "$OUT/shadeloom" "$OUT/shadeloom-$QUARTER" "$OUT/phong" "$OUT/cmgen-irr" \
    "$OUT/irr"
  timed cmgen-ggx "$CMGEN" -q --size="$SIZE" --ibl-samples="$SAMPLES" --ibl-ld="$OUT/cmgen" -f hdr "$ENV"
  timed shadeloom-ggx "$BIN" bake-ibl "$ENV" -o "$OUT/shadeloom" "${GGX[@]}" --samples "$SAMPLES"
  timed "shadeloom-ggx-$QUARTER" "$BIN" bake-ibl "$ENV" -o "$OUT/shadeloom-$QUARTER" "${GGX[@]}" \
    --samples "$QUARTER"
  # The Phong chain at the same sizes; its irradiance cube at 1 texel (a few ms).
  timed shadeloom-phong "$BIN" bake-ibl "$ENV" -o "$OUT/phong" --levels "$LEVELS" \
    --specular-size "$SIZE" --samples "$SAMPLES" --irradiance-size 1 --error-probes 0
  timed cmgen-irradiance "$CMGEN" -q --size="$IRR_SIZE" --ibl-samples="$SAMPLES" \
    --ibl-irradiance="$OUT/cmgen-irr" -f hdr "$ENV"
  # The irradiance cube alone: one mirror level, no table.
  timed shadeloom-irradiance "$BIN" bake-ibl "$ENV" -o "$OUT/irr" --lobe ggx --levels 1 \
    --specular-size "$IRR_SIZE" --irradiance-size "$IRR_SIZE" --dfg-size 0
  timed cmgen-sh "$CMGEN" -q --sh=3 --sh-irradiance --sh-output="$OUT/cmgen-sh.txt" "$ENV"
  timed cmgen-sh-nowindow "$CMGEN" -q --sh=3 --sh-irradiance --sh-window=no \
    --sh-output="$OUT/cmgen-sh-no.txt" "$ENV"
  timed shadeloom-sh sh -c "\"$BIN\" bake-sh \"$ENV\" --json > \"$OUT/sh.json\""
done
echo "<!-- written by: crates/cli/scripts/ggx_vs_cmgen.sh $ENV $RUNS $SIZE $SAMPLES $IRR_SIZE -->"
echo "## IBL bakes against cmgen: $ENV, base $SIZE, $LEVELS levels, $SAMPLES samples, irradiance $IRR_SIZE, $RUNS runs each (alternating), $(nproc) cores"
echo
echo "| bake | wall (median) | CPU user+sys (median) |"
echo "|---|---|---|"
for tool in cmgen-ggx shadeloom-ggx "shadeloom-ggx-$QUARTER" shadeloom-phong cmgen-irradiance \
  shadeloom-irradiance cmgen-sh cmgen-sh-nowindow shadeloom-sh; do
  grep "^$tool " "$OUT/times" | awk '{ print $2, $3 + $4 }' | sort -n > "$OUT/$tool.wall"
  wall=$(awk '{ a[NR] = $1 } END { print a[int((NR + 1) / 2)] }' "$OUT/$tool.wall")
  cpu=$(awk '{ print $2 }' "$OUT/$tool.wall" | sort -n | awk '{ a[NR] = $1 } END { print a[int((NR + 1) / 2)] }')
  echo "| $tool | ${wall} s | ${cpu} s |"
done
echo
echo "Error against the brute-force references (relative luminance error at 384 probe directions):"
echo
target/release/examples/ggx_vs_cmgen "$ENV" "$LEVELS" "cmgen=$OUT/cmgen/$STEM" \
  "shadeloom=$OUT/shadeloom" "shadeloom-$QUARTER=$OUT/shadeloom-$QUARTER" \
  "irr:cmgen=$OUT/cmgen-irr/$STEM" "irr:shadeloom=$OUT/irr" \
  "sh:cmgen=$OUT/cmgen-sh.txt" "sh:cmgen-no-window=$OUT/cmgen-sh-no.txt" "sh:shadeloom=$OUT/sh.json"
