#pragma once
/// The durable side of the job store: one SQLite database (WAL journal,
/// synchronous=FULL, so a commit is on disk when it returns) holding every
/// job and batch with its request, state, attempts, timestamps, stats and
/// the paths of its images. A request's scene is stored once by its
/// SHA-256, however many jobs name it. The schema is versioned
/// (PRAGMA user_version): a database of another version or of another
/// program is refused with a message saying which.
#include "server/sqlite_db.h"

#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace tessera::server {

/// One job as the database holds it.
struct JobRow {
  std::string id;
  int64_t seq = 0;            ///< acceptance order: FIFO within a priority, and the listing's cursor
  std::string batch;          ///< "" = none
  int priority = 0;
  int attempts = 0;           ///< renders started
  int max_attempts = 2;
  std::string state;          ///< state_name()
  double progress = 0.0;
  std::string scene;          ///< the request's SCENE, as JSON text
  std::string config;         ///< the request's CONFIG, as JSON text
  std::string scene_label;
  double created_at = 0.0;    ///< Unix seconds
  std::optional<double> started_at, finished_at;
  std::string stats;          ///< the stats document as JSON text; "" before a render
  std::string error_code, error_message;
  std::string image, preview; ///< stored paths (DataDir), "" for none
  int64_t image_bytes = 0;    ///< of both files
};

struct BatchRow {
  std::string id;
  int64_t seq = 0;
  double created_at = 0.0;
  std::string job_ids;  ///< JSON array of ids
  std::string labels;   ///< JSON array of labels
};

/// A job's state change, written with one UPDATE.
struct JobUpdate {
  std::string state;
  double progress = 0.0;
  int attempts = 0;
  std::optional<double> started_at, finished_at;
  std::string stats, error_code, error_message, image, preview;
  int64_t image_bytes = 0;
};

class JobDatabase {
 public:
  static constexpr int kSchemaVersion = 1;

  /// Opens or creates the database; StoreError when it is corrupt, of
  /// another schema version or not Tessera's.
  explicit JobDatabase(const std::string& path);

  /// Inserts jobs (and their batch) in one durable transaction.
  void insert(const std::vector<JobRow>& jobs, const BatchRow* batch = nullptr);
  void update(const std::string& id, const JobUpdate& u);
  void set_priority(const std::string& id, int priority);
  /// Deletes jobs (and batches none of whose jobs remain, and scenes no job names).
  void erase(const std::vector<std::string>& ids);
  /// Every job in acceptance order, and every batch.
  [[nodiscard]] std::vector<JobRow> jobs();
  [[nodiscard]] std::vector<BatchRow> batches();
  /// The largest seq stored (0 for none): new jobs continue after it.
  [[nodiscard]] int64_t max_seq();

 private:
  void create_or_check_schema();

  std::mutex mu_;
  SqliteDb db_;
};

}  // namespace tessera::server
