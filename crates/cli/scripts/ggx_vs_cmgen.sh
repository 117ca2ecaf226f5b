#!/usr/bin/env bash
# shadeloom's IBL bakes against Filament's cmgen, in one run: the same input, sizes, level
# count and sample count; RUNS alternating runs of each (wall, user and system time from
# /usr/bin/time, median printed), then the accuracy of both outputs against brute-force f64
# references of this project (examples/ggx_vs_cmgen.rs in shadeloom-techniques):
# - the GGX specular chain (`bake-ibl --lobe ggx`, and at a quarter of the samples) against
#   cmgen --ibl-ld, mip by mip at cmgen's roughness per mip;
# - the Phong chain (`bake-ibl`, the lecture's lobe; and at a quarter of the samples) at the
#   same sizes, levels and samples, against a brute-force Phong convolution of the source (its
#   lobe is not GGX's: its error is set beside cmgen's GGX error, each against its own lobe);
# - the irradiance cube (IRR_SIZE a side) against cmgen --ibl-irradiance (SAMPLES samples);
# - SH9 irradiance (`bake-sh`) against cmgen --sh=3 --sh-irradiance, with its default window
#   and with -w no (cmgen's coefficients are of E itself in its cube axes:
#   `ggx_error::cmgen_sh_irradiance`).
# The last column of the time table is each bake's wall time over cmgen's for the same output
# (the GGX chain's for both chains).
# Run from the repository root:
#   crates/cli/scripts/ggx_vs_cmgen.sh [ENV.hdr] [RUNS] [SIZE] [SAMPLES] [IRR_SIZE] [CHART.svg]
# CHART (default docs/ibl_vs_cmgen.svg): each bake's mean error against its median CPU time,
# log-log, cmgen's points red, shadeloom's blue (the markdown links it by its file name).
# cmgen: /usr/bin/cmgen (Debian libfilament-tools). With --size=S cmgen writes the levels
# S .. 16, so LEVELS = log2(S) - 3.
set -euo pipefail
ENV=${1:-assets/hdri/courtyard.hdr}
RUNS=${2:-5}
SIZE=${3:-128}
SAMPLES=${4:-512}
IRR_SIZE=${5:-32}
CHART=${6:-docs/ibl_vs_cmgen.svg}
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
  rm -rf "$OUT/cmgen" "$OUT/shadeloom" "$OUT/shadeloom-$QUARTER" "$OUT/phong" \
    "$OUT/phong-$QUARTER" "$OUT/cmgen-irr" "$OUT/irr"
  timed cmgen-ggx "$CMGEN" -q --size="$SIZE" --ibl-samples="$SAMPLES" --ibl-ld="$OUT/cmgen" -f hdr "$ENV"
  timed shadeloom-ggx "$BIN" bake-ibl "$ENV" -o "$OUT/shadeloom" "${GGX[@]}" --samples "$SAMPLES"
  timed "shadeloom-ggx-$QUARTER" "$BIN" bake-ibl "$ENV" -o "$OUT/shadeloom-$QUARTER" "${GGX[@]}" \
    --samples "$QUARTER"
  # The Phong chain at the same sizes; its irradiance cube at 1 texel (a few ms).
  timed shadeloom-phong "$BIN" bake-ibl "$ENV" -o "$OUT/phong" --levels "$LEVELS" \
    --specular-size "$SIZE" --samples "$SAMPLES" --irradiance-size 1 --error-probes 0
  timed "shadeloom-phong-$QUARTER" "$BIN" bake-ibl "$ENV" -o "$OUT/phong-$QUARTER" \
    --levels "$LEVELS" --specular-size "$SIZE" --samples "$QUARTER" --irradiance-size 1 \
    --error-probes 0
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
echo "| bake | wall (median) | CPU user+sys (median) | wall / cmgen's |"
echo "|---|---|---|---|"
median() { sort -n | awk '{ a[NR] = $1 } END { print a[int((NR + 1) / 2)] }'; }
for tool in cmgen-ggx shadeloom-ggx "shadeloom-ggx-$QUARTER" shadeloom-phong \
  "shadeloom-phong-$QUARTER" cmgen-irradiance shadeloom-irradiance cmgen-sh cmgen-sh-nowindow \
  shadeloom-sh; do
  grep "^$tool " "$OUT/times" | awk '{ print $2, $3 + $4 }' > "$OUT/$tool.wall"
  wall=$(awk '{ print $1 }' "$OUT/$tool.wall" | median)
  cpu=$(awk '{ print $2 }' "$OUT/$tool.wall" | median)
  case $tool in
    *irradiance) base=cmgen-irradiance ;;
    *-sh | *-sh-nowindow) base=cmgen-sh ;;
    *) base=cmgen-ggx ;;
  esac
  ref=$(grep "^$base " "$OUT/times" | awk '{ print $2 }' | median)
  echo "$tool $wall $cpu" >> "$OUT/medians"
  echo "| $tool | ${wall} s | ${cpu} s | $(awk -v a="$wall" -v b="$ref" 'BEGIN { printf "%.2f", a / b }') |"
