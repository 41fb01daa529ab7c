#!/usr/bin/env bash
# The plot of `make bench`: frame time against RMSE, log scales, one marker per configuration
# of out/bench.csv at 3 lights, one panel per scene family (the sphere's tessellations, the
# bunny, the cube), the Pareto front (the csv's pareto column) drawn as a line through its
# points and labelled. Needs gnuplot (scripts/install-deps.sh gnuplot-nox); without it, says
# so and exits 0, so make bench goes on without the plot.
#   scripts/bench-plot.sh [CSV [PNG]]   (default out/bench.csv out/speed_vs_error.png)
set -eu
csv=${1:-out/bench.csv}
png=${2:-out/speed_vs_error.png}
lights=3

if ! command -v gnuplot >/dev/null 2>&1; then
  echo "bench-plot: gnuplot is not installed (scripts/install-deps.sh gnuplot-nox): no plot" >&2
  exit 0
fi
[ -r "$csv" ] || { echo "bench-plot: cannot read $csv" >&2; exit 1; }

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# One data file per family, shading and normals (median_ms rmse), and per family the front
# sorted by time, with a short label. An RMSE of 0 (identical images) cannot sit on a log
# axis: it is drawn at 1e-5 steps (the list beside the panel says 0).
awk -F, -v dir="$tmp" -v lights="$lights" '
  NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
  $col["lights"] != lights { next }
  {
    fam = $col["family"]; t = $col["median_ms"]; raw = $col["rmse"] + 0; e = raw
    if (e <= 0) e = 0.00001
    f = dir "/" fam "-" $col["shading"] "-" $col["normals"] ".dat"
    print t, e >> f
    if ($col["pareto"] == 1) {
      name = $col["shading"] "/" substr($col["normals"], 1, 1) " " $col["raster"]
      if (fam == "sphere") name = $col["tessellation"] " " name
      print t, e, raw, "\"" name "\"" >> (dir "/" fam "-front.unsorted")
    }
  }' "$csv"
