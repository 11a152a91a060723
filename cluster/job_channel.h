#pragma once
/// The jobs of `tessera serve --mpi`, between frames: rank 0 sends a job's
/// request to every other rank; each loads it as rank 0 did and answers
/// with its frame hash (frame_hash.h) or why it could not; rank 0 then
/// tells them all to render the frame (render_frame, mpi_frame.h) or to
/// skip it, and at shutdown lets them go. The request is opaque bytes here
/// (the server's JSON body), so every rank goes through the same loader.
#include "cluster/mpi_runtime.h"

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

namespace tessera::cluster {

/// The ranks answered, and not all with rank 0's frame: the job cannot be
/// rendered across them, though the ranks are fine for the next one.
struct JobRefused : std::runtime_error {
  using std::runtime_error::runtime_error;
};
/// A rank did not answer in time: it hangs or has died, and no later frame
/// can count on it.
struct RankSilent : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Rank 0's side.
class JobSender {
 public:
  JobSender(const MpiRuntime& mpi, double rank_timeout_s) : mpi_(mpi), rank_timeout_s_(rank_timeout_s) {}

  /// Sends `request` to every other rank and waits for all their answers.
  /// When every rank loaded the frame `hash` names, tells them to render it;
  /// otherwise tells them to skip it and throws JobRefused naming the first
  /// rank that could not load it or loaded another frame. RankSilent when a
  /// rank does not answer within the timeout.
  void start(const std::string& request, uint64_t hash);
  /// Lets every other rank leave its loop (receive_job() returns nothing).
  void quit();

 private:
  const MpiRuntime& mpi_;
  double rank_timeout_s_;
};

/// A worker's side: the next job's request, or nothing once rank 0 lets the ranks go.
[[nodiscard]] std::optional<std::string> receive_job();
/// Answers the job received last: this rank's frame `hash`, or (non-empty
/// `error`) why it could not load it. Returns whether rank 0 says render.
[[nodiscard]] bool answer_job(uint64_t hash, const std::string& error);

}  // namespace tessera::cluster
