#pragma once
/// The messages between rank 0 and the others, and the waits for them.
/// A worker asks (kRequest, or a kResult that asks for more), rank 0 answers
/// with one tile (kWork) or, once the frame is done, kStop. A worker keeps
/// kTilesInFlight requests open, so its next tile is there when it finishes
/// one and the round trip costs it no time. Between the frames of the
/// service (job_channel.h) rank 0 sends a job's request (kJob), each rank
/// answers with its frame hash or why it cannot render it (kReady), and
/// rank 0 says render (kGo) or skip (kSkip), or lets the ranks go (kQuit).
/// One thread of each rank at a time calls these.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <vector>

#include <mpi.h>

namespace tessera::cluster {

enum Tag : int { kRequest = 1, kWork = 2, kResult = 3, kStop = 4, kJob = 5, kReady = 6, kGo = 7, kSkip = 8, kQuit = 9 };
inline constexpr int kTilesInFlight = 2;

/// Waits for the next message from `source` (MPI_ANY_SOURCE: anyone) and
/// returns its envelope without receiving it. Polls with sleeps (PollBackoff)
/// rather than blocking in MPI, whose busy wait would take a core from the
/// render threads of this rank or of a rank sharing the machine.
/// `max_sleep_us` caps the sleep between polls (PollBackoff).
[[nodiscard]] MPI_Status wait_for_message(int source, int max_sleep_us = 1000);

/// The sleep between polls: 50 µs after a message, doubling while none
/// comes, up to 1 ms. Short when messages are frequent; when they are not
/// (one per tile, tens of ms) the waiting thread wakes rarely, since every
/// wake-up takes its core from a render thread for a moment. Between the
/// service's jobs a rank waits with a longer cap (kIdleSleepUs): a job's
/// start waits at most that, and an idle rank costs next to no CPU.
class PollBackoff {
 public:
  explicit PollBackoff(int max_us = kMaxUs) : max_us_(max_us) {}
  void sleep();
  void reset() { us_ = kFirstUs; }
  static constexpr int kFirstUs = 50, kMaxUs = 1000, kIdleSleepUs = 20000;

 private:
  int max_us_;
  int us_ = kFirstUs;
};
/// The envelope of a message already there, if any.
[[nodiscard]] bool message_waiting(int source, MPI_Status& status);

/// Receives the message `status` announced, whole.
[[nodiscard]] std::vector<std::byte> receive_bytes(const MPI_Status& status);
void send_empty(int dest, Tag tag);

/// Sends that do not wait for the receiver (MPI_Isend): a tile's state is
/// larger than MPI's eager limit, and a blocking send would wait until the
/// receiver, busy rendering, next looks for a message.
class SendQueue {
 public:
  SendQueue() = default;
  SendQueue(const SendQueue&) = delete;
  SendQueue& operator=(const SendQueue&) = delete;
  void post(int dest, Tag tag, std::vector<std::byte> bytes);
  /// Frees the sends that have completed.
  void reap();
  /// Waits for every send to complete; due before MPI_Finalize (not in a
  /// destructor: on the way to MPI_Abort it could wait on a dead rank).
  void drain();

 private:
  struct Pending {
    MPI_Request request;
    std::vector<std::byte> bytes;  ///< its buffer, alive until the send completes
  };
  std::deque<Pending> pending_;
};

}  // namespace tessera::cluster
