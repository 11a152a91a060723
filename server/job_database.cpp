#include "server/job_database.h"

#include "server/content_hash.h"

namespace tessera::server {
namespace {

/// 'TESS': tells Tessera's database from another program's SQLite file.
constexpr int64_t kApplicationId = 0x54455353;

constexpr const char* kSchema = R"sql(
CREATE TABLE scenes(
  hash TEXT PRIMARY KEY,
  body TEXT NOT NULL);
CREATE TABLE jobs(
  id TEXT PRIMARY KEY,
  seq INTEGER NOT NULL UNIQUE,
  batch TEXT,
  priority INTEGER NOT NULL,
  attempts INTEGER NOT NULL,
  max_attempts INTEGER NOT NULL,
  state TEXT NOT NULL,
  progress REAL NOT NULL,
  scene_hash TEXT NOT NULL REFERENCES scenes(hash),
  config TEXT NOT NULL,
  scene_label TEXT NOT NULL,
  created_at REAL NOT NULL,
  started_at REAL,
  finished_at REAL,
  stats TEXT,
  error_code TEXT,
  error_message TEXT,
  image TEXT,
  preview TEXT,
  image_bytes INTEGER NOT NULL DEFAULT 0);
CREATE INDEX jobs_scene ON jobs(scene_hash);
CREATE INDEX jobs_batch ON jobs(batch);
CREATE TABLE batches(
  id TEXT PRIMARY KEY,
  seq INTEGER NOT NULL,
  created_at REAL NOT NULL,
  job_ids TEXT NOT NULL,
  labels TEXT NOT NULL);
)sql";

int64_t pragma_int(SqliteDb& db, const char* name) {
  Statement s(db, std::string("PRAGMA ") + name);
  return s.step() ? s.int64(0) : 0;
}

std::string or_null_text(const Statement& s, int col) { return s.is_null(col) ? std::string() : s.text(col); }

}  // namespace

JobDatabase::JobDatabase(const std::string& path) : db_(path) {
  try {
    // The journal mode reads the file: a file that is not a database fails here.
    db_.exec("PRAGMA journal_mode=WAL");
  } catch (const StoreError& e) {
    throw StoreError(std::string(e.what()) + " (is it a Tessera job database? move it away to start afresh)");
  }
  db_.exec("PRAGMA synchronous=FULL");
  db_.exec("PRAGMA foreign_keys=ON");
  create_or_check_schema();
}

void JobDatabase::create_or_check_schema() {
  const int64_t version = pragma_int(db_, "user_version");
  const int64_t app = pragma_int(db_, "application_id");
  Statement tables(db_, "SELECT count(*) FROM sqlite_master");
  const int64_t n_tables = tables.step() ? tables.int64(0) : 0;
  if (n_tables == 0) {
    Transaction t(db_);
    db_.exec(kSchema);
    db_.exec("PRAGMA application_id=" + std::to_string(kApplicationId));
    db_.exec("PRAGMA user_version=" + std::to_string(kSchemaVersion));
    t.commit();
    return;
  }
  if (app != kApplicationId)
    throw StoreError(db_.path() + ": not a Tessera job database (application_id " + std::to_string(app) +
                     "); give another --data-dir");
  if (version != kSchemaVersion)
    throw StoreError(db_.path() + ": written by a Tessera with job-database schema version " + std::to_string(version) +
                     "; this one reads version " + std::to_string(kSchemaVersion) +
                     (version > kSchemaVersion ? " (a newer Tessera wrote it: run that one, or give another --data-dir)"
                                               : " (no migration from it is known: give another --data-dir)"));
  Statement check(db_, "PRAGMA quick_check");
  if (check.step() && check.text(0) != "ok") throw StoreError(db_.path() + ": the database is damaged: " + check.text(0));
}

