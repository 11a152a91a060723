#include "cluster/mpi_runtime.h"

#include "core/input_error.h"

#include <mpi.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>

namespace tessera::cluster {

MpiRuntime::MpiRuntime(MpiThreads threads) {
  const int wanted = threads == MpiThreads::Funneled ? MPI_THREAD_FUNNELED : MPI_THREAD_SERIALIZED;
  int provided = MPI_THREAD_SINGLE;
  MPI_Init_thread(nullptr, nullptr, wanted, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  if (provided < wanted) {
    MPI_Finalize();
    throw std::runtime_error("--mpi: the MPI library offers thread level " + std::to_string(provided) + ", below " +
                             (threads == MpiThreads::Funneled ? "MPI_THREAD_FUNNELED" : "MPI_THREAD_SERIALIZED") +
                             ", which render threads beside the thread that calls MPI need");
  }
}

MpiRuntime::~MpiRuntime() { MPI_Finalize(); }

void MpiRuntime::abort(int code) const {
  std::fflush(stdout);
  std::fflush(stderr);
  MPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code);  // MPI_Abort does not return; this keeps [[noreturn]] true if it ever did
}

int run_on_every_rank(const MpiRuntime& mpi, const std::function<int()>& body) {
  int code = 1;
  std::string what;
  try {
    return body();
  } catch (const InputError& e) {
    code = 2;
    what = e.what();
  } catch (const std::exception& e) {
    what = std::string("error: ") + e.what();
  }
  std::fprintf(stderr, "tessera: rank %d of %d: %s\n", mpi.rank(), mpi.size(), what.c_str());
  mpi.abort(code);
}

}  // namespace tessera::cluster
