#pragma once
/// One render job: who it is (JobMeta), what it renders, its state (queued
/// → running → done, failed or cancelled; running → queued again for a
/// retry or a restart), its progress, a live preview, and once done its
/// image and stats. The dispatcher drives the state; HTTP threads read it
/// and wait on it. A job in the job database keeps its finished image in
/// files of the data directory; an in-memory one keeps the pixels and
/// encodes the EXR and the PNG on first request, by the HTTP thread that asks.
#include "core/image.h"
#include "io/exr_io.h"
#include "render/tile.h"
#include "scheduler/render_scene.h"
#include "server/data_dir.h"
#include "server/render_request.h"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace tessera::server {

class Metrics;
struct JobRow;
struct JobUpdate;

enum class JobState { Queued, Running, Done, Failed, Cancelled };
inline constexpr int kJobStates = 5;

[[nodiscard]] const char* state_name(JobState s);
[[nodiscard]] std::optional<JobState> parse_state(const std::string& name);
[[nodiscard]] inline bool is_final(JobState s) { return s == JobState::Done || s == JobState::Failed || s == JobState::Cancelled; }

using Bytes = std::shared_ptr<const std::vector<uint8_t>>;

struct JobMeta {
  std::string id;
  std::string batch;        ///< "" = none
  int64_t seq = 0;          ///< acceptance order: FIFO within a priority
  int priority = 0;         ///< higher runs first
  int max_attempts = 2;     ///< renders started before a failure is final
  int attempts = 0;
  double created_at = 0.0;  ///< Unix seconds
  /// In the job database: it outlives the process, and its images are files.
  bool durable = false;
};

/// Loads a queued job's {"scene", "config"} into a request (the server's
/// parse_render_request); ApiError for one that does not load.
using RequestLoader = std::function<RenderRequest(const Json& body)>;

/// A finished image's files in the data directory.
struct StoredImages {
  std::string exr, png;  ///< DataDir paths
  int64_t bytes = 0;
};

class Job {
 public:
  /// A job accepted now, its request loaded and validated (POST /v1/render).
  Job(JobMeta meta, RenderRequest request, Metrics* metrics, const DataDir* data_dir);
  /// A job accepted now, its request checked: queued with the request's
  /// bytes only, loaded when it starts.
  Job(JobMeta meta, const CheckedRequest& request, Metrics* metrics, const DataDir* data_dir);
  /// A job read back from the job database: a queued or running one is queued
  /// with its stored request, loaded when it starts; a final one keeps its
  /// stats, error and image files.
  Job(const JobRow& row, RenderConfig config, Metrics* metrics, const DataDir* data_dir);
  Job(const Job&) = delete;
  Job& operator=(const Job&) = delete;

  [[nodiscard]] const std::string& id() const { return meta_.id; }
  [[nodiscard]] const std::string& batch_id() const { return meta_.batch; }
  [[nodiscard]] int64_t seq() const { return meta_.seq; }
  [[nodiscard]] bool durable() const { return meta_.durable; }
  [[nodiscard]] int max_attempts() const { return meta_.max_attempts; }
  [[nodiscard]] double created_at() const { return meta_.created_at; }
  /// Seconds the request's scene took to load (0 when it came from a cache).
  [[nodiscard]] double load_seconds() const;
  [[nodiscard]] int attempts() const;
  [[nodiscard]] int priority() const;
  [[nodiscard]] const RenderConfig& config() const { return config_; }
  [[nodiscard]] const std::string& scene_label() const { return scene_label_; }
  [[nodiscard]] JobState state() const;
  /// The fraction of the planned work done (work_progress.h); 1 when done.
  [[nodiscard]] double progress() const;
  /// Sets the priority of a queued job; false (unchanged) otherwise. The
  /// dispatcher reorders its queue around this.
  bool set_priority(int priority);

