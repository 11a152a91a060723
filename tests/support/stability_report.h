#pragma once
// Shows a stability case's figure in the test output (stdout) and in the
// test's XML properties (--gtest_output=xml), so a run reports the number,
// not only pass/fail.
#include "lab/stability_cases.h"

#include <gtest/gtest.h>

#include <iostream>

namespace tessera::stability {

inline void report(const Row& row, const std::string& key = "figure") {
  ::testing::Test::RecordProperty(key, row.figure);
  std::cout << "[ figure   ] " << row.name << ": " << row.figure << std::endl;
}

}  // namespace tessera::stability
