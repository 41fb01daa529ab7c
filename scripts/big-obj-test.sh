#!/usr/bin/env bash
# Render an OBJ of 2 million triangles (made by scripts/gen-big-obj.sh, never committed) and
# print the peak memory (docs/robustness.md):   scripts/big-obj-test.sh LUMINA [N]
set -euo pipefail
lumina=$1; n=${2:-1000}
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
scripts/gen-big-obj.sh "$n" > "$dir/grid.obj"
printf 'size 640 480\nlight {\n  position 1 1 2 0\n}\nobject obj {\n  file "grid.obj"\n  rotate -30 1 0 0\n}\n' \
  > "$dir/big.scene"
printf 'size 640 480\nlight {\n  position 1 1 2 0\n}\n' > "$dir/empty.scene"
triangles=$((2 * n * n))
echo "big OBJ: $triangles triangles, $(stat -c %s "$dir/grid.obj") bytes"
if [ -x /usr/bin/time ]; then
  for s in empty big; do
    /usr/bin/time -f "%M %e" -o "$dir/$s.time" "$lumina" render "$dir/$s.scene" -o "$dir/$s.png"
  done
  read -r base _ < "$dir/empty.time"; read -r peak seconds < "$dir/big.time"
  echo "big OBJ: peak RSS $peak KiB in ${seconds}s (an empty scene: $base KiB);" \
       "$(( (peak - base) * 1024 / triangles )) bytes per triangle"
else
  "$lumina" render "$dir/big.scene" -o "$dir/big.png"
  echo "big OBJ: rendered (no /usr/bin/time here to measure the memory)"
fi
test -s "$dir/big.png"
