#!/usr/bin/env bash
# Link scenes/bench/bunny.obj to the Stanford bunny of Debian's glmark2-data package
# (models/bunny.obj, the bench scenes' model: shared/bench-scenes.md). The link is
# git-ignored, since its target is a path of this machine; install the package with
# `scripts/install-deps.sh glmark2-data`.
set -eu
cd "$(dirname "$0")/.."
link=scenes/bench/bunny.obj
[ -e "$link" ] && exit 0 # present (a link that resolves, or a file put there by hand)
obj=""
if command -v dpkg >/dev/null 2>&1; then
  obj=$(dpkg -L glmark2-data 2>/dev/null | grep '/models/bunny\.obj$' | head -n 1 || true)
fi
if [ -z "$obj" ] || [ ! -f "$obj" ]; then
  echo "lumina: no bunny.obj: install glmark2-data (scripts/install-deps.sh glmark2-data)," \
       "or put its models/bunny.obj at $link" >&2
  exit 1
fi
ln -sfn "$obj" "$link"
echo "lumina: $link -> $obj" >&2
