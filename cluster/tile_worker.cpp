#include "cluster/tile_worker.h"

#include "cluster/mpi_wire.h"
#include "cluster/tile_state.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <time.h>

#include <chrono>
#include <stdexcept>
#include <string>

namespace tessera::cluster {
namespace {

double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

}  // namespace

void serve_tiles(ArenaPool& pool, RenderSession& session) {
  Film& film = session.film();
  const int threads = session.threads();
  tbb::task_arena& arena = pool.get(threads);
  std::vector<uint32_t> counts(film.samples_taken().size(), 0);
  for (int k = 0; k < kTilesInFlight; ++k) send_empty(0, kRequest);
  SendQueue sends;
  for (;;) {
    const MPI_Status st = wait_for_message(0);
    const std::vector<std::byte> msg = receive_bytes(st);
    if (st.MPI_TAG == kStop) {
      sends.drain();
      return;
    }
    if (st.MPI_TAG != kWork) throw std::runtime_error("unexpected MPI message (tag " + std::to_string(st.MPI_TAG) + ")");
    const WorkHeader h = read_struct<WorkHeader>(msg);
    const Tile tile{h.x0, h.y0, h.x1, h.y1};
    unpack_pixels(film, tile, counts.data(), msg.data() + sizeof h, msg.size() - sizeof h);

    const auto t0 = std::chrono::steady_clock::now();
    const double cpu0 = process_cpu_seconds();
    tbb::enumerable_thread_specific<TraceCounters> counters;
    if (threads == 1) {
      session.integrator().render_tile(tile, film, counters.local(), counts.data());
    } else {
      arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<int>(tile.y0, tile.y1, 1), [&](const tbb::blocked_range<int>& rows) {
          const Tile part{tile.x0, rows.begin(), tile.x1, rows.end()};
          session.integrator().render_tile(part, film, counters.local(), counts.data());
        });
      });
    }
    ResultHeader r;
    r.tile = h.tile;
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.cpu_seconds = process_cpu_seconds() - cpu0;
    for (const TraceCounters& c : counters) r.counters += c;
    std::vector<std::byte> out;
    append_struct(out, r);
    pack_pixels(film, tile, nullptr, out);
    sends.reap();
    sends.post(0, kResult, std::move(out));
  }
}

}  // namespace tessera::cluster
