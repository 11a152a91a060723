// --server and TESSERA_SERVER: which URLs name a server, and which one wins.
#include "tools/server_url.h"

#include "tools/cli_common.h"

#include <gtest/gtest.h>

#include <cstdlib>

namespace tessera::cli {
namespace {

TEST(ServerUrl, HostsPortsAndSchemes) {
  ServerUrl u = parse_server_url("http://127.0.0.1:8080", "--server");
  EXPECT_EQ(u.host, "127.0.0.1");
  EXPECT_EQ(u.port, 8080);
  EXPECT_EQ(u.text(), "http://127.0.0.1:8080");
  u = parse_server_url("http://render-farm.local/", "--server");
  EXPECT_EQ(u.port, 80);
  EXPECT_EQ(u.text(), "http://render-farm.local:80");
  u = parse_server_url("https://[::1]:9000", "--server");
  EXPECT_EQ(u.host, "::1");
  EXPECT_EQ(u.text(), "https://[::1]:9000");
  EXPECT_EQ(parse_server_url("https://farm", "--server").port, 443);
}

TEST(ServerUrl, AnythingElseIsAUsageErrorNamingWhereItCameFrom) {
  for (const char* bad : {"127.0.0.1:8080", "ftp://x", "http://", "http://x:99999", "http://x:8080/api", "http://a b"}) {
    try {
      (void)parse_server_url(bad, "TESSERA_SERVER");
      ADD_FAILURE() << bad;
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find("TESSERA_SERVER"), std::string::npos) << e.what();
    }
  }
}

TEST(ServerUrl, TheFlagBeatsTheEnvironmentWhichBeatsTheDefault) {
  ::unsetenv("TESSERA_SERVER");
  EXPECT_EQ(choose_server("").text(), "http://127.0.0.1:8080");
  ::setenv("TESSERA_SERVER", "http://farm:9", 1);
  EXPECT_EQ(choose_server("").text(), "http://farm:9");
  EXPECT_EQ(choose_server("http://other:7").text(), "http://other:7");
  ::unsetenv("TESSERA_SERVER");
}

}  // namespace
}  // namespace tessera::cli
