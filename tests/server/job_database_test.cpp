#include "server/job_database.h"

#include "support/temp_dir.h"

#include <gtest/gtest.h>

#include <fstream>

namespace tessera::server {
namespace {

JobRow row(const std::string& id, int64_t seq, const std::string& scene) {
  JobRow r;
  r.id = id;
  r.seq = seq;
  r.state = "queued";
  r.scene = scene;
  r.config = R"({"width":16})";
  r.scene_label = "box";
  r.created_at = 1.7e9 + double(seq);
  return r;
}

int64_t count(const std::string& db_path, const std::string& table) {
  SqliteDb db(db_path);
  Statement s(db, "SELECT count(*) FROM " + table);
  return s.step() ? s.int64(0) : -1;
}

TEST(JobDatabase, RowsReadBackAsWritten) {
  test::TempDir dir;
  const std::string path = (dir / "jobs.db").string();
  {
    JobDatabase db(path);
    JobRow a = row("ja", 1, R"({"name":"box"})");
    a.priority = -7;
    a.max_attempts = 3;
    db.insert({a, row("jb", 2, R"({"name":"box"})")});
    JobUpdate u;
    u.state = "done";
    u.progress = 1.0;
    u.attempts = 1;
    u.started_at = 1.7e9 + 5;
    u.finished_at = 1.7e9 + 6;
    u.stats = R"({"render_seconds":0.5})";
    u.image = "images/ja.exr";
    u.image_bytes = 1234;
    db.update("ja", u);
    db.set_priority("jb", 42);
  }
  JobDatabase db(path);  // reopened: what was committed is there
  const std::vector<JobRow> rows = db.jobs();
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].id, "ja");
  EXPECT_EQ(rows[0].state, "done");
  EXPECT_EQ(rows[0].priority, -7);
  EXPECT_EQ(rows[0].max_attempts, 3);
  EXPECT_EQ(rows[0].attempts, 1);
  EXPECT_EQ(rows[0].image, "images/ja.exr");
  EXPECT_EQ(rows[0].image_bytes, 1234);
  ASSERT_TRUE(rows[0].finished_at);
  EXPECT_DOUBLE_EQ(*rows[0].finished_at, 1.7e9 + 6);
  EXPECT_EQ(rows[0].stats, R"({"render_seconds":0.5})");
  EXPECT_EQ(rows[1].priority, 42);
  EXPECT_EQ(rows[1].scene, R"({"name":"box"})");
  EXPECT_FALSE(rows[1].started_at);
  EXPECT_EQ(db.max_seq(), 2);
}

TEST(JobDatabase, SceneStoredOnceAndForgottenWithItsLastJob) {
  test::TempDir dir;
  const std::string path = (dir / "jobs.db").string();
  JobDatabase db(path);
  const std::string big = R"({"gltf":{"asset":{"version":"2.0"},"extras":")" + std::string(10000, 'x') + R"("}})";
  BatchRow b{"bx", 3, 1.7e9, R"(["j1","j2","j3"])", R"([{"entry":0},{"entry":1},{"entry":2}])"};
  db.insert({row("j1", 1, big), row("j2", 2, big), row("j3", 3, R"({"name":"other"})")}, &b);
  EXPECT_EQ(count(path, "scenes"), 2);
  EXPECT_EQ(count(path, "batches"), 1);
  db.erase({"j1"});
  EXPECT_EQ(count(path, "scenes"), 2);  // j2 still names it
  db.erase({"j2", "j3"});
  EXPECT_EQ(count(path, "scenes"), 0);
  EXPECT_EQ(count(path, "batches"), 0);  // the batch went with its last job
}

TEST(JobDatabase, AnotherSchemaVersionIsRefusedNamingIt) {
  test::TempDir dir;
  const std::string path = (dir / "jobs.db").string();
  { JobDatabase db(path); }
  {
    SqliteDb raw(path);
    raw.exec("PRAGMA user_version=7");
  }
  try {
    JobDatabase db(path);
    FAIL() << "opened a database of schema 7";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("schema version 7"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("newer"), std::string::npos) << e.what();
  }
}

TEST(JobDatabase, AnotherProgramsDatabaseIsRefused) {
  test::TempDir dir;
  const std::string path = (dir / "jobs.db").string();
  {
    SqliteDb raw(path);
    raw.exec("CREATE TABLE t(x)");
  }
  try {
    JobDatabase db(path);
    FAIL() << "opened a database that is not Tessera's";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("not a Tessera job database"), std::string::npos) << e.what();
  }
}

TEST(JobDatabase, GarbageFileIsAClearError) {
  test::TempDir dir;
  const std::string path = (dir / "jobs.db").string();
  std::ofstream(path) << std::string(8192, 'g');
  try {
    JobDatabase db(path);
    FAIL() << "opened a file of garbage";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not a database"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tessera::server