void JobDatabase::insert(const std::vector<JobRow>& jobs, const BatchRow* batch) {
  std::lock_guard lock(mu_);
  Transaction t(db_);
  Statement scene(db_, "INSERT OR IGNORE INTO scenes(hash, body) VALUES(?, ?)");
  Statement job(db_,
                "INSERT INTO jobs(id, seq, batch, priority, attempts, max_attempts, state, progress, scene_hash, config,"
                " scene_label, created_at, started_at, finished_at, stats, error_code, error_message, image, preview,"
                " image_bytes) VALUES(?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
  std::string last_scene, last_hash;
  for (const JobRow& j : jobs) {
    if (j.scene != last_scene || last_hash.empty()) {  // a batch usually repeats one scene
      last_scene = j.scene;
      last_hash = sha256_hex(j.scene);
      scene.bind(1, last_hash).bind(2, j.scene).run();
    }
    job.bind(1, j.id).bind(2, j.seq);
    job.bind_text_or_null(3, j.batch);
    job.bind(4, j.priority).bind(5, j.attempts).bind(6, j.max_attempts).bind(7, j.state).bind(8, j.progress);
    job.bind(9, last_hash).bind(10, j.config).bind(11, j.scene_label).bind(12, j.created_at);
    job.bind(13, j.started_at).bind(14, j.finished_at);
    job.bind_text_or_null(15, j.stats).bind_text_or_null(16, j.error_code).bind_text_or_null(17, j.error_message);
    job.bind_text_or_null(18, j.image).bind_text_or_null(19, j.preview).bind(20, j.image_bytes).run();
  }
  if (batch) {
    Statement b(db_, "INSERT INTO batches(id, seq, created_at, job_ids, labels) VALUES(?,?,?,?,?)");
    b.bind(1, batch->id).bind(2, batch->seq).bind(3, batch->created_at).bind(4, batch->job_ids).bind(5, batch->labels).run();
  }
  t.commit();
}

void JobDatabase::update(const std::string& id, const JobUpdate& u) {
  std::lock_guard lock(mu_);
  Statement s(db_,
              "UPDATE jobs SET state=?, progress=?, attempts=?, started_at=?, finished_at=?, stats=?, error_code=?,"
              " error_message=?, image=?, preview=?, image_bytes=? WHERE id=?");
  s.bind(1, u.state).bind(2, u.progress).bind(3, u.attempts).bind(4, u.started_at).bind(5, u.finished_at);
  s.bind_text_or_null(6, u.stats).bind_text_or_null(7, u.error_code).bind_text_or_null(8, u.error_message);
  s.bind_text_or_null(9, u.image).bind_text_or_null(10, u.preview).bind(11, u.image_bytes).bind(12, id).run();
}

void JobDatabase::set_priority(const std::string& id, int priority) {
  std::lock_guard lock(mu_);
  Statement s(db_, "UPDATE jobs SET priority=? WHERE id=?");
  s.bind(1, priority).bind(2, id).run();
}

void JobDatabase::erase(const std::vector<std::string>& ids) {
  if (ids.empty()) return;
  std::lock_guard lock(mu_);
  Transaction t(db_);
  Statement del(db_, "DELETE FROM jobs WHERE id=?");
  for (const std::string& id : ids) del.bind(1, id).run();
  db_.exec("DELETE FROM batches WHERE NOT EXISTS (SELECT 1 FROM jobs WHERE jobs.batch = batches.id)");
  db_.exec("DELETE FROM scenes WHERE NOT EXISTS (SELECT 1 FROM jobs WHERE jobs.scene_hash = scenes.hash)");
  t.commit();
}

std::vector<JobRow> JobDatabase::jobs() {
  std::lock_guard lock(mu_);
  Statement s(db_,
              "SELECT j.id, j.seq, j.batch, j.priority, j.attempts, j.max_attempts, j.state, j.progress, s.body,"
              " j.config, j.scene_label, j.created_at, j.started_at, j.finished_at, j.stats, j.error_code,"
              " j.error_message, j.image, j.preview, j.image_bytes FROM jobs j JOIN scenes s ON s.hash = j.scene_hash"
              " ORDER BY j.seq");
  std::vector<JobRow> out;
  while (s.step()) {
    JobRow r;
    r.id = s.text(0);
    r.seq = s.int64(1);
    r.batch = or_null_text(s, 2);
    r.priority = int(s.int64(3));
    r.attempts = int(s.int64(4));
    r.max_attempts = int(s.int64(5));
    r.state = s.text(6);
    r.progress = s.real(7);
    r.scene = s.text(8);
    r.config = s.text(9);
    r.scene_label = s.text(10);
    r.created_at = s.real(11);
    r.started_at = s.optional_real(12);
    r.finished_at = s.optional_real(13);
    r.stats = or_null_text(s, 14);
    r.error_code = or_null_text(s, 15);
    r.error_message = or_null_text(s, 16);
    r.image = or_null_text(s, 17);
    r.preview = or_null_text(s, 18);
    r.image_bytes = s.int64(19);
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<BatchRow> JobDatabase::batches() {
  std::lock_guard lock(mu_);
  Statement s(db_, "SELECT id, seq, created_at, job_ids, labels FROM batches ORDER BY seq");
  std::vector<BatchRow> out;
  while (s.step()) out.push_back({s.text(0), s.int64(1), s.real(2), s.text(3), s.text(4)});
  return out;
}

int64_t JobDatabase::max_seq() {
  std::lock_guard lock(mu_);
  Statement s(db_, "SELECT coalesce(max(seq), 0) FROM jobs");
  return s.step() ? s.int64(0) : 0;
}

}  // namespace tessera::server
