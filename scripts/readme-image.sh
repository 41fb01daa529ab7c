#!/usr/bin/env bash
# Regenerate docs/images/cube-sphere-shading.png, the README's picture: the cube and sphere
# scenes in flat, Gouraud and Phong, rendered by lumina at 320x240 and put side by side with
# ImageMagick's montage (apt-get install imagemagick), labelled with the mode.
set -euo pipefail
cd "$(dirname "$0")/.."
command -v montage >/dev/null || { echo "needs ImageMagick's montage" >&2; exit 1; }
make -s lumina
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for shape in cube sphere; do
  for mode in flat gouraud phong; do
    ./lumina render "scenes/${shape}_${mode}.scene" --size 320x240 -o "$tmp/${shape}_${mode}.png"
  done
done
montage -label '%t' -font DejaVu-Sans -pointsize 14 -background '#202020' -fill white \
  -geometry +2+2 -tile 3x2 \
  "$tmp"/cube_flat.png "$tmp"/cube_gouraud.png "$tmp"/cube_phong.png \
  "$tmp"/sphere_flat.png "$tmp"/sphere_gouraud.png "$tmp"/sphere_phong.png \
  -strip docs/images/cube-sphere-shading.png
echo "wrote docs/images/cube-sphere-shading.png"
