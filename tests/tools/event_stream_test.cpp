// Server-Sent Events parsing: events split anywhere across reads, CRLF and
// LF, multi-line data, comments, and the standard's defaults.
#include "tools/event_stream.h"

#include <gtest/gtest.h>

namespace tessera::cli {
namespace {

std::vector<ServerEvent> feed_in_pieces(const std::string& text, size_t piece) {
  EventStreamParser p;
  std::vector<ServerEvent> all;
  for (size_t i = 0; i < text.size(); i += piece) {
    const std::string part = text.substr(i, piece);
    for (ServerEvent& e : p.feed(part.data(), part.size())) all.push_back(std::move(e));
  }
  return all;
}

TEST(EventStream, EventsComeOutWholeHoweverTheBytesArrive) {
  const std::string text =
      ": a comment\n"
      "event: state\ndata: {\"state\": \"queued\"}\n\n"
      "event: progress\r\ndata: {\"progress\":\r\ndata: 0.5}\r\n\r\n"
      "data: plain\n\n"
      "event: nothing\n\n"
      "event: pass\ndata: {\"spp\": 4}\n";  // unfinished: no blank line yet
  for (size_t piece : {1u, 2u, 7u, 1000u}) {
    const std::vector<ServerEvent> ev = feed_in_pieces(text, piece);
    ASSERT_EQ(ev.size(), 3u) << piece;
    EXPECT_EQ(ev[0].event, "state");
    EXPECT_EQ(ev[0].data, "{\"state\": \"queued\"}");
    EXPECT_EQ(ev[1].event, "progress");
    EXPECT_EQ(ev[1].data, "{\"progress\":\n0.5}");
    EXPECT_EQ(ev[2].event, "message");  // no event: line
    EXPECT_EQ(ev[2].data, "plain");
  }
}

TEST(EventStream, TheEventAfterAnEndedOneStartsFresh) {
  EventStreamParser p;
  const std::string a = "event: state\ndata: 1\n\ndata: 2\n\n";
  const std::vector<ServerEvent> ev = p.feed(a.data(), a.size());
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[1].event, "message");
  EXPECT_EQ(ev[1].data, "2");
}

}  // namespace
}  // namespace tessera::cli
