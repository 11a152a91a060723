#include "cluster/mpi_wire.h"

#include <chrono>
#include <stdexcept>
#include <thread>

namespace tessera::cluster {

bool message_waiting(int source, MPI_Status& status) {
  int flag = 0;
  MPI_Iprobe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
  return flag != 0;
}

void PollBackoff::sleep() {
  std::this_thread::sleep_for(std::chrono::microseconds(us_));
  us_ = us_ * 2 > max_us_ ? max_us_ : us_ * 2;
}

MPI_Status wait_for_message(int source, int max_sleep_us) {
  MPI_Status status;
  PollBackoff backoff(max_sleep_us);
  while (!message_waiting(source, status)) backoff.sleep();
  return status;
}

std::vector<std::byte> receive_bytes(const MPI_Status& status) {
  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  if (count < 0) throw std::runtime_error("MPI message of unknown size");
  std::vector<std::byte> bytes(static_cast<size_t>(count));
  MPI_Recv(bytes.data(), count, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return bytes;
}

void SendQueue::post(int dest, Tag tag, std::vector<std::byte> bytes) {
  if (bytes.size() > size_t(INT32_MAX)) throw std::runtime_error("MPI message over 2 GiB (a smaller tile_size fits)");
  pending_.push_back({MPI_REQUEST_NULL, std::move(bytes)});
  Pending& p = pending_.back();
  MPI_Isend(p.bytes.data(), int(p.bytes.size()), MPI_BYTE, dest, tag, MPI_COMM_WORLD, &p.request);
}

void SendQueue::reap() {
  while (!pending_.empty()) {
    int done = 0;
    MPI_Test(&pending_.front().request, &done, MPI_STATUS_IGNORE);
    if (!done) return;
    pending_.pop_front();
  }
}

void SendQueue::drain() {
  for (Pending& p : pending_) MPI_Wait(&p.request, MPI_STATUS_IGNORE);
  pending_.clear();
}

void send_empty(int dest, Tag tag) { MPI_Send(nullptr, 0, MPI_BYTE, dest, tag, MPI_COMM_WORLD); }

}  // namespace tessera::cluster
