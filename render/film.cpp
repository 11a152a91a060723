#include "render/film.h"

#include "io/exr_io.h"

#include <algorithm>
#include <functional>

namespace tessera {

std::vector<float> Film::rgb() const {
  std::vector<float> out(pixels_.size() * 3);
  for (size_t i = 0; i < pixels_.size(); ++i)
    for (int c = 0; c < 3; ++c) out[3 * i + c] = float(pixels_[i].mean(c));
  return out;
}

dvec3 Film::mean_rgb() const {
  dvec3 s(0.0);
  for (const FilmPixel& p : pixels_) s += dvec3(p.mean(0), p.mean(1), p.mean(2));
  return pixels_.empty() ? s : s / double(pixels_.size());
}

std::vector<ChannelPlane> Film::extra_channels() const {
  std::vector<ChannelPlane> out;
  const size_t n = pixels_.size();
  ChannelPlane a{"A", std::vector<float>(n)};
  for (size_t i = 0; i < n; ++i) a.values[i] = float(pixels_[i].alpha());
  out.push_back(std::move(a));
  for (const AovInfo& info : kAovs) {
    if (!(aovs_ & aov_bit(info.aov))) continue;
    int slot = 0;
    switch (info.aov) {
      case Aov::Albedo: slot = aov_slot::kAlbedo; break;
      case Aov::Normal: slot = aov_slot::kNormal; break;
      case Aov::Depth: slot = aov_slot::kDepth; break;
      case Aov::Position: slot = aov_slot::kPosition; break;
    }
    // Albedo is the mean over all samples (a miss is black); the rest over the hits.
    const int count_slot = info.aov == Aov::Albedo ? aov_slot::kSamples : aov_slot::kHits;
    for (int c = 0; c < info.channels; ++c) {
      ChannelPlane p{std::string(info.channel_names[size_t(c)]), std::vector<float>(n)};
      for (size_t i = 0; i < n; ++i) {
        const double* s = &aov_sums_[i * aov_slot::kCount];
        p.values[i] = s[count_slot] > 0.0 ? float(s[slot + c] / s[count_slot]) : 0.0f;
      }
      out.push_back(std::move(p));
    }
  }
  const bool uniform = std::adjacent_find(taken_.begin(), taken_.end(), std::not_equal_to<>()) == taken_.end();
  if (spp_channel_ || !uniform) {
    ChannelPlane spp{"spp", std::vector<float>(n)};
    for (size_t i = 0; i < n; ++i) spp.values[i] = float(taken_[i]);  // exact up to 2^24, the cap
    out.push_back(std::move(spp));
  }
  return out;
}

}  // namespace tessera
