#!/bin/sh
# Runs one fuzz target for SECONDS with libFuzzer on the stable toolchain: coverage through
# rustc's stable sancov flags, no sanitizer (cargo-fuzz needs nightly only for those).
#   fuzz/run.sh ron_loader 1800      (targets: ron_loader graph_compile image_readers mesh_readers
#   scene_compile)
# Findings land in fuzz/artifacts/TARGET/; each becomes a regression test in
# crates/cli/tests/hostile/ or next to the reader it broke.
set -eu
target=$1
seconds=${2:-60}
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
export RUSTFLAGS="--cfg fuzzing -Cpasses=sancov-module -Cllvm-args=-sanitizer-coverage-level=4 \
-Cllvm-args=-sanitizer-coverage-inline-8bit-counters -Cllvm-args=-sanitizer-coverage-pc-table \
-Cllvm-args=-sanitizer-coverage-trace-compares -Cdebug-assertions -Coverflow-checks"
# An explicit --target keeps RUSTFLAGS off build scripts and proc macros (as cargo-fuzz does).
triple=$(rustc -vV | sed -n 's/^host: //p')
cargo build --release --manifest-path "$here/Cargo.toml" --target "$triple" --bin "$target"
corpus="$here/corpus/$target"
seeds="$here/corpus/seeds-$target"
mkdir -p "$corpus" "$seeds" "$here/artifacts/$target"
case $target in
  ron_loader) cp "$root"/examples/materials/*.ron "$seeds"/ ;;
  graph_compile) head -c 256 /dev/urandom > "$seeds/random" ;;
  image_readers)
    for f in "$root"/assets/hdri/sunrise_256x128.hdr; do
      { printf '\003'; cat "$f"; } > "$seeds/hdr"
    done
    cp "$here"/seeds/image_* "$seeds"/ 2>/dev/null || true ;;
  mesh_readers) cp "$here"/seeds/mesh_* "$seeds"/ ;;
  scene_compile)
    for f in "$root"/examples/scenes/*.ron; do
      { printf '\003'; cat "$f"; } > "$seeds/$(basename "$f")"
    done ;;
esac
exec "$here/target/$triple/release/$target" "$corpus" "$seeds" \
  -max_total_time="$seconds" -rss_limit_mb=4096 -malloc_limit_mb=2048 -timeout=10 \
  -artifact_prefix="$here/artifacts/$target/" -print_final_stats=1
