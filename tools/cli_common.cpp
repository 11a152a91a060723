#include "cli_common.h"

#include "exr_io.h"
#include "stats_document.h"

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <mutex>
#include <sstream>

namespace tessera::cli {

RenderConfig load_config(const std::string& config_path, const std::vector<std::string>& sets) {
  RenderConfig cfg;
  if (!config_path.empty()) {
    std::ifstream f(config_path);
    if (!f) throw InputError(InputError::Kind::NotFound, config_path, "cannot read the config file");
    std::stringstream ss;
    ss << f.rdbuf();
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(ss.str());
    } catch (const nlohmann::json::parse_error& e) {
      throw InputError(InputError::Kind::Malformed, config_path, std::string("invalid JSON: ") + e.what());
    }
    cfg = RenderConfig::from_json(j);
  }
  for (const std::string& s : sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0) throw UsageError("--set expects key=JSON, got '" + s + "'");
    const std::string key = s.substr(0, eq);
    const std::string text = s.substr(eq + 1);
    nlohmann::json v;
    try {
      v = nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error&) {
      v = text;  // a bare word such as halton-none is taken as a string
    }
    cfg.set(key, v);
  }
  return cfg;
}

nlohmann::json stats_document(const RenderStats& st, const RenderConfig& cfg) { return tessera::stats_document(st, cfg); }

void write_film_exr(const std::string& path, const Film& film, const RenderStats& st, const RenderConfig& cfg) {
  write_exr(path, film_image(film), film_exr_options(st, cfg));
}

ProgressBar::ProgressBar(bool enabled) : enabled_(enabled && isatty(STDERR_FILENO)) {}

void ProgressBar::update(size_t done, size_t total) {
  if (!enabled_ || total == 0) return;
  std::lock_guard lock(mu_);
  const size_t pct = done * 100 / total;
  if (pct == last_percent_) return;
  last_percent_ = pct;
  const int width = 40;
  const int fill = int(pct * width / 100);
  std::fprintf(stderr, "\r[%.*s%*s] %3zu%% (%zu/%zu tiles)", fill, "########################################",
               width - fill, "", pct, done, total);
  std::fflush(stderr);
}

void ProgressBar::finish() {
  if (enabled_) std::fprintf(stderr, "\n");
}

}  // namespace tessera::cli
