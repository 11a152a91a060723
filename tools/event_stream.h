#pragma once
/// A text/event-stream (Server-Sent Events) read as it arrives: bytes in,
/// whole events out. Lines end in LF or CRLF; "event:" names the event,
/// "data:" lines join with LF, lines starting ":" are comments; a blank line
/// ends an event. Fields other than these are ignored, as the standard says.
#include <string>
#include <vector>

namespace tessera::cli {

struct ServerEvent {
  std::string event = "message";  ///< the standard's default name
  std::string data;
};

class EventStreamParser {
 public:
  /// Feeds the next bytes; returns the events they completed, in order.
  std::vector<ServerEvent> feed(const char* data, size_t size);

 private:
  void line(const std::string& text, std::vector<ServerEvent>& out);

  std::string partial_;  ///< an unfinished line
  ServerEvent current_;
  bool has_data_ = false;
};

}  // namespace tessera::cli
