// `tessera jobs` against a stand-in server answering GET /v1/jobs as the API
// describes it: the query it sends, and the table it prints.
#include "support/cli_run.h"
#include "support/stand_in_server.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <filesystem>
#include <mutex>

namespace tessera::test {
namespace {

namespace fs = std::filesystem;

nlohmann::json listing() {
  const nlohmann::json running = {{"id", "j00000000000000000000000000000002"},
                                  {"state", "running"},
                                  {"progress", 0.456},
                                  {"scene", "cornell-bunny"},
                                  {"width", 256},
                                  {"height", 128},
                                  {"priority", 5},
                                  {"created_at", 1.0e9},
                                  {"stats", nullptr}};
  // An older server's status: no width, priority or created_at; the size
  // comes from the stats' config.
  const nlohmann::json done = {{"id", "j1"}, {"state", "done"}, {"progress", 1.0}, {"scene", "inline glTF"},
                               {"stats", {{"config", {{"width", 16}, {"height", 16}}}}}};
  return {{"jobs", {running, done}}, {"next", "c123"}};
}

TEST(JobsCli, PrintsTheListingAsATableAndPassesTheFilters) {
  StandInServer s;
  std::mutex mu;
  std::string query;
  s.server().Get("/v1/jobs", [&](const httplib::Request& req, httplib::Response& res) {
    {
      std::lock_guard lock(mu);
      query = "state=" + req.get_param_value("state") + " limit=" + req.get_param_value("limit") +
              " batch=" + req.get_param_value("batch");
    }
    res.set_content(listing().dump(), "application/json");
  });
  const fs::path dir = fs::temp_directory_path() / ("tessera-jobs-cli-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const CliOutcome r = run_tessera_logged(dir, "jobs --state running --limit 2 --batch b7 --server " + s.url(), "TZ=UTC ");
  fs::remove_all(dir);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  {
    std::lock_guard lock(mu);
    EXPECT_EQ(query, "state=running limit=2 batch=b7");
  }
  const std::string want =
      "id                                 state    progress  scene          size     priority  created\n"
      "j00000000000000000000000000000002  running  45%       cornell-bunny  256×128  5         2001-09-09 01:46:40\n"
      "j1                                 done     100%      inline glTF    16×16    –         –\n"
      "(more than 2: raise --limit to see older ones)\n";
  EXPECT_EQ(r.out, want);
}

}  // namespace
}  // namespace tessera::test
