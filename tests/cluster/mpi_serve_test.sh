#!/usr/bin/env bash
# The service across MPI ranks (tessera serve --mpi) against one process.
# usage: mpi_serve_test.sh CASE TESSERA MPIEXEC SOURCE_DIR
#   answers_np2    a named and an inline job equal one-process renders, bit for bit;
#                  /healthz and /metrics report the ranks; a cancelled job stops and
#                  the next one is right; SIGTERM ends every rank, a running job kept
#                  in the data directory renders after the restart
#   answers_np3    3 ranks: tile sizes, orders, threads and adaptive passes, bit for bit
#   scene_mismatch rank 1 whose scene file differs fails that job, named, and the
#                  service goes on with a scene every rank has alike
#   rank_killed    rank 1 killed mid-job ends every rank (no image, no hang); after a
#                  restart the job renders, bit for bit
set -u
case_name=$1 tessera=$2 mpiexec=$3 src=$4
tmp=$(mktemp -d)
server_pid=""
trap '[ -n "$server_pid" ] && kill -KILL "$server_pid" 2>/dev/null; pkill -KILL -f "serve --mpi --port 0 --scenes $tmp" 2>/dev/null; rm -rf "$tmp"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
fail() {
  echo "FAIL: $*"
  [ -f "$tmp/err.txt" ] && { echo "--- server stderr"; cat "$tmp/err.txt"; }
  exit 1
}
mkdir -p "$tmp/scenes"
cp "$src/scenes/cornell-bunny.gltf" "$src/scenes/cornell-bunny.bin" "$tmp/scenes/"
small=(--set width=64 --set height=48 --set spp=2)

same_pixels() {
  oiiotool "$1" "$2" --fail 0 --failpercent 0 --diff >"$tmp/diff.txt" 2>&1 || { cat "$tmp/diff.txt"; return 1; }
}

# start_server MPIEXEC_ARGS...: runs mpirun in the background; sets $server_pid and $url.
start_server() {
  : >"$tmp/out.txt"
  "$mpiexec" --bind-to none "$@" >"$tmp/out.txt" 2>"$tmp/err.txt" &
  server_pid=$!
  for _ in $(seq 200); do
    port=$(grep -o '127.0.0.1:[0-9]*' "$tmp/out.txt" | head -1 | cut -d: -f2)
    [ -n "$port" ] && break
    kill -0 "$server_pid" 2>/dev/null || fail "the server exited at start"
    sleep 0.1
  done
  [ -n "$port" ] || fail "the server did not say its port"
  url=http://127.0.0.1:$port
}
serve_args() { echo serve --mpi --port 0 --scenes "$tmp/scenes" --data-dir "$tmp/data" --mpi-timeout 30; }

# stop_server: SIGTERM to mpirun (which passes it to every rank, and
# answers 1 for a job it was told to end); rank 0 must stop the service and
# every rank must end.
stop_server() {
  kill -TERM "$server_pid"
  wait "$server_pid"
  server_pid=""
  grep -q "tessera serve: stopped" "$tmp/err.txt" || fail "rank 0 did not say it stopped"
  ! grep -q "MPI_Abort\|exited on signal\|exiting improperly" "$tmp/err.txt" "$tmp/out.txt" || fail "a rank did not end cleanly"
  pgrep -f "serve --mpi --port 0 --scenes $tmp" >/dev/null && fail "a rank is still running after SIGTERM"
  return 0
}

job_field() {  # job_field ID KEY: one top-level field of the job's status
  curl -sf "$url/v1/jobs/$1" | python3 -c "import json,sys; print(json.load(sys.stdin)['$2'])"
}

# wait_state ID STATE TENTHS: polls the job until it is in STATE, at most TENTHS x 0.1 s.
wait_state() {
  for _ in $(seq "$3"); do [ "$(job_field "$1" state)" = "$2" ] && return 0; sleep 0.1; done
  return 1
}

