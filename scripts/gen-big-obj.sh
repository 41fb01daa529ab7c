#!/usr/bin/env bash
# Write a Wavefront OBJ of an N x N grid of quads, 2 N^2 triangles, to stdout:
#   scripts/gen-big-obj.sh [N]       (default 1000: 2,000,000 triangles, 1,002,001 vertices)
# The grid is a height field z = 0.1 sin(x) cos(y) over [-1, 1]^2, faces counter-clockwise
# seen from +z, written with awk so it needs nothing beyond POSIX tools.
set -eu
n=${1:-1000}
awk -v n="$n" 'BEGIN {
  printf "# %d x %d grid, %d triangles (scripts/gen-big-obj.sh)\n", n, n, 2 * n * n
  for (j = 0; j <= n; j++)
    for (i = 0; i <= n; i++) {
      x = -1 + 2 * i / n; y = -1 + 2 * j / n
      printf "v %.6f %.6f %.6f\n", x, y, 0.1 * sin(6 * x) * cos(6 * y)
    }
  for (j = 0; j < n; j++)
    for (i = 0; i < n; i++) {
      a = j * (n + 1) + i + 1; b = a + 1; c = a + n + 2; d = a + n + 1
      printf "f %d %d %d\nf %d %d %d\n", a, b, c, a, c, d
    }
}'
