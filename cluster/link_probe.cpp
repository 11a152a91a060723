#include "cluster/link_probe.h"

#include <mpi.h>

#include <algorithm>
#include <vector>

namespace tessera::cluster {
namespace {

constexpr int kTag = 100;  // apart from mpi_wire.h's tags: no other message is in flight during the probe
constexpr int kEmptyTrips = 8, kLargeTrips = 3;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

/// Half the round trip of `bytes` to `peer` and back, `trips` times (blocking: a few milliseconds).
std::vector<double> ping(int peer, std::vector<char>& buf, int bytes, int trips) {
  std::vector<double> half;
  for (int i = 0; i < trips; ++i) {
    const double t0 = MPI_Wtime();
    MPI_Send(buf.data(), bytes, MPI_CHAR, peer, kTag, MPI_COMM_WORLD);
    MPI_Recv(buf.data(), bytes, MPI_CHAR, peer, kTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    half.push_back(0.5 * (MPI_Wtime() - t0));
  }
  return half;
}

void echo(std::vector<char>& buf, int bytes, int trips) {
  for (int i = 0; i < trips; ++i) {
    MPI_Recv(buf.data(), bytes, MPI_CHAR, 0, kTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    MPI_Send(buf.data(), bytes, MPI_CHAR, 0, kTag, MPI_COMM_WORLD);
  }
}

}  // namespace

LinkFigures probe_links(const MpiRuntime& mpi) {
  LinkFigures f;
  if (mpi.size() == 1) return f;
  std::vector<char> buf(size_t(LinkFigures::kProbeBytes), 0);
  if (!mpi.root()) {
    echo(buf, 0, kEmptyTrips);
    echo(buf, LinkFigures::kProbeBytes, kLargeTrips);
    return f;
  }
  std::vector<double> latency, bandwidth;
  for (int r = 1; r < mpi.size(); ++r) {
    const double lat = median(ping(r, buf, 0, kEmptyTrips));
    const double big = median(ping(r, buf, LinkFigures::kProbeBytes, kLargeTrips));
    latency.push_back(lat);
    bandwidth.push_back(double(LinkFigures::kProbeBytes) / std::max(1e-9, big - lat));
  }
  f.latency_s = median(latency);
  f.bytes_per_s = median(bandwidth);
  return f;
}

}  // namespace tessera::cluster
