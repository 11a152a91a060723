#include "cluster/job_channel.h"

#include "cluster/mpi_wire.h"
#include "cluster/tile_state.h"

#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <vector>

namespace tessera::cluster {
namespace {

std::vector<std::byte> to_bytes(const std::string& s) {
  const auto* p = reinterpret_cast<const std::byte*>(s.data());
  return {p, p + s.size()};
}

std::string to_string(const std::byte* p, size_t n) { return {reinterpret_cast<const char*>(p), n}; }

}  // namespace

void JobSender::start(const std::string& request, uint64_t hash) {
  const int n = mpi_.size();
  SendQueue sends;
  for (int r = 1; r < n; ++r) sends.post(r, kJob, to_bytes(request));

  // Every rank's answer, in whatever order they come.
  std::vector<bool> answered(size_t(n), false);
  std::vector<uint64_t> hashes(size_t(n), 0);
  std::vector<std::string> errors(static_cast<size_t>(n));
  using Clock = std::chrono::steady_clock;
  const Clock::time_point deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(rank_timeout_s_));
  PollBackoff backoff;
  for (int left = n - 1; left > 0;) {
    MPI_Status st;
    if (!message_waiting(MPI_ANY_SOURCE, st)) {
      sends.reap();
      if (Clock::now() > deadline) {
        for (int r = 1; r < n; ++r)
          if (!answered[size_t(r)])
            throw RankSilent("rank " + std::to_string(r) + " has not answered a job in " +
                             std::to_string(int(rank_timeout_s_)) + " s (--mpi-timeout): it hangs or has died");
      }
      backoff.sleep();
      continue;
    }
    backoff.reset();
    const int r = st.MPI_SOURCE;
    const std::vector<std::byte> msg = receive_bytes(st);
    if (st.MPI_TAG != kReady || answered[size_t(r)])
      throw RankSilent("unexpected MPI message (tag " + std::to_string(st.MPI_TAG) + ") from rank " +
                       std::to_string(r) + " between frames");
    hashes[size_t(r)] = read_struct<uint64_t>(msg);
    errors[size_t(r)] = to_string(msg.data() + sizeof(uint64_t), msg.size() - sizeof(uint64_t));
    answered[size_t(r)] = true;
    --left;
  }
  sends.drain();  // every rank answered, so every request was received

  std::string refusal;
  for (int r = 1; r < n && refusal.empty(); ++r) {
    if (!errors[size_t(r)].empty()) {
      refusal = "rank " + std::to_string(r) + " of " + std::to_string(n) + " cannot load the job: " + errors[size_t(r)];
    } else if (hashes[size_t(r)] != hash) {
      char h[80];
      std::snprintf(h, sizeof h, " (frame hash %016" PRIx64 " against %016" PRIx64 ")", hashes[size_t(r)], hash);
      refusal = "rank " + std::to_string(r) + "'s scene, config or build differs from rank 0's" + std::string(h) +
                "; every rank must run the same build on the same scene files";
    }
  }
  for (int r = 1; r < n; ++r) send_empty(r, refusal.empty() ? kGo : kSkip);
  if (!refusal.empty()) throw JobRefused(refusal);
}

void JobSender::quit() {
  for (int r = 1; r < mpi_.size(); ++r) send_empty(r, kQuit);
}

std::optional<std::string> receive_job() {
  const MPI_Status st = wait_for_message(0, PollBackoff::kIdleSleepUs);
  const std::vector<std::byte> msg = receive_bytes(st);
  if (st.MPI_TAG == kQuit) return std::nullopt;
  if (st.MPI_TAG != kJob)
    throw std::runtime_error("unexpected MPI message (tag " + std::to_string(st.MPI_TAG) + ") waiting for a job");
  return to_string(msg.data(), msg.size());
}

bool answer_job(uint64_t hash, const std::string& error) {
  std::vector<std::byte> msg;
  append_struct(msg, hash);
  const std::vector<std::byte> text = to_bytes(error);
  msg.insert(msg.end(), text.begin(), text.end());
  MPI_Send(msg.data(), int(msg.size()), MPI_BYTE, 0, kReady, MPI_COMM_WORLD);
  const MPI_Status st = wait_for_message(0);
  (void)receive_bytes(st);
  if (st.MPI_TAG != kGo && st.MPI_TAG != kSkip)
    throw std::runtime_error("unexpected MPI message (tag " + std::to_string(st.MPI_TAG) + ") waiting for go or skip");
  return st.MPI_TAG == kGo;
}

}  // namespace tessera::cluster
