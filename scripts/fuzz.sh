#!/usr/bin/env bash
# Run each libFuzzer harness for SECONDS, one after another (never in parallel), on one core:
#   scripts/fuzz.sh SECONDS BUILD_DIR HARNESS...      (make fuzz calls it)
# Each harness keeps its corpus in BUILD_DIR/fuzz-corpus/NAME, seeded on every run from the
# scenes, tests/bad/ and tests/data/; a crash is written to BUILD_DIR/fuzz-artifacts/ and
# stops the run with a non-zero status. The last line per harness gives its executions.
set -euo pipefail
seconds=$1; build=$2; shift 2
seeds=$build/fuzz-seeds; artifacts=$build/fuzz-artifacts
mkdir -p "$artifacts"

# Seeds: the files as they are, and for the OBJ harness each OBJ that names an MTL with
# that MTL appended after a "%%mtl" line (fuzz_obj.c), its mtllib renamed to fuzz.mtl.
rm -rf "$seeds"; mkdir -p "$seeds/fuzz_scene" "$seeds/fuzz_obj"
cp scenes/*.scene tests/bad/*.scene "$seeds/fuzz_scene/"
for f in tests/bad/*.obj tests/data/*.obj scenes/*.obj; do
  [ -f "$f" ] || continue
  [ "$(stat -c %s "$f")" -le 65536 ] || continue
  name=$(basename "$f" .obj)
  dir=$(dirname "$f")
  cp "$f" "$seeds/fuzz_obj/$name.$(basename "$dir").obj"
  lib=$(sed -n 's/^mtllib[ \t]\{1,\}\([^ \t\r]*\).*/\1/p' "$f" | head -n 1)
  if [ -n "$lib" ] && [ -f "$dir/$lib" ]; then
    { sed "s/^mtllib[ \t].*/mtllib fuzz.mtl/" "$f"; printf '\n%%%%mtl\n'; cat "$dir/$lib"; } \
      > "$seeds/fuzz_obj/$name.$(basename "$dir").with-mtl"
  fi
done

for h in "$@"; do
  corpus=$build/fuzz-corpus/$h
  mkdir -p "$corpus"
  dict=tests/fuzz/${h#fuzz_}.dict
  log=$build/$h.log
  echo "== $h for ${seconds}s (log: $log)"
  rc=0
  "$build/$h" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=16384 \
    -print_final_stats=1 -artifact_prefix="$artifacts/" ${dict:+-dict=$dict} \
    "$corpus" "$seeds/$h" </dev/null >"$log" 2>&1 || rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  echo "$h: ${execs:-?} executions, status $rc"
  if [ "$rc" -ne 0 ]; then
    tail -n 40 "$log"
    exit "$rc"
  fi
done
