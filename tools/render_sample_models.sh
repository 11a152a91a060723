#!/bin/sh
# Renders every model under scenes/samples/ with the defaults (no config: the
# default camera frames it, the default environment lights it) and joins them
# into docs/sample-models.png, the picture in the README.
# Usage: tools/render_sample_models.sh [TESSERA] (default: build/tools/tessera)
set -eu
cd "$(dirname "$0")/.."
tessera=${1:-build/tools/tessera}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for model in scenes/samples/*/*.gltf scenes/samples/*/*.glb; do
  [ -e "$model" ] || continue
  name=$(basename "${model%.*}")
  "$tessera" render "$model" --set width=240 --set height=180 --set spp=16 --set threads=0 --quiet \
    -o "$tmp/$name.png"
done
oiiotool "$tmp"/*.png --mosaic:pad=4 4x2 -o docs/sample-models.png
echo "wrote docs/sample-models.png"