# done_after_restart ID WHAT RENDER_ARGS...: restarts the server on 2 ranks; job ID, running
# when the last one ended, must render and equal a one-process render of RENDER_ARGS.
done_after_restart() {
  local id=$1 what=$2
  shift 2
  start_server -np 2 "$tessera" $(serve_args)
  wait_state "$id" done 600 || fail "the job $what did not render after the restart"
  curl -sf "$url/v1/jobs/$id/image.exr" -o "$tmp/restarted.exr" || fail "no image of the job $what"
  "$tessera" render "$tmp/scenes/cornell-bunny.gltf" -o "$tmp/restarted-one.exr" --quiet "$@"
  same_pixels "$tmp/restarted-one.exr" "$tmp/restarted.exr" || fail "the job $what differs from one process after the restart"
  echo "ok  the job $what rendered after the restart, bit for bit"
}

# served NAME SCENE ARGS...: a job on the server against a one-process render of the same file.
served() {
  local name=$1 scene=$2
  shift 2
  local file=$scene
  [ -f "$file" ] || file=$tmp/scenes/$scene.gltf
  "$tessera" render "$file" -o "$tmp/$name-one.exr" --quiet "$@" || fail "$name: one-process render"
  "$tessera" submit "$scene" --server "$url" --wait -o "$tmp/$name-mpi.exr" "$@" >"$tmp/submit.txt" 2>&1 \
    || { cat "$tmp/submit.txt"; fail "$name: the job did not finish"; }
  same_pixels "$tmp/$name-one.exr" "$tmp/$name-mpi.exr" || fail "$name: $np ranks differ from one process"
  local id
  id=$(grep -o 'j[0-9a-f]\{32\}' "$tmp/submit.txt" | head -1)
  curl -sf "$url/v1/jobs/$id" | python3 -c "
import json, sys
st = json.load(sys.stdin)['stats']
assert st['ranks'] == $np, st['ranks']
assert len(st['rank_tiles']) == $np and sum(st['rank_tiles']) > 0, st['rank_tiles']
assert st['bytes_sent'] > 0
" || fail "$name: the stats lack the ranks"
  echo "ok  $name on $np ranks"
}

case $case_name in
  answers_np2)
    np=2
    start_server -np 2 "$tessera" $(serve_args)
    served named cornell-bunny "${small[@]}" --set tile_size=8 --set threads=1
    served inline "$tmp/scenes/cornell-bunny.gltf" "${small[@]}" --set tile_size=16 --set tile_order=morton --set threads=2
    curl -sf "$url/healthz" | grep -q '"ranks":2' || fail "/healthz lacks ranks 2"
    curl -sf "$url/metrics" >"$tmp/metrics.txt"
    grep -qx 'tessera_mpi_ranks 2' "$tmp/metrics.txt" || fail "/metrics lacks tessera_mpi_ranks 2"
    grep -q 'tessera_rank_tiles_total{rank="1"} [1-9]' "$tmp/metrics.txt" || fail "/metrics: rank 1 rendered no tile"
    echo "ok  /healthz and /metrics report 2 ranks"

    # Cancel: a long job (tens of seconds on 2 ranks) stops within the small
    # tiles each rank holds, and the ranks are ready for the next.
    id=$("$tessera" submit cornell-bunny --server "$url" --set width=160 --set height=120 --set spp=512 --set threads=1 \
      --set tile_size=8 | tail -1)
    wait_state "$id" running 100
    sleep 0.5
    curl -sf -X DELETE "$url/v1/jobs/$id" >/dev/null || fail "DELETE of the running job"
    start=$(date +%s%N)
    for _ in $(seq 100); do [ "$(job_field "$id" state)" = running ] || break; sleep 0.05; done
    state=$(job_field "$id" state)
    [ "$state" = cancelled ] || fail "the cancelled job is $state"
    ms=$(( ($(date +%s%N) - start) / 1000000 ))
    [ "$ms" -lt 5000 ] || fail "the cancel took $ms ms"
    progress=$(job_field "$id" progress)
    python3 -c "import sys; sys.exit(0 if float('$progress') < 0.5 else 1)" || fail "the job was $progress done when cancelled"
    echo "ok  cancel reached every rank ($ms ms)"
    served after-cancel cornell-bunny "${small[@]}" --set tile_size=5 --set tile_order=spiral --set threads=1

    # A job running at SIGTERM stays queued in the data directory and renders after the restart.
    id=$("$tessera" submit cornell-bunny --server "$url" --set width=96 --set height=72 --set spp=64 --set threads=1 | tail -1)
    wait_state "$id" running 100
    stop_server
    echo "ok  SIGTERM ended every rank"
    done_after_restart "$id" "kept at SIGTERM" --set width=96 --set height=72 --set spp=64 --set threads=1
    stop_server
    ;;
  answers_np3)
    np=3
    start_server -np 3 "$tessera" $(serve_args)
    served t7-row cornell-bunny "${small[@]}" --set tile_size=7 --set tile_order=row-major --set threads=1
    served t16-morton cornell-bunny "${small[@]}" --set tile_size=16 --set tile_order=morton --set threads=2
    served adaptive cornell-bunny --set width=64 --set height=48 --set spp=1 --set tile_size=8 --set threads=1 \
      --set 'adaptive={"threshold":0.1,"min_spp":2,"max_spp":16}'
    stop_server
    ;;
  scene_mismatch)
    np=2
    # Rank 1's folder: the same scene with another material colour (the .gltf alone differs).
    mkdir -p "$tmp/other"
    cp "$tmp/scenes/cornell-bunny.bin" "$tmp/other/"
    python3 - "$tmp/scenes/cornell-bunny.gltf" "$tmp/other/cornell-bunny.gltf" <<'PY'
