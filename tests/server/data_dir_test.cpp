#include "server/data_dir.h"

#include "support/temp_dir.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

namespace tessera::server {
namespace {

TEST(DataDir, SecondHolderIsRefusedNamingTheFirst) {
  test::TempDir dir;
  DataDir first(dir.path());
  try {
    DataDir second(dir.path());
    FAIL() << "two holders of one data directory";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("pid " + std::to_string(::getpid())), std::string::npos) << e.what();
  }
}

TEST(DataDir, LockIsFreedWithItsHolder) {
  test::TempDir dir;
  { DataDir first(dir.path()); }
  EXPECT_NO_THROW(DataDir again(dir.path()));
}

TEST(DataDir, ImagesWrittenWholeAndReadBack) {
  test::TempDir dir;
  DataDir d(dir.path());
  const std::vector<uint8_t> bytes = {1, 2, 3, 4, 5};
  const std::string stored = d.write_image("j1.exr", bytes);
  EXPECT_EQ(stored, "images/j1.exr");
  EXPECT_EQ(d.read_image(stored), bytes);
  EXPECT_FALSE(std::filesystem::exists(dir / "images/j1.exr.tmp"));
  d.remove_image(stored);
  EXPECT_FALSE(std::filesystem::exists(dir / "images/j1.exr"));
}

TEST(DataDir, StoredPathsOutsideImagesAreRefused) {
  test::TempDir dir;
  DataDir d(dir.path());
  std::ofstream(dir / "secret") << "x";
  for (const char* bad : {"images/../secret", "../secret", "/etc/passwd", "images/", "images/.hidden", "secret"})
    EXPECT_THROW((void)d.read_image(bad), StoreError) << bad;
}

TEST(DataDir, FailedWriteLeavesNothingAndSaysWhy) {
  test::TempDir dir;
  DataDir d(dir.path());
  // An images folder that became a file: every write fails (as root too,
  // where permissions would not stop it).
  std::filesystem::remove_all(dir / "images");
  std::ofstream(dir / "images") << "x";
  try {
    (void)d.write_image("j2.exr", std::vector<uint8_t>(100, 7));
    FAIL() << "wrote into a file";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("j2.exr"), std::string::npos) << e.what();
  }
}

TEST(DataDir, AFileIsNoDataDirectory) {
  test::TempDir dir;
  std::ofstream(dir / "plain") << "x";
  try {
    DataDir d(dir / "plain");
    FAIL() << "a file taken for a directory";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("not a directory"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tessera::server
