#!/usr/bin/env bash
# One frame across MPI ranks (tessera render --mpi) against one process.
# usage: mpi_frame_test.sh CASE TESSERA MPIEXEC SOURCE_DIR
#   matches_np2, matches_np3  the EXR's pixels equal a one-process render's, bit for bit,
#                             over tile sizes, tile orders and thread counts
#   progressive               the same for adaptive and relMSE-target passes, with AOVs
#   singleton                 --mpi without mpirun renders alone, equal to a plain render
#   hash_mismatch             ranks given different configs refuse, naming the rank
#   buffer_mismatch           ranks whose .gltf is the same but whose .bin differs refuse too
#   load_failure              a rank that cannot read the scene fails the job, naming the rank
#   hung_rank                 a rank stopped mid-frame fails the job after --mpi-timeout, named
#   without_flag              render and serve under mpirun without --mpi refuse (each rank would work alone)
#   scale_ranks               tessera scale --ranks 1,2,3: every image identical, the model's rows in the CSV
set -u
case_name=$1 tessera=$2 mpiexec=$3 src=$4
scene=$src/scenes/cornell-bunny.gltf
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
small=(--set width=64 --set height=48 --set spp=2)
fail() { echo "FAIL: $*"; exit 1; }

# The pixels of two EXRs (every channel) compared exactly; the headers differ in their stats.
same_pixels() {
  oiiotool "$1" "$2" --fail 0 --failpercent 0 --diff >"$tmp/diff.txt" 2>&1 || { cat "$tmp/diff.txt"; return 1; }
}

# one_case NP NAME ARGS...: a one-process render against NP ranks with the same ARGS.
one_case() {
  local np=$1 name=$2
  shift 2
  "$tessera" render "$scene" -o "$tmp/$name-one.exr" --quiet "$@" || fail "$name: one-process render"
  "$mpiexec" --bind-to none -np "$np" "$tessera" render "$scene" --mpi -o "$tmp/$name-mpi.exr" --stats "$tmp/$name.json" --quiet "$@" \
    || fail "$name: render on $np ranks"
  same_pixels "$tmp/$name-one.exr" "$tmp/$name-mpi.exr" || fail "$name: $np ranks differ from one process"
  grep -q "\"ranks\": $np" "$tmp/$name.json" || fail "$name: stats lack ranks $np"
  echo "ok  $name on $np ranks"
}

# refused WHAT PATTERN RANK1_ARGS...: rank 0 renders the small frame of $scene
# and rank 1 the one RANK1_ARGS give; the job must fail with PATTERN in its
# output and write no image.
refused() {
  local what=$1 pattern=$2
  shift 2
  "$mpiexec" --bind-to none -np 1 "$tessera" render "$scene" --mpi -o "$tmp/x.exr" --quiet "${small[@]}" : \
    -np 1 "$tessera" render --mpi -o "$tmp/x.exr" --quiet "${small[@]}" "$@" >"$tmp/out.txt" 2>&1
  local rc=$?
  cat "$tmp/out.txt"
  [ "$rc" -ne 0 ] || fail "$what: rendered (exit 0)"
  grep -q "$pattern" "$tmp/out.txt" || fail "$what: the output lacks '$pattern'"
  [ ! -e "$tmp/x.exr" ] || fail "$what: an image was written"
  echo "ok  $what refused"
}

case $case_name in
  matches_np2 | matches_np3)
    np=${case_name#matches_np}
    one_case "$np" t8-row-1 "${small[@]}" --set tile_size=8 --set tile_order=row-major --set threads=1
    one_case "$np" t16-morton-2 "${small[@]}" --set tile_size=16 --set tile_order=morton --set threads=2
    one_case "$np" t5-spiral-1 "${small[@]}" --set tile_size=5 --set tile_order=spiral --set threads=1
    ;;
  progressive)
    one_case 2 adaptive --set width=64 --set height=48 --set spp=1 --set tile_size=8 --set threads=1 \
      --set 'adaptive={"threshold":0.1,"min_spp":2,"max_spp":16}' --set 'aovs=["albedo","depth"]'
    grep -q '"passes"' "$tmp/adaptive.json" || fail "adaptive: no passes in the stats"
    one_case 3 target --set width=64 --set height=48 --set spp=1 --set tile_size=12 --set tile_order=morton \
      --set threads=2 --set target_relmse=0.05
    ;;
  singleton)
    "$tessera" render "$scene" -o "$tmp/plain.exr" --quiet "${small[@]}" || fail "plain render"
    "$tessera" render "$scene" --mpi -o "$tmp/alone.exr" --stats "$tmp/alone.json" --quiet "${small[@]}" \
      || fail "--mpi alone"
    same_pixels "$tmp/plain.exr" "$tmp/alone.exr" || fail "--mpi alone differs from a plain render"
    grep -q '"ranks": 1' "$tmp/alone.json" || fail "stats lack ranks 1"
    echo "ok  singleton"
    ;;
  hash_mismatch)
    refused "another config on rank 1" "rank 1's scene, config or build differs" "$scene" --set spp=3
    ;;
  buffer_mismatch)
    # The same .gltf bytes over another .bin (one vertex moved): the ranks load different geometry.
    mkdir -p "$tmp/b"
    cp "$scene" "$tmp/b/cornell-bunny.gltf"
    python3 - "$src/scenes/cornell-bunny.bin" "$tmp/b/cornell-bunny.bin" <<'PY'
