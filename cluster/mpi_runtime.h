#pragma once
/// MPI for the life of one `tessera render --mpi` or `serve --mpi`:
/// initialised with the thread level the caller needs and finalised when it
/// goes out of scope.
#include <functional>

namespace tessera::cluster {

/// Which threads call MPI: only the one that made the MpiRuntime (a render),
/// or one at a time any thread (the server's render thread, beside the main
/// thread that makes and ends the runtime).
enum class MpiThreads { Funneled, Serialized };

class MpiRuntime {
 public:
  /// Throws std::runtime_error when the library offers less than `threads` asks.
  explicit MpiRuntime(MpiThreads threads = MpiThreads::Funneled);
  ~MpiRuntime();
  MpiRuntime(const MpiRuntime&) = delete;
  MpiRuntime& operator=(const MpiRuntime&) = delete;

  [[nodiscard]] int rank() const { return rank_; }
  [[nodiscard]] int size() const { return size_; }
  [[nodiscard]] bool root() const { return rank_ == 0; }
  /// Ends every rank of the job with `code` (a fault: the others would wait forever).
  [[noreturn]] void abort(int code) const;

 private:
  int rank_ = 0;
  int size_ = 1;
};

/// Runs `body` and returns what it returns; an exception on any rank is
/// printed as one line naming the rank and aborts the whole job, with exit
/// code 2 for bad input and 1 otherwise, so no rank waits on a dead one.
int run_on_every_rank(const MpiRuntime& mpi, const std::function<int()>& body);

}  // namespace tessera::cluster
