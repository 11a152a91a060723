#include "server/metrics.h"

#include "server/job.h"

#include <cstdio>
#include <sstream>

namespace tessera::server {

void Metrics::request(const std::string& route, int status) {
  std::lock_guard lock(mu_);
  ++requests_[{route, status}];
}

void Metrics::job_state(std::optional<JobState> from, JobState to) {
  if (from) jobs_[size_t(*from)].fetch_sub(1, std::memory_order_relaxed);
  jobs_[size_t(to)].fetch_add(1, std::memory_order_relaxed);
}

void Metrics::authorized(const std::string& token_name) {
  std::lock_guard lock(mu_);
  ++authorized_[token_name];
}

void Metrics::unauthorized() {
  std::lock_guard lock(mu_);
  ++unauthorized_;
}

void Metrics::render(uint64_t rays, double seconds) {
  std::lock_guard lock(mu_);
  rays_ += rays;
  render_seconds_ += seconds;
  ++renders_;
}

uint64_t Metrics::jobs_in(JobState s) const { return uint64_t(std::max<int64_t>(0, jobs_[size_t(s)].load(std::memory_order_relaxed))); }

std::string Metrics::prometheus_text(size_t queue_length, const PreparedSceneCache::Stats& cache,
                                     const ConnectionCounts& connections) const {
  std::ostringstream o;
  std::lock_guard lock(mu_);
  o << "# HELP tessera_http_requests_total HTTP requests answered, by route pattern and status code.\n"
       "# TYPE tessera_http_requests_total counter\n";
  for (const auto& [key, n] : requests_)
    o << "tessera_http_requests_total{route=\"" << key.first << "\",code=\"" << key.second << "\"} " << n << "\n";
  o << "# HELP tessera_jobs Jobs accepted since start, by the state they are in now.\n"
       "# TYPE tessera_jobs gauge\n";
  for (int s = 0; s < kJobStates; ++s)
    o << "tessera_jobs{state=\"" << state_name(JobState(s)) << "\"} " << jobs_in(JobState(s)) << "\n";
  o << "# HELP tessera_queue_length Jobs waiting for the dispatcher.\n"
       "# TYPE tessera_queue_length gauge\n"
       "tessera_queue_length "
    << queue_length << "\n";
  o << "# HELP tessera_rays_traced_total Rays traced by finished renders (camera, bounce and shadow).\n"
       "# TYPE tessera_rays_traced_total counter\n"
       "tessera_rays_traced_total "
    << rays_ << "\n";
  char secs[64];
  std::snprintf(secs, sizeof secs, "%.6f", render_seconds_);
  o << "# HELP tessera_render_seconds_total Wall seconds spent in render tile loops.\n"
       "# TYPE tessera_render_seconds_total counter\n"
       "tessera_render_seconds_total "
    << secs << "\n";
  o << "# HELP tessera_renders_total Renders run to the end or cancelled.\n"
       "# TYPE tessera_renders_total counter\n"
       "tessera_renders_total "
    << renders_ << "\n";
  o << "# HELP tessera_scene_cache_hits_total Jobs that reused a scene's built accel and light table.\n"
       "# TYPE tessera_scene_cache_hits_total counter\n"
       "tessera_scene_cache_hits_total "
    << cache.hits << "\n"
    << "# HELP tessera_scene_cache_misses_total Jobs that built them.\n"
       "# TYPE tessera_scene_cache_misses_total counter\n"
       "tessera_scene_cache_misses_total "
    << cache.misses << "\n"
    << "# HELP tessera_scene_cache_evictions_total Entries dropped to keep the cache in its budget.\n"
       "# TYPE tessera_scene_cache_evictions_total counter\n"
       "tessera_scene_cache_evictions_total "
    << cache.evictions << "\n"
    << "# HELP tessera_scene_cache_bytes Memory held by the cached accels, light tables and environments.\n"
       "# TYPE tessera_scene_cache_bytes gauge\n"
       "tessera_scene_cache_bytes "
    << cache.bytes << "\n"
    << "# HELP tessera_environment_cache_hits_total Requests whose image environment's light was built before.\n"
       "# TYPE tessera_environment_cache_hits_total counter\n"
       "tessera_environment_cache_hits_total "
    << cache.environment_hits << "\n"
    << "# HELP tessera_environment_cache_misses_total Requests that decoded and built it.\n"
       "# TYPE tessera_environment_cache_misses_total counter\n"
       "tessera_environment_cache_misses_total "
    << cache.environment_misses << "\n";
  o << "# HELP tessera_token_requests_total Requests that presented a valid token, by the token's name.\n"
       "# TYPE tessera_token_requests_total counter\n";
  for (const auto& [name, n] : authorized_) o << "tessera_token_requests_total{token=\"" << name << "\"} " << n << "\n";
  o << "# HELP tessera_unauthorized_requests_total Requests refused 401: no token or a wrong one.\n"
       "# TYPE tessera_unauthorized_requests_total counter\n"
       "tessera_unauthorized_requests_total "
    << unauthorized_ << "\n";
  o << "# HELP tessera_http_connections_open Client connections open now.\n"
       "# TYPE tessera_http_connections_open gauge\n"
       "tessera_http_connections_open "
    << connections.open << "\n"
    << "# HELP tessera_http_connections_refused_total Connections answered 503 at once: past --max-connections or --max-client-connections.\n"
       "# TYPE tessera_http_connections_refused_total counter\n"
       "tessera_http_connections_refused_total "
    << connections.refused << "\n";
  return o.str();
}

}  // namespace tessera::server
