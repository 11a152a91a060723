#!/usr/bin/env bash
# A build without MPI: the mpi_frame_* and mpi_serve_* cases are not built,
# and `render --mpi` and `serve --mpi` must say it is not compiled in (exit 2).
# usage: mpi_not_built_test.sh TESSERA SOURCE_DIR
set -u
tessera=$1 src=$2
echo "MPI was not found at configure time: the mpi_frame_* and mpi_serve_* cases are not built"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for cmd in "render $src/scenes/cornell-bunny.gltf -o $tmp/x.exr --mpi" "serve --ephemeral --port 0 --mpi"; do
  out=$(timeout 30 "$tessera" $cmd 2>&1)
  rc=$?
  echo "$out"
  [ "$rc" -eq 2 ] || { echo "FAIL: tessera $cmd exited $rc, not 2"; exit 1; }
  echo "$out" | grep -q -- "--mpi is not compiled in" || { echo "FAIL: tessera $cmd does not say --mpi is not compiled in"; exit 1; }
done
[ ! -e "$tmp/x.exr" ] || { echo "FAIL: an image was written"; exit 1; }
echo "ok  --mpi is refused, named, in a build without MPI"
