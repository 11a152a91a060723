#pragma once
/// One render job: its request, its state (queued → running → done, failed
/// or cancelled), progress, and once done its image and stats. The
/// dispatcher drives the state; HTTP threads read it and wait on it. The EXR
/// and the PNG preview are encoded on first request, by the HTTP thread that
/// asks, so the dispatcher only renders.
#include "core/image.h"
#include "io/exr_io.h"
#include "server/render_request.h"
#include "scheduler/render_scene.h"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace tessera::server {

class Metrics;

enum class JobState { Queued, Running, Done, Failed, Cancelled };
inline constexpr int kJobStates = 5;

[[nodiscard]] const char* state_name(JobState s);
[[nodiscard]] inline bool is_final(JobState s) { return s == JobState::Done || s == JobState::Failed || s == JobState::Cancelled; }

using Bytes = std::shared_ptr<const std::vector<uint8_t>>;

class Job {
 public:
  /// `metrics` sees every state change after the dispatcher accepted the job.
  Job(std::string id, RenderRequest request, Metrics* metrics, std::string batch_id = {});
  Job(const Job&) = delete;
  Job& operator=(const Job&) = delete;

  [[nodiscard]] const std::string& id() const { return id_; }
  [[nodiscard]] const std::string& batch_id() const { return batch_id_; }
  [[nodiscard]] const RenderConfig& config() const { return config_; }
  [[nodiscard]] JobState state() const;
  /// Tiles done over tiles total while running; 1 when done.
  [[nodiscard]] double progress() const;

  // --- the dispatcher's side -------------------------------------------
  /// Queued → Running; hands over the scene (the job drops it after the render).
  [[nodiscard]] std::shared_ptr<const Scene> start();
  void on_progress(size_t done, size_t total);
  /// Running → Done, or Cancelled when the render was cancelled.
  void finish(RenderResult&& result);
  /// Running → Failed (an internal error: the request itself was validated).
  void fail(const std::string& message);
  /// Queued → Cancelled; false if it was no longer queued.
  bool cancel_queued();
  [[nodiscard]] const CancelToken& cancel_token() const { return cancel_; }
  void request_cancel() { cancel_.cancel(); }
  [[nodiscard]] double load_seconds() const { return load_seconds_; }
  /// The config's reference image (immutable, shared); null = none.
  [[nodiscard]] const RgbImage* reference() const { return reference_.get(); }
  /// The decoded map of an image environment (immutable, shared); null = none.
  [[nodiscard]] const RgbImage* environment_map() const { return environment_map_.get(); }

  // --- readers ------------------------------------------------------------
  /// Waits until the job is final or `timeout` passes; returns the state.
  JobState wait(std::chrono::milliseconds timeout) const;
  /// {"id", "state", "progress", "stats", "error", "scene", "seconds"}.
  [[nodiscard]] nlohmann::json status_json() const;
  /// The stats document (stats + config) once the render ran; null before.
  [[nodiscard]] nlohmann::json stats() const;
  /// The EXR bytes, encoded once; null unless done.
  [[nodiscard]] Bytes exr();
  /// The tone-mapped sRGB PNG preview, encoded once; null unless done.
  [[nodiscard]] Bytes preview_png();
  /// Render seconds (tile loop) and threads, for batch summaries; 0 before.
  [[nodiscard]] double render_seconds() const;

 private:
  void set_state(JobState to);  // with mu_ held

  const std::string id_;
  const std::string batch_id_;
  const std::string scene_label_;
  const RenderConfig config_;
  const double load_seconds_;
  const std::shared_ptr<const RgbImage> reference_;
  const std::shared_ptr<const RgbImage> environment_map_;
  Metrics* const metrics_;
  CancelToken cancel_;
  std::atomic<size_t> tiles_done_{0}, tiles_total_{0};

  mutable std::mutex mu_;
  mutable std::condition_variable cv_;
  JobState state_ = JobState::Queued;
  std::shared_ptr<const Scene> scene_;
  RgbImage image_;  ///< set once, on Done; immutable after (read without mu_ once Done is seen)
  std::vector<ChannelPlane> channels_;  ///< the EXR's extra channels (alpha, AOVs); set with image_
  RenderStats stats_;
  bool has_stats_ = false;
  std::string error_;
  std::chrono::steady_clock::time_point created_, started_, finished_;

  std::mutex encode_mu_;  ///< one encoder at a time; status readers are not blocked
  Bytes exr_, png_;
};

}  // namespace tessera::server
