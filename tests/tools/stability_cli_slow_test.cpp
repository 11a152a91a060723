// `tessera stability` end to end (the real binary, handing over to
// tessera-lab): exit code 0, the markdown table on stdout with every case
// passing, a closing count that matches it, and the cases the README's table
// lists (less the ones only --slow runs). The full run takes about half a
// minute and the command has no option that runs fewer cases, hence the
// "slow" label; each case is also a fast test of its own in tests/lab/.
#include "support/cli_run.h"
#include "support/temp_dir.h"
#include "support/test_scenes.h"

#include <gtest/gtest.h>

#include <set>
#include <sstream>

namespace tessera {
namespace {

/// The first cell of each row of a markdown table `| case | ... |` in `text`,
/// from the row after the header that starts with "| case |".
std::vector<std::string> case_names(const std::string& text, const std::string& header = "| case |") {
  std::vector<std::string> names;
  std::istringstream in(text.substr(std::min(text.size(), text.find(header))));
  std::string line;
  std::getline(in, line);  // header
  std::getline(in, line);  // | --- | ...
  while (std::getline(in, line) && line.rfind("| ", 0) == 0) {
    // A cell may hold "\|": the first unescaped " | " ends the name.
    size_t end = 2;
    while ((end = line.find(" | ", end)) != std::string::npos && line[end - 1] == '\\') end += 3;
    names.push_back(line.substr(2, end - 2));
  }
  return names;
}

TEST(StabilityCli, PrintsTheTableWithEveryCasePassingAndExitsZero) {
  test::TempDir logs;
  const test::CliOutcome r =
      test::run_tessera_logged(logs.path(), "stability --scenes " + test::shell_quote(test::source_path("scenes")));
  ASSERT_EQ(r.code, 0) << r.out << "\nstderr:\n" << r.err;
  ASSERT_EQ(r.out.rfind("| case | check | figure | result |\n| --- | --- | --- | --- |\n", 0), 0u) << r.out;
  const std::vector<std::string> names = case_names(r.out);
  ASSERT_GT(names.size(), 40u) << r.out;
  // Every row ends "| pass |", none "**FAIL**".
  EXPECT_EQ(r.out.find("**FAIL**"), std::string::npos) << r.out;
  size_t passes = 0;
  for (size_t at = 0; (at = r.out.find(" | pass |\n", at)) != std::string::npos; ++at) ++passes;
  EXPECT_EQ(passes, names.size());
  const std::string summary = std::to_string(names.size()) + " cases, 0 failed, ";
  EXPECT_NE(r.out.find("\n\n" + summary), std::string::npos) << "no '" << summary << "...' line:\n" << r.out;
  // Progress, one line per case, went to stderr.
  for (const std::string& n : names) EXPECT_NE(r.err.find(" s  " + n + "\n"), std::string::npos) << n;

  // The README's table (from a --slow run) lists the same cases, plus the
  // slow-only ones (Russian roulette at depth 1000, the 8192x8192 image).
  const std::vector<std::string> documented = case_names(test::slurp(test::source_path("README.md")));
  ASSERT_FALSE(documented.empty()) << "the README has no stability table";
  const std::set<std::string> printed(names.begin(), names.end()), listed(documented.begin(), documented.end());
  for (const std::string& n : names) EXPECT_TRUE(listed.count(n)) << "not in the README's table: " << n;
  for (const std::string& n : documented) {
    const bool slow_only = n.find("Russian roulette from depth") != std::string::npos || n.find("8192x8192") != std::string::npos;
    EXPECT_EQ(printed.count(n) == 1, !slow_only) << n;
  }
}

}  // namespace
}  // namespace tessera