  // --- the dispatcher's side -------------------------------------------
  /// Queued → Running, one more attempt; false if it is no longer queued.
  bool start();
  /// The request to render: the one loaded when it was accepted (POST
  /// /v1/render), or the checked or stored one loaded now through `load`
  /// (ApiError when it does not load). Kept until the job is final, so a
  /// retry renders the same request.
  [[nodiscard]] const RenderRequest& request(const RequestLoader& load);
  /// {"scene", "config"} as the job database stores them: what another
  /// process loads the same request from.
  [[nodiscard]] Json request_body() const;
  /// The callbacks that feed progress, the live preview and pass events.
  [[nodiscard]] RenderCallbacks callbacks();
  /// Running → Done with the image (in files when `stored`), or → Cancelled
  /// when the render was cancelled. `extra_stats`: keys added to its stats
  /// document (an object, or null).
  void finish(RenderResult&& result, std::optional<StoredImages> stored, const nlohmann::json& extra_stats = nullptr);
  /// Running or Queued → Failed, with an error code ("render_failed",
  /// "invalid" for a stored request that no longer loads, "interrupted").
  void fail(const std::string& code, const std::string& message);
  /// Running → Queued: for another attempt, or because the server stops
  /// (`count_attempt` false: the attempt it was on is given back).
  void requeue(bool count_attempt);
  /// Queued → Cancelled; false if it was no longer queued.
  bool cancel_queued();
  [[nodiscard]] const CancelToken& cancel_token() const { return cancel_; }
  void request_cancel() { cancel_.cancel(); }

  // --- readers ------------------------------------------------------------
  /// Waits until the job is final or `timeout` passes; returns the state.
  JobState wait(std::chrono::milliseconds timeout) const;
  /// Waits until something changed after `seen` (state, progress, a pass)
  /// or `timeout` passes; returns the change count now.
  uint64_t wait_change(uint64_t seen, std::chrono::milliseconds timeout) const;
  [[nodiscard]] uint64_t passes_done() const;
  /// How many changes wait_change() has seen so far.
  [[nodiscard]] uint64_t changes() const;
  /// {"id", "state", "progress", "scene", "batch", "priority", "attempts", ...}
  /// (server/openapi.yaml JobStatus).
  [[nodiscard]] nlohmann::json status_json() const;
  /// The stats document (stats + config) once the render ran; null before.
  [[nodiscard]] nlohmann::json stats() const;
  /// The EXR bytes; null unless done.
  [[nodiscard]] Bytes exr();
  /// The tone-mapped sRGB PNG: of the image when done, of the tiles and
  /// passes rendered so far while running; null when queued or without image.
  [[nodiscard]] Bytes preview_png();
  /// Render seconds (tile loop), for batch summaries; 0 before.
  [[nodiscard]] double render_seconds() const;
  /// Bytes its finished image holds (in memory or on disk); 0 before.
  [[nodiscard]] int64_t image_bytes() const;
  /// The row's changing columns, for the job database.
  [[nodiscard]] JobUpdate update_row() const;
  /// Stored image paths ("" when none), for removing them with the row.
  [[nodiscard]] StoredImages stored_images() const;

 private:
  void set_state(JobState to);  // with mu_ held
  void changed();               // with mu_ held: wakes wait_change()
  void on_tile(const Tile& tile, const Film& film);
  void on_work_done(double fraction);

  JobMeta meta_;  ///< attempts and priority change under mu_
  const std::string scene_label_;
  const RenderConfig config_;
  Metrics* const metrics_;
  const DataDir* const data_dir_;
  CancelToken cancel_;
  std::atomic<double> progress_{0.0};

  mutable std::mutex mu_;
  mutable std::condition_variable cv_;
  JobState state_ = JobState::Queued;
  uint64_t changes_ = 0;
  uint64_t passes_ = 0;
  std::optional<RenderRequest> request_;
  /// The request still to load when the job starts (a checked one, or one
  /// read back from the database): its SCENE as sent and its config.
  std::shared_ptr<const Json> scene_spec_;
  Json config_json_;
  double load_seconds_ = 0.0;
  nlohmann::json stats_doc_;  ///< null before a render
  double render_seconds_ = 0.0;
  std::string error_code_, error_;
  std::optional<double> started_at_, finished_at_;  ///< Unix seconds
  std::chrono::steady_clock::time_point created_, started_, finished_;
  bool live_times_ = true;  ///< the steady_clock points are valid (not a job read back)
  ExrOptions exr_options_;
  RgbImage image_;  ///< set once, on Done, for an in-memory job; immutable after
  std::vector<ChannelPlane> channels_;
  StoredImages stored_;
  int64_t image_bytes_ = 0;

  std::mutex preview_mu_;
  RgbImage preview_;  ///< while running: the tiles rendered so far

  std::mutex encode_mu_;  ///< one encoder at a time; status readers are not blocked
  Bytes exr_, png_;
};

/// Unix seconds now (the wall clock: timestamps only, never durations).
[[nodiscard]] double unix_now();

}  // namespace tessera::server
