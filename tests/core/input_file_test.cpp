// Files from outside are read only when they are regular files under the
// limit: a FIFO is refused without waiting for a writer, a device or a
// directory says what it is, and a huge file is refused by its size alone.
#include "core/input_error.h"
#include "core/input_file.h"
#include "support/temp_dir.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <future>
#include <unistd.h>

namespace tessera {
namespace {

namespace fs = std::filesystem;

/// The InputError `fn` throws (fails when none).
template <class Fn>
InputError refusal(Fn fn) {
  try {
    fn();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError";
  return InputError(InputError::Kind::Invalid, "", "none");
}

std::string read(const fs::path& p, uint64_t limit = 1000) {
  return read_input_file(p.string(), p.string(), "config file", limit);
}

TEST(InputFile, ARegularFileIsReadWhole) {
  test::TempDir dir;
  std::ofstream(dir / "a.json") << R"({"spp": 4})";
  EXPECT_EQ(read(dir / "a.json"), R"({"spp": 4})");
  EXPECT_EQ(check_input_file((dir / "a.json").string(), "--config", "config file", 10), 10u);
}

TEST(InputFile, AFifoIsRefusedWithoutWaitingForAWriter) {
  test::TempDir dir;
  const fs::path fifo = dir / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  auto reading = std::async(std::launch::async, [&] { return refusal([&] { return read(fifo); }); });
  if (reading.wait_for(std::chrono::seconds(10)) != std::future_status::ready) {
    // Blocked in open(): a writer releases it, so the test ends either way.
    const int fd = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
    ADD_FAILURE() << "reading a FIFO waited for a writer";
    if (fd >= 0) ::close(fd);
  }
  const InputError e = reading.get();
  EXPECT_EQ(e.field(), fifo.string());
  EXPECT_NE(std::string(e.what()).find("is a FIFO, expected a regular file"), std::string::npos) << e.what();
  EXPECT_NE(std::string(refusal([&] { return check_input_file(fifo.string(), "--reference", "reference image", 10); })
                            .what())
                .find("the reference image '" + fifo.string() + "' is a FIFO"),
            std::string::npos);
}

TEST(InputFile, DevicesAndDirectoriesSayWhatTheyAre) {
  test::TempDir dir;
  const InputError dev = refusal([&] { return read("/dev/zero"); });
  EXPECT_EQ(dev.kind(), InputError::Kind::Invalid);
  EXPECT_NE(std::string(dev.what()).find("/dev/zero: the config file is a device, expected a regular file"),
            std::string::npos)
      << dev.what();
  const InputError d = refusal([&] { return read(dir.path()); });
  EXPECT_EQ(d.kind(), InputError::Kind::NotFound) << "no file of that name";
  EXPECT_NE(std::string(d.what()).find("is a directory"), std::string::npos) << d.what();
}

TEST(InputFile, AFileOverTheLimitIsRefusedByItsSize) {
  test::TempDir dir;
  const fs::path big = dir / "big.json";
  std::ofstream(big).close();
  fs::resize_file(big, 1ull << 30);  // sparse: nothing is written
  const auto t0 = std::chrono::steady_clock::now();
  const InputError e = refusal([&] { return read(big, kMaxTextInputBytes); });
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 2.0);
  EXPECT_NE(std::string(e.what()).find("1073741824 bytes, larger than the limit of 16777216"), std::string::npos)
      << e.what();
  std::ofstream(dir / "five") << "12345";
  EXPECT_EQ(read(dir / "five", 5), "12345") << "at the limit it is read";
  EXPECT_THROW((void)read(dir / "five", 4), InputError);
}

TEST(InputFile, AMissingFileIsNotFound) {
  test::TempDir dir;
  const InputError e = refusal([&] { return read(dir / "none.json"); });
  EXPECT_EQ(e.kind(), InputError::Kind::NotFound);
  EXPECT_NE(std::string(e.what()).find("no such config file"), std::string::npos) << e.what();
  const InputError shown =
      refusal([&] { return check_input_file((dir / "x.exr").string(), "--reference", "reference image", 1, "x.exr"); });
  EXPECT_EQ(std::string(shown.what()), "--reference: no such reference image 'x.exr'");
}

}  // namespace
}  // namespace tessera