# The front sorted by time and numbered: the markers carry the numbers, the list beside the
# panel names them (labels on the points themselves would overlap).
for f in "$tmp"/*-front.unsorted; do
  [ -e "$f" ] && sort -g -k1,1 "$f" | awk '{ print NR, $0 }' > "${f%.unsorted}.dat"
done

# The series of one panel: colour and shape by shading (square flat, triangle Gouraud,
# circle Phong), filled for vertex normals, open for face normals.
series() { # family with_key
  local fam=$1 key=$2 cmd="" sep=""
  local shadings="flat gouraud phong" colours=("#E69F00" "#0072B2" "#D55E00")
  local filled=(5 9 7) open=(4 8 6) i=0
  for s in $shadings; do
    for n in vertex face; do
      local f="$tmp/$fam-$s-$n.dat"
      if [ -s "$f" ]; then
        local pt=${filled[$i]}; [ "$n" = face ] && pt=${open[$i]}
        local title="notitle"; [ "$key" = 1 ] && title="title '$s, $n normals'"
        cmd+="$sep'$f' using 1:2 with points pt $pt ps 1.6 lw 1.5 lc rgb '${colours[$i]}' $title"
        sep=", "
      fi
    done
    i=$((i + 1))
  done
  local front="$tmp/$fam-front.dat"
  if [ -s "$front" ]; then
    local ftitle="notitle"; [ "$key" = 1 ] && ftitle="title 'Pareto front (numbered)'"
    cmd+="$sep'$front' using 2:3 with lines lw 2 dt 2 lc rgb '#333333' $ftitle"
    cmd+=", '$front' using 2:3:1 with labels left offset 0.7,0.7 font ',11' tc rgb '#000000' notitle"
  fi
  printf '%s' "$cmd"
}

# The numbered list of a panel's front, as labels at the right of the panel (screen units),
# from y_top down to y_bottom at most: the lines close up when the front is long.
front_list() { # family x y_top y_bottom
  local front="$tmp/$1-front.dat"
  [ -s "$front" ] || return 0
  echo "set label 900 'Pareto front, fastest first:' at screen $2, screen $3 left font ',11'"
  awk -v x="$2" -v y="$3" -v bottom="$4" '{ line[NR] = $0 } END {
    step = (y - bottom) / (NR + 1); if (step > 0.014) step = 0.014
    for (i = 1; i <= NR; i++) {
      $0 = line[i]
      name = $0; sub(/^[^"]*"/, "", name); sub(/"$/, "", name)
      printf "set label %d \"%d  %s: %.3g ms, RMSE %.3g\" at screen %s, screen %.4f left font \",10\"\n", \
        900 + i, $1, name, $2, $4, x, y - step * i
    }
  }' "$front"
}

panel() { # family title origin_y size_y with_key
  local cmd; cmd=$(series "$1" "$5")
  [ -n "$cmd" ] || return 0
  local top list_top
  top=$(awk -v o="$3" -v s="$4" 'BEGIN { printf "%.4f", o + s - 0.05 }')
  list_top=$top
  [ "$5" = 1 ] && list_top=$(awk -v t="$top" 'BEGIN { printf "%.4f", t - 0.13 }')
  echo "unset label"
  echo "set origin 0, $3"
  echo "set size 1, $4"
  echo "set rmargin at screen 0.72"
  echo "set title \"$2\" font \",14\""
  if [ "$5" = 1 ]; then
    echo "set key at screen 0.985, screen $top right top vertical box opaque spacing 1.2"
  else
    echo "unset key"
  fi
  front_list "$1" 0.74 "$list_top" "$(awk -v o="$3" 'BEGIN { printf "%.4f", o + 0.03 }')"
  echo "plot $cmd"
}

{
  echo "set terminal pngcairo size 1600,2000 font \"DejaVu Sans,12\" noenhanced"
  echo "set output \"$png\""
  echo "set multiplot title \"lumina: frame time against error (1024 x 1024, $lights lights, 1 thread; each marker a configuration)\" font \",16\""
  echo "set logscale xy"
  echo "set autoscale fix"
  # 1-2-5 tics on both axes: a log axis spanning less than two decades has too few of its own.
  tics=""
  for d in 0.00001 0.0001 0.001 0.01 0.1 1 10 100 1000 10000 100000; do
    for m in 1 2 5; do
      v=$(awk -v d="$d" -v m="$m" 'BEGIN { printf "%g", d * m }')
      tics+="${tics:+, }\"$v\" $v"
    done
  done
  xtics=""
  for d in 1 10 100 1000 10000 100000; do
    for m in 1 1.2 1.5 2 2.5 3 4 5 6 7 8; do
      v=$(awk -v d="$d" -v m="$m" 'BEGIN { printf "%g", d * m }')
      xtics+="${xtics:+, }\"$v\" $v"
    done
  done
  echo "set xtics ($xtics)"
  echo "set ytics ($tics)"
  echo "set grid xtics ytics mxtics mytics lc rgb \"#e0e0e0\" lw 1"
  echo "set xlabel \"frame time, median (ms, log scale)\""
  echo "set ylabel \"RMSE against the reference (8-bit steps, log scale)\""
  echo "set offsets graph 0.05, graph 0.05, graph 0.08, graph 0.08"
  panel sphere "Sphere, 16 to 256 stacks, against the ideal sphere" 0.53 0.455 1
  panel bunny "Bunny (69,666 triangles), against the exact mesh" 0.265 0.265 0
  panel cube "Cube (12 triangles), against the exact mesh" 0.0 0.265 0
  echo "unset multiplot"
} > "$tmp/plot.gnuplot"

mkdir -p "$(dirname "$png")"
gnuplot "$tmp/plot.gnuplot"
echo "bench-plot: wrote $png"
