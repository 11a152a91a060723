#include "cluster/distributed_pass.h"

#include "cluster/mpi_wire.h"
#include "cluster/tile_state.h"
#include "scheduler/thread_slot.h"

#include <tbb/parallel_for.h>

#include <atomic>
#include <chrono>
#include <exception>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

namespace tessera::cluster {

DistributedPasses::DistributedPasses(const MpiRuntime& mpi, ArenaPool& pool, const RenderConfig& cfg,
                                     double rank_timeout_s)
    : mpi_(mpi),
      pool_(pool),
      cfg_(cfg),
      asked_(size_t(mpi.size()), 0),
      in_flight_(size_t(mpi.size())),
      heard_(size_t(mpi.size()), Clock::now()),
      rank_timeout_s_(rank_timeout_s),
      stats_(mpi.size()) {}

void DistributedPasses::check_ranks_answer() const {
  const Clock::time_point now = Clock::now();
  for (int r = 1; r < mpi_.size(); ++r) {
    const double silent = std::chrono::duration<double>(now - heard_[size_t(r)]).count();
    if (!in_flight_[size_t(r)].empty() && silent > rank_timeout_s_)
      throw std::runtime_error("rank " + std::to_string(r) + " has held tile " +
                               std::to_string(in_flight_[size_t(r)].front()) + " for " + std::to_string(int(silent)) +
                               " s without an answer (past --mpi-timeout " + std::to_string(rank_timeout_s_) +
                               " s): it hangs or has died");
  }
}

ScheduleResult DistributedPasses::run(RenderSession& session, const PassWork& w) {
  Film& film = session.film();
  const std::vector<Tile>& tiles = session.tiles();
  const size_t n = tiles.size();
  const int threads = session.threads();
  // Every pixel goes on from its own next sample (render_tile with counts):
  // the same values add_samples' uniform pass computes, since each sample is
  // a function of (seed, pixel, sample index) alone.
  if (w.plan.has_counts()) {
    if (cfg_.adaptive.enabled()) film.keep_spp_channel(true);
    counts_ = w.plan.per_pixel.counts;
  } else {
    counts_.assign(film.samples_taken().size(), uint32_t(w.plan.uniform));
  }

  ScheduleResult res;
  res.tiles.resize(n);
  std::vector<ThreadSlot> slots(static_cast<size_t>(threads));
  std::atomic<size_t> next{0}, done{0}, cut{0};
  std::atomic<bool> failed{false};
  const auto cancelled = [&] { return (w.cancel && w.cancel->is_cancelled()) || failed.load(); };
  // The next tile any rank may start, or none: the queue is empty, the pass
  // is cancelled, or the time gate shuts the rest out (counted as cut).
  const auto take = [&]() -> std::optional<size_t> {
    for (;;) {
      if (cancelled()) return std::nullopt;
      const size_t i = next.fetch_add(1, std::memory_order_relaxed);
      if (i >= n) return std::nullopt;
      if (w.closed && w.closed()) {
        cut.fetch_add(1, std::memory_order_relaxed);
        if (w.progress) w.progress(done.fetch_add(1) + 1, n);
        continue;
      }
      return i;
    }
  };
  const auto finished = [&](size_t i) {
    if (w.tile_done) w.tile_done(tiles[i], film);
    if (w.progress) w.progress(done.fetch_add(1) + 1, n);
  };

  const auto t0 = Clock::now();
  std::exception_ptr local_error;
  std::thread local([&] {
    try {
      tbb::task_arena& arena = pool_.get(threads);
      arena.execute([&] {
        tbb::parallel_for(
            tbb::blocked_range<int>(0, threads, 1),
            [&](const tbb::blocked_range<int>&) {
              ThreadSlot& ts = slots[size_t(tbb::this_task_arena::current_thread_index())];
              while (const std::optional<size_t> i = take()) {
                const auto s = Clock::now();
                const double cpu0 = thread_cpu_seconds();
                TraceCounters tc;
                session.integrator().render_tile(tiles[*i], film, tc, counts_.data());
                const double dt = std::chrono::duration<double>(Clock::now() - s).count();
                res.tiles[*i] = {tbb::this_task_arena::current_thread_index(), dt, thread_cpu_seconds() - cpu0,
                                 tc.rays()};
                ts.counters += tc;
                ts.busy += dt;
                ts.tiles++;
                finished(*i);
              }
            },
            tbb::simple_partitioner());
      });
    } catch (...) {
      local_error = std::current_exception();
      failed.store(true);
    }
  });

  // Serve the other ranks until the queue is empty and every tile sent out is back.
  TraceCounters remote;
  size_t outstanding = 0;
  bool exhausted = false;
  PollBackoff backoff;
  try {
    for (;;) {
      while (!exhausted && !idle_.empty()) {
        const std::optional<size_t> i = take();
        if (!i) {
          exhausted = true;
          break;
        }
        const int r = idle_.front();
        idle_.pop_front();
        asked_[size_t(r)]--;
        const Tile& t = tiles[*i];
        std::vector<std::byte> msg;
        append_struct(msg, WorkHeader{uint32_t(*i), t.x0, t.y0, t.x1, t.y1});
        pack_pixels(film, t, counts_.data(), msg);
        stats_.bytes_sent += msg.size();
        sends_.post(r, kWork, std::move(msg));
        if (in_flight_[size_t(r)].empty()) heard_[size_t(r)] = Clock::now();
        in_flight_[size_t(r)].push_back(uint32_t(*i));
        ++outstanding;
      }
      sends_.reap();
      if (next.load(std::memory_order_relaxed) >= n || cancelled()) exhausted = true;
      if (exhausted && outstanding == 0) break;
      MPI_Status st;
      if (!message_waiting(MPI_ANY_SOURCE, st)) {
        check_ranks_answer();
        backoff.sleep();
        continue;
      }
      backoff.reset();
      const int r = st.MPI_SOURCE;
      heard_[size_t(r)] = Clock::now();
      const std::vector<std::byte> msg = receive_bytes(st);
      if (st.MPI_TAG == kResult) {
        const ResultHeader h = read_struct<ResultHeader>(msg);
        std::deque<uint32_t>& held = in_flight_[size_t(r)];
        if (held.empty() || h.tile != held.front())
          throw std::runtime_error("rank " + std::to_string(r) + " sent back tile " + std::to_string(h.tile) +
                                   ", not the one it was given");
        const Tile& t = tiles[h.tile];
        unpack_pixels(film, t, nullptr, msg.data() + sizeof h, msg.size() - sizeof h);
        res.tiles[h.tile] = {-1, h.seconds, h.cpu_seconds, h.counters.rays()};
        remote += h.counters;
        stats_.bytes_sent += msg.size();
        stats_.rank_tiles[size_t(r)]++;
        stats_.tiles_sent++;
        stats_.rank_busy_seconds[size_t(r)] += h.seconds * double(threads);
        held.pop_front();
        --outstanding;
        finished(h.tile);
      } else if (st.MPI_TAG != kRequest) {
        throw std::runtime_error("unexpected MPI message (tag " + std::to_string(st.MPI_TAG) + ") from rank " +
                                 std::to_string(r));
      }
      idle_.push_back(r);
      asked_[size_t(r)]++;
    }
  } catch (...) {
    failed.store(true);
    local.join();
    throw;
  }
  local.join();
  if (local_error) std::rethrow_exception(local_error);
  sends_.drain();  // every tile came back, so every send was received

  res.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  wall_seconds_ += res.seconds;
  res.cancelled = w.cancel && w.cancel->is_cancelled();
  res.tiles_cut = cut.load();
  res.counters = remote;
  for (const ThreadSlot& ts : slots) {
    res.counters += ts.counters;
    res.thread_busy_seconds.push_back(ts.busy);
    res.thread_tiles.push_back(ts.tiles);
    res.threads_used += ts.tiles > 0;
    stats_.rank_tiles[0] += ts.tiles;
    stats_.rank_busy_seconds[0] += ts.busy;
  }
  return res;
}

void DistributedPasses::stop_workers() {
  // A rank whose first requests have not arrived yet (its build was slower
  // than the whole frame) is waited for, so that no message is left unread.
  const Clock::time_point deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(rank_timeout_s_));
  for (int r = 1; r < mpi_.size(); ++r) {
    while (asked_[size_t(r)] < kTilesInFlight) {
      MPI_Status st;
      for (PollBackoff backoff; !message_waiting(r, st); backoff.sleep())
        if (Clock::now() > deadline)
          throw std::runtime_error("rank " + std::to_string(r) + " has not asked for work past --mpi-timeout " +
                                   std::to_string(rank_timeout_s_) + " s: it hangs or has died");
      (void)receive_bytes(st);
      if (st.MPI_TAG != kRequest)
        throw std::runtime_error("unexpected MPI message (tag " + std::to_string(st.MPI_TAG) + ") from rank " +
                                 std::to_string(r));
      asked_[size_t(r)]++;
    }
    send_empty(r, kStop);
  }
  idle_.clear();
}

bool DistributedPasses::tiles_held() const {
  for (const std::deque<uint32_t>& held : in_flight_)
    if (!held.empty()) return true;
  return false;
}

ClusterStats DistributedPasses::stats(int threads) const {
  ClusterStats s = stats_;
  s.finish(threads, wall_seconds_);
  return s;
}

}  // namespace tessera::cluster
