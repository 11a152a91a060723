#!/bin/sh
# `cmake --install` into a temporary prefix gives a working Tessera with no
# source tree: the version, a render, a lab command through tessera-lab, and
# FLIP's helper script found beside the executable.
# usage: install_test.sh BUILD_DIR
set -eu
build=$(cd "$1" && pwd)
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" >/dev/null
cd "$prefix"
fail() { echo "install_test: $*" >&2; exit 1; }

bin/tessera --version | grep -Eq '^tessera [0-9]+\.[0-9]+\.[0-9]+$' || fail "tessera --version"
scene=share/tessera/scenes/cornell-bunny.gltf
bin/tessera render "$scene" -o a.exr --set width=16 --set height=16 --set 'spp=[1,1]' --quiet || fail "render"
test -s a.exr || fail "no EXR written"
bin/tessera render "$scene" -o b.exr --set width=16 --set height=16 --set 'spp=[1,1]' --quiet \
  --reference a.exr --stats b.json || fail "render with a reference"
grep -q '"flip_note"' b.json || fail "no flip_note in the stats"
# The script is found whether or not flip-evaluator is installed; only its absence would read so.
if grep -q "can't open file" b.json; then fail "FLIP's script not found from the install"; fi
bin/tessera bench --help >/dev/null || fail "tessera bench (tessera-lab) from the install"
echo "install_test: ok ($prefix)"
