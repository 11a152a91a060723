#include "tools/serve_ranks.h"

#include "cluster/frame_hash.h"
#include "cluster/job_channel.h"
#include "cluster/mpi_frame.h"
#include "cluster/tile_worker.h"
#include "core/input_file.h"
#include "scheduler/pass_runner.h"
#include "server/memory_budget.h"
#include "server/content_hash.h"
#include "server/render_request.h"
#include "server/scene_source.h"

#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>

namespace tessera::cli {
namespace {

/// The SHA-256 of a named scene's file, read once per version of it (path,
/// size and modification time) rather than once per job.
std::string named_file_digest(const std::filesystem::path& path) {
  struct Known {
    uint64_t size = 0;
    std::filesystem::file_time_type mtime;
    std::string digest;
  };
  static std::map<std::string, Known> known;  // rank 0's render thread, or a worker's main thread: one caller each
  std::error_code ec;
  const uint64_t size = std::filesystem::file_size(path, ec);
  const std::filesystem::file_time_type mtime = std::filesystem::last_write_time(path, ec);
  Known& k = known[path.string()];
  if (ec || k.digest.empty() || k.size != size || k.mtime != mtime) {
    k = {size, mtime, server::sha256_hex(read_input_file(path.string(), "scene", "scene file", uint64_t(1) << 31))};
  }
  return k.digest;
}

/// What the frame hash takes as the scene's bytes: the request body as sent
/// (`wire`, rank 0's dump of `body`: the same bytes on every rank) and,
/// for a named scene, its file's digest in this rank's scene folder (its
/// materials, lights and camera, which the loaded arrays do not cover).
std::string frame_bytes(const std::string& wire, const server::Json& body, const server::ServerOptions& opt) {
  std::string bytes = wire;
  const server::Json& scene = body.at("scene");
  if (!scene.is_object() || !scene.contains("name") || !scene["name"].is_string()) return bytes;
  const std::string name = scene["name"].get<std::string>();
  for (const server::SceneEntry& e : server::SceneLibrary(opt.scenes_dir).list())
    if (e.name == name) bytes += named_file_digest(std::filesystem::path(opt.scenes_dir) / e.file);
  return bytes;
}

uint64_t request_hash(const std::string& wire, const server::Json& body, const server::RenderRequest& req,
                      const server::ServerOptions& opt) {
  return cluster::frame_hash(frame_bytes(wire, body, opt), *req.scene.scene,
                             req.environment ? &req.environment->light : nullptr, req.config.to_json().dump());
}

[[noreturn]] void end_every_rank(const cluster::MpiRuntime& mpi, const std::string& why) {
  std::fprintf(stderr,
               "tessera serve: %s; stopping all %d ranks (MPI_Abort): the jobs accepted stay in the data directory "
               "for the next start\n",
               why.c_str(), mpi.size());
  mpi.abort(1);
}

}  // namespace

server::FrameRenderer render_across_ranks(const cluster::MpiRuntime& mpi, const server::ServerOptions& opt,
                                          double rank_timeout_s) {
  auto sender = std::make_shared<cluster::JobSender>(mpi, rank_timeout_s);
  return [&mpi, opt, sender, rank_timeout_s](ArenaPool& pool, const server::Job& job, const server::RenderRequest& req,
                                             const RenderConfig& cfg, const RenderCallbacks& cb) {
    const server::Json body = job.request_body();
    try {
      const std::string wire = body.dump();
      sender->start(wire, request_hash(wire, body, req, opt));  // JobRefused: this job fails, the ranks go on
    } catch (const cluster::RankSilent& e) {
      end_every_rank(mpi, e.what());
    }
    try {
      cluster::FrameResult fr = cluster::render_frame(mpi, pool, *req.scene.scene, cfg, cb, rank_timeout_s);
      return server::RenderedFrame{std::move(*fr.render), fr.cluster.to_json(), fr.cluster.rank_tiles};
    } catch (const cluster::RanksInDoubt& e) {
      end_every_rank(mpi, e.what());
    }
  };
}

void release_ranks(const cluster::MpiRuntime& mpi) { cluster::JobSender(mpi, 0.0).quit(); }

void serve_as_worker(const server::ServerOptions& opt) {
  const server::MemoryShares shares = server::memory_shares(opt);
  server::SceneLibrary scenes(opt.scenes_dir, shares.loaded_scenes);
  PreparedSceneCache prepared(size_t(shares.scene_cache));
  ArenaPool pool;
  while (const std::optional<std::string> text = cluster::receive_job()) {
    // Everything that can fail on this job's input fails before the answer,
    // so that a refusal leaves this rank ready for the next job.
    std::optional<server::RenderRequest> req;
    std::unique_ptr<RenderSession> session;
    uint64_t hash = 0;
    std::string error;
    try {
      const server::Json body = server::Json::parse(*text);
      req = server::parse_render_request(body, scenes, prepared, opt);
      RenderCallbacks cb;
      cb.environment = req->environment;
      cb.prepared = prepared.get(req->scene.scene, req->config.tlas, req->config.accel).prepared;
      session = make_render_session(pool, *req->scene.scene, req->config, cb);
      hash = request_hash(*text, body, *req, opt);
    } catch (const std::exception& e) {
      error = e.what();
      if (error.empty()) error = "unknown error";
    }
    if (!cluster::answer_job(hash, error)) continue;
    cluster::serve_tiles(pool, *session);
  }
}

}  // namespace tessera::cli