import json, sys
doc = json.load(open(sys.argv[1]))
doc['materials'][0]['pbrMetallicRoughness']['baseColorFactor'][0] = 0.123
json.dump(doc, open(sys.argv[2], 'w'))
PY
    cmp -s "$tmp/scenes/cornell-bunny.gltf" "$tmp/other/cornell-bunny.gltf" && fail "the edited .gltf is the same"
    cp "$tmp/scenes/cornell-bunny.gltf" "$tmp/scenes/alike.gltf"
    cp "$tmp/scenes/cornell-bunny.gltf" "$tmp/other/alike.gltf"
    start_server -np 1 "$tessera" $(serve_args) : \
      -np 1 "$tessera" serve --mpi --port 0 --scenes "$tmp/other" --data-dir "$tmp/data1" --mpi-timeout 30
    "$tessera" submit cornell-bunny --server "$url" --wait "${small[@]}" >"$tmp/submit.txt" 2>&1 && fail "the mismatched job rendered"
    id=$(grep -o 'j[0-9a-f]\{32\}' "$tmp/submit.txt" | head -1)
    [ "$(job_field "$id" state)" = failed ] || fail "the mismatched job is not failed"
    job_field "$id" error | grep -q "rank 1's scene, config or build differs" || fail "the error does not name rank 1"
    echo "ok  a scene that differs on rank 1 fails the job, named"
    served alike alike "${small[@]}" --set threads=1
    stop_server
    ;;
  rank_killed)
    np=2
    start_server -np 2 "$tessera" $(serve_args)
    id=$("$tessera" submit cornell-bunny --server "$url" --set width=160 --set height=120 --set spp=64 --set threads=1 \
      --set tile_size=8 | tail -1)
    wait_state "$id" running 100
    sleep 0.5
    rank1=""
    for p in $(pgrep -f "serve --mpi --port 0 --scenes $tmp/scenes"); do
      tr '\0' '\n' </proc/"$p"/environ 2>/dev/null | grep -qx "OMPI_COMM_WORLD_RANK=1" && rank1=$p
    done
    [ -n "$rank1" ] || fail "no rank 1 found"
    kill -KILL "$rank1"
    start=$(date +%s)
    wait "$server_pid"
    rc=$?
    server_pid=""
    [ "$rc" -ne 0 ] || fail "mpirun exited 0 after a rank was killed"
    [ $(( $(date +%s) - start )) -le 30 ] || fail "the job took more than 30 s to end"
    pgrep -f "serve --mpi --port 0 --scenes $tmp/scenes" >/dev/null && fail "a rank outlived the killed one"
    echo "ok  a killed rank ended every rank (mpirun exit $rc)"
    done_after_restart "$id" "running when rank 1 died" --set width=160 --set height=120 --set spp=64 --set threads=1 \
      --set tile_size=8
    stop_server
    ;;
  *) fail "unknown case $case_name" ;;
esac