done
echo
echo "Error against the brute-force references (relative luminance error at 384 probe directions):"
echo
target/release/examples/ggx_vs_cmgen "$ENV" "$LEVELS" "cmgen=$OUT/cmgen/$STEM" \
  "shadeloom=$OUT/shadeloom" "shadeloom-$QUARTER=$OUT/shadeloom-$QUARTER" \
  "phong:shadeloom-phong=$OUT/phong" "phong:shadeloom-phong-$QUARTER=$OUT/phong-$QUARTER" \
  "irr:cmgen=$OUT/cmgen-irr/$STEM" "irr:shadeloom=$OUT/irr" \
  "sh:cmgen=$OUT/cmgen-sh.txt" "sh:cmgen-no-window=$OUT/cmgen-sh-no.txt" \
  "sh:shadeloom=$OUT/sh.json" 2> "$OUT/summary" || { cat "$OUT/summary" >&2; exit 1; }
echo
echo "Chart: mean error (over the sampled mips for a chain) against median CPU time, log-log:"
echo
echo "![error against CPU time]($(basename "$CHART"))"
# The chart: times by bake, errors by the example's labels.
awk -v q="$QUARTER" '
  FNR == NR { cpu[$1] = $3; next }
  $1 == "summary" { err[$2] = $3 * 100 }
  END {
    n = split("cmgen-ggx:cmgen shadeloom-ggx:shadeloom shadeloom-ggx-" q ":shadeloom-" q \
      " shadeloom-phong:shadeloom-phong shadeloom-phong-" q ":shadeloom-phong-" q \
      " cmgen-irradiance:irr-cmgen shadeloom-irradiance:irr-shadeloom cmgen-sh:sh-cmgen" \
      " cmgen-sh-nowindow:sh-cmgen-no-window shadeloom-sh:sh-shadeloom", pairs, " ")
    W = 720; H = 480; L = 70; R = 20; T = 30; B = 50
    x0 = -2; x1 = 1; y0 = -2; y1 = 3
    printf "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" height=\"%d\" font-family=\"sans-serif\" font-size=\"12\">\n", W, H
    printf "<rect width=\"%d\" height=\"%d\" fill=\"white\"/>\n", W, H
    printf "<text x=\"%d\" y=\"18\" font-size=\"14\">IBL bakes: mean error vs CPU time (cmgen red, shadeloom blue)</text>\n", L
    for (e = x0; e <= x1; e++) {
      px = L + (e - x0) / (x1 - x0) * (W - L - R)
      printf "<line x1=\"%.1f\" y1=\"%d\" x2=\"%.1f\" y2=\"%d\" stroke=\"#ddd\"/>\n", px, T, px, H - B
      printf "<text x=\"%.1f\" y=\"%d\" text-anchor=\"middle\">%g s</text>\n", px, H - B + 16, 10 ^ e
    }
    for (e = y0; e <= y1; e++) {
      py = H - B - (e - y0) / (y1 - y0) * (H - T - B)
      printf "<line x1=\"%d\" y1=\"%.1f\" x2=\"%d\" y2=\"%.1f\" stroke=\"#ddd\"/>\n", L, py, W - R, py
      printf "<text x=\"%d\" y=\"%.1f\" text-anchor=\"end\">%g%%</text>\n", L - 6, py + 4, 10 ^ e
    }
    printf "<text x=\"%d\" y=\"%d\" text-anchor=\"middle\">CPU time (user + sys, median)</text>\n", (W + L) / 2, H - 12
    printf "<text x=\"16\" y=\"%d\" transform=\"rotate(-90 16 %d)\" text-anchor=\"middle\">mean relative error</text>\n", H / 2, H / 2
    for (i = 1; i <= n; i++) {
      split(pairs[i], p, ":")
      if (!(p[1] in cpu) || !(p[2] in err) || cpu[p[1]] <= 0 || err[p[2]] <= 0) continue
      lx = log(cpu[p[1]]) / log(10); ly = log(err[p[2]]) / log(10)
      lx = lx < x0 ? x0 : (lx > x1 ? x1 : lx); ly = ly < y0 ? y0 : (ly > y1 ? y1 : ly)
      px = L + (lx - x0) / (x1 - x0) * (W - L - R)
      py = H - B - (ly - y0) / (y1 - y0) * (H - T - B)
      colour = p[1] ~ /^cmgen/ ? "#c0392b" : "#2c6fbb"
      printf "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"5\" fill=\"%s\"/>\n", px, py, colour
      printf "<text x=\"%.1f\" y=\"%.1f\" fill=\"%s\">%s</text>\n", px + 8, py - 6, colour, p[1]
    }
    print "</svg>"
  }' "$OUT/medians" "$OUT/summary" > "$CHART"
cat <<'NOTES'

How cmgen's outputs are read (`ggx_error.rs`, checked on skies with known irradiance by
`cmgen_sh_reads_as_the_irradiance_of_known_skies`): its cubes hold our direction
`(s.z, s.y, -s.x)` at its face direction `s` (its equirect mapping, then its default
mirroring); `--ibl-irradiance` faces `i_*` hold E / pi (a sky of radiance 1 bakes to 1);
`--sh=3 --sh-irradiance` prints the coefficients of E itself (not E / pi) on the orthonormal
real SH with the Condon-Shortley phase (`CubemapSH::TSH`), computed from its 256-texel cube.
Mip 0 is the mirror level, compared with the source's own bilinear lookup. The Phong rows
are against the Phong lobe, cmgen's and the GGX rows against GGX at cmgen's roughness per mip.
The machine is shared (other builds ran): compare the ratios, not the seconds.
NOTES
