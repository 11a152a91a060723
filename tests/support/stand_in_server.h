#pragma once
/// A bare cpp-httplib server on a free loopback port, on its own thread,
/// for the client tests: it answers whatever routes a test gives it, so a
/// client can be checked against answers the API describes.
#include <httplib.h>

#include <string>
#include <thread>

namespace tessera::test {

class StandInServer {
 public:
  StandInServer() {
    port_ = srv_.bind_to_any_port("127.0.0.1");
    thread_ = std::thread([this] { srv_.listen_after_bind(); });
  }
  ~StandInServer() {
    srv_.stop();
    thread_.join();
  }
  StandInServer(const StandInServer&) = delete;
  StandInServer& operator=(const StandInServer&) = delete;

  [[nodiscard]] httplib::Server& server() { return srv_; }
  [[nodiscard]] std::string url() const { return "http://127.0.0.1:" + std::to_string(port_); }

 private:
  httplib::Server srv_;
  int port_ = 0;
  std::thread thread_;
};

}  // namespace tessera::test
