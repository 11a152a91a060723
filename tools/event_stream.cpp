#include "tools/event_stream.h"

namespace tessera::cli {

std::vector<ServerEvent> EventStreamParser::feed(const char* data, size_t size) {
  std::vector<ServerEvent> out;
  partial_.append(data, size);
  size_t start = 0;
  for (size_t nl; (nl = partial_.find('\n', start)) != std::string::npos; start = nl + 1) {
    size_t end = nl;
    if (end > start && partial_[end - 1] == '\r') --end;
    line(partial_.substr(start, end - start), out);
  }
  partial_.erase(0, start);
  return out;
}

void EventStreamParser::line(const std::string& text, std::vector<ServerEvent>& out) {
  if (text.empty()) {  // the event is complete; one without data is dropped, as the standard says
    if (has_data_) out.push_back(std::move(current_));
    current_ = ServerEvent();
    has_data_ = false;
    return;
  }
  if (text[0] == ':') return;
  const size_t colon = text.find(':');
  const std::string field = text.substr(0, colon);
  std::string value = colon == std::string::npos ? "" : text.substr(colon + 1);
  if (!value.empty() && value[0] == ' ') value.erase(0, 1);
  if (field == "event") {
    current_.event = value;
  } else if (field == "data") {
    if (has_data_) current_.data += '\n';
    current_.data += value;
    has_data_ = true;
  }
}

}  // namespace tessera::cli
