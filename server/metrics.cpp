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

void Metrics::set_ranks(int ranks) {
  std::lock_guard lock(mu_);
  rank_tiles_.assign(size_t(ranks < 1 ? 1 : ranks), 0);
}

void Metrics::rank_tiles(const std::vector<uint64_t>& tiles) {
  std::lock_guard lock(mu_);
  for (size_t r = 0; r < tiles.size() && r < rank_tiles_.size(); ++r) rank_tiles_[r] += tiles[r];
}

uint64_t Metrics::jobs_in(JobState s) const { return uint64_t(std::max<int64_t>(0, jobs_[size_t(s)].load(std::memory_order_relaxed))); }

namespace {

/// One metric without labels: its HELP and TYPE lines and its value.
template <class T>
void metric(std::ostream& o, const char* name, const char* type, const char* help, const T& value) {
  o << "# HELP " << name << ' ' << help << "\n# TYPE " << name << ' ' << type << '\n' << name << ' ' << value << '\n';
}

}  // namespace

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
  metric(o, "tessera_queue_length", "gauge", "Jobs waiting for the dispatcher.", queue_length);
  metric(o, "tessera_rays_traced_total", "counter", "Rays traced by finished renders (camera, bounce and shadow).",
         rays_);
  char secs[64];
  std::snprintf(secs, sizeof secs, "%.6f", render_seconds_);
  metric(o, "tessera_render_seconds_total", "counter", "Wall seconds spent in render tile loops.", secs);
  metric(o, "tessera_renders_total", "counter", "Renders run to the end or cancelled.", renders_);
  metric(o, "tessera_scene_cache_hits_total", "counter", "Jobs that reused a scene's built accel and light table.",
         cache.hits);
  metric(o, "tessera_scene_cache_misses_total", "counter", "Jobs that built them.", cache.misses);
  metric(o, "tessera_scene_cache_evictions_total", "counter", "Entries dropped to keep the cache in its budget.",
         cache.evictions);
  metric(o, "tessera_scene_cache_bytes", "gauge", "Memory held by the cached accels, light tables and environments.",
         cache.bytes);
  metric(o, "tessera_environment_cache_hits_total", "counter",
         "Requests whose image environment's light was built before.", cache.environment_hits);
  metric(o, "tessera_environment_cache_misses_total", "counter", "Requests that decoded and built it.",
         cache.environment_misses);
  metric(o, "tessera_mpi_ranks", "gauge", "MPI ranks the jobs render on (1: this process alone).",
         rank_tiles_.size());
  o << "# HELP tessera_rank_tiles_total Tiles rendered on each MPI rank, all jobs across ranks.\n"
       "# TYPE tessera_rank_tiles_total counter\n";
  for (size_t r = 0; r < rank_tiles_.size(); ++r)
    o << "tessera_rank_tiles_total{rank=\"" << r << "\"} " << rank_tiles_[r] << "\n";
  o << "# HELP tessera_token_requests_total Requests that presented a valid token, by the token's name.\n"
       "# TYPE tessera_token_requests_total counter\n";
  for (const auto& [name, n] : authorized_) o << "tessera_token_requests_total{token=\"" << name << "\"} " << n << "\n";
  metric(o, "tessera_unauthorized_requests_total", "counter", "Requests refused 401: no token or a wrong one.",
         unauthorized_);
  metric(o, "tessera_http_connections_open", "gauge", "Client connections open now.", connections.open);
  metric(o, "tessera_http_connections_refused_total", "counter",
         "Connections answered 503 at once: past --max-connections or --max-client-connections.", connections.refused);
  return o.str();
}

}  // namespace tessera::server
