#pragma once
/// Noticing that the client of a waiting request has gone away, so its
/// render can be cancelled. cpp-httplib 0.11.4 has no
/// Request::is_connection_closed and does not hand the socket to handlers,
/// so the socket is found by its addresses: among the process's open
/// sockets, the one whose local and peer address and port are the
/// request's. The handler's connection stays open while the handler runs,
/// so the descriptor found cannot be closed or reused meanwhile.
#include <optional>
#include <string>

namespace tessera::server {

class PeerWatch {
 public:
  /// The socket of the connection from remote_addr:remote_port to
  /// local_addr:local_port; nullopt if none matches.
  [[nodiscard]] static std::optional<PeerWatch> find(const std::string& remote_addr, int remote_port,
                                                     const std::string& local_addr, int local_port);

  /// True once the peer closed or reset the connection. Bytes waiting to be
  /// read (a pipelined request) do not count as closed.
  [[nodiscard]] bool peer_closed() const;
  [[nodiscard]] int fd() const { return fd_; }

 private:
  explicit PeerWatch(int fd) : fd_(fd) {}
  int fd_;
};

}  // namespace tessera::server