import struct, sys
b = bytearray(open(sys.argv[1], 'rb').read())
x, = struct.unpack_from('<f', b, 0)
struct.pack_into('<f', b, 0, x + 0.25)   # the floor's first vertex
open(sys.argv[2], 'wb').write(b)
PY
    cmp -s "$scene" "$tmp/b/cornell-bunny.gltf" || fail "the copied .gltf differs"
    refused "another .bin on rank 1" "rank 1's scene, config or build differs" "$tmp/b/cornell-bunny.gltf"
    ;;
  load_failure)
    refused "a missing scene on rank 1" "tessera: rank 1 of 2: .*missing.gltf" "$tmp/missing.gltf"
    ;;
  hung_rank)
    # Rank 1 stopped (SIGSTOP) in the middle of the frame: rank 0 names it after --mpi-timeout and the job ends.
    "$mpiexec" --bind-to none -np 2 "$tessera" render "$scene" --mpi -o "$tmp/x.exr" --quiet --mpi-timeout 2 \
      --set width=160 --set height=120 --set spp=512 --set tile_size=8 --set threads=1 >"$tmp/out.txt" 2>&1 &
    job=$!
    rank1=""
    for _ in $(seq 100); do  # the rank whose environment says it is rank 1, once it renders
      for p in $(pgrep -f "render $scene --mpi -o $tmp/x.exr"); do
        tr '\0' '\n' </proc/"$p"/environ 2>/dev/null | grep -qx "OMPI_COMM_WORLD_RANK=1" && rank1=$p
      done
      [ -n "$rank1" ] && break
      sleep 0.1
    done
    [ -n "$rank1" ] || { kill "$job"; fail "rank 1 never started"; }
    # Stopped while it renders tiles (a second of CPU: past loading, building
    # and the frame hash, which every rank must reach), long before the end.
    for _ in $(seq 300); do
      ticks=$(awk '{print $14 + $15}' /proc/"$rank1"/stat 2>/dev/null || echo 0)
      [ "$ticks" -ge "$(getconf CLK_TCK)" ] && break
      sleep 0.05
    done
    kill -STOP "$rank1"
    start=$(date +%s)
    wait "$job"
    rc=$?
    kill -KILL "$rank1" 2>/dev/null
    cat "$tmp/out.txt"
    [ "$rc" -ne 0 ] || fail "the job with a stopped rank exited 0"
    [ $(( $(date +%s) - start )) -le 30 ] || fail "the job took more than 30 s to notice"
    grep -q "rank 1 has held tile .* --mpi-timeout" "$tmp/out.txt" || fail "the message does not name rank 1 and the timeout"
    [ ! -e "$tmp/x.exr" ] || fail "an image was written"
    echo "ok  a stopped rank fails the job, named"
    ;;
  without_flag)
    for cmd in "render $scene -o $tmp/x.exr ${small[*]}" "serve --ephemeral --port 0"; do
      "$mpiexec" --bind-to none -np 2 "$tessera" $cmd >"$tmp/out.txt" 2>&1
      rc=$?
      cat "$tmp/out.txt"
      [ "$rc" -ne 0 ] || fail "$cmd under mpirun without --mpi exited 0"
      grep -q "started as one of 2 MPI ranks (OMPI_COMM_WORLD_SIZE=2) without --mpi" "$tmp/out.txt" \
        || fail "$cmd: the message does not say why"
    done
    [ ! -e "$tmp/x.exr" ] || fail "an image was written"
    echo "ok  render and serve without --mpi under mpirun refused"
    ;;
  scale_ranks)
    "$tessera" scale "$scene" --threads 1 --ranks 1,2,3 --project-ranks 2,64 --project-rank-threads 1,16 \
      "${small[@]}" --set tile_size=8 --csv "$tmp/scale.csv" --mpirun "$mpiexec --bind-to none -np {ranks}" \
      >"$tmp/out.txt" 2>&1 || { cat "$tmp/out.txt"; fail "scale --ranks failed"; }
    cat "$tmp/out.txt"
    python3 - "$tmp/scale.csv" <<'PY' || fail "the CSV lacks the rank rows"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
measured = {int(r["ranks"]): r for r in rows if r["source"] == "measured-ranks"}
assert sorted(measured) == [1, 2, 3], measured.keys()
assert all(r["identical"] == "yes" and float(r["seconds"]) > 0 for r in measured.values())
model = {(int(r["ranks"]), int(r["threads"])) for r in rows if r["source"] == "rank-model"}
assert model == {(2, 1), (64, 1), (2, 16), (64, 16)}, model
assert all(r["ranks"] == "1" for r in rows if r["source"] == "measured")
PY
    [ "$(grep -c ' identical$' "$tmp/out.txt")" -ge 3 ] || fail "the rank table does not say identical for each count"
    grep -q "link: .* us latency" "$tmp/out.txt" || fail "no link figures"
    echo "ok  scale --ranks"
    ;;
  *) fail "unknown case $case_name" ;;
esac
