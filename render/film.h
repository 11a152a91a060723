#pragma once
/// The image being rendered: per pixel, the sum and the sum of squares of its
/// sample values in double (the error estimate needs the variance; float sums
/// lose it at high sample counts), the number of finite samples and how
/// many of them were opaque (alpha), and apart from these the samples taken
/// (finite or not: the index of its next sample), which differ between
/// pixels under adaptive sampling or a pass cut short by a time limit. A box
/// pixel filter: each sample lands in exactly one pixel. With AOVs requested
/// (render/aov.h), a second buffer sums what each camera ray hit first.
#include "core/image.h"
#include "core/math.h"
#include "render/aov.h"

#include <cstdint>
#include <vector>

namespace tessera {

struct FilmPixel {
  double sum[3] = {0, 0, 0};
  double sum_sq[3] = {0, 0, 0};
  uint64_t n = 0;
  uint64_t opaque = 0;  ///< samples with alpha 1: the camera ray hit a surface or saw a visible environment

  void add(const vec3& v, bool is_opaque = true) {
    for (int c = 0; c < 3; ++c) {
      sum[c] += v[c];
      sum_sq[c] += double(v[c]) * double(v[c]);
    }
    ++n;
    opaque += is_opaque ? 1 : 0;
  }
  void merge(const FilmPixel& o) {
    for (int c = 0; c < 3; ++c) {
      sum[c] += o.sum[c];
      sum_sq[c] += o.sum_sq[c];
    }
    n += o.n;
    opaque += o.opaque;
  }
  [[nodiscard]] double mean(int c) const { return n ? sum[c] / double(n) : 0.0; }
  [[nodiscard]] double alpha() const { return n ? double(opaque) / double(n) : 0.0; }
  /// Unbiased sample variance of one sample value, channel c.
  [[nodiscard]] double sample_variance(int c) const {
    if (n < 2) return 0.0;
    const double m = sum[c] / double(n);
    return std::max(0.0, (sum_sq[c] - double(n) * m * m) / double(n - 1));
  }
  /// Estimated variance of the pixel's mean.
  [[nodiscard]] double variance_of_mean(int c) const { return n ? sample_variance(c) / double(n) : 0.0; }
};

struct ChannelPlane;

/// Per-pixel sums of the first hits, in this layout (render/aov.h says how
/// each is averaged).
namespace aov_slot {
inline constexpr int kSamples = 0, kHits = 1, kAlbedo = 2, kNormal = 5, kDepth = 8, kPosition = 9, kCount = 12;
}

class Film {
 public:
  Film() = default;
  Film(int width, int height, AovSet aovs = 0)
      : width_(width),
        height_(height),
        pixels_(size_t(width) * size_t(height)),
        taken_(pixels_.size(), 0),
        aovs_(aovs),
        aov_sums_(aovs ? pixels_.size() * aov_slot::kCount : 0) {}

  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }
  [[nodiscard]] FilmPixel& at(int x, int y) { return pixels_[size_t(y) * size_t(width_) + size_t(x)]; }
  [[nodiscard]] const FilmPixel& at(int x, int y) const { return pixels_[size_t(y) * size_t(width_) + size_t(x)]; }
  [[nodiscard]] const std::vector<FilmPixel>& pixels() const { return pixels_; }
  /// Samples taken by each pixel, row-major: the index its next sample has.
  [[nodiscard]] const std::vector<uint32_t>& samples_taken() const { return taken_; }
  [[nodiscard]] uint32_t& taken_at(int x, int y) { return taken_[size_t(y) * size_t(width_) + size_t(x)]; }
  /// Write the per-pixel sample counts as channel "spp" even when they are
  /// all equal (an adaptive render always has the channel).
  void keep_spp_channel(bool on) { spp_channel_ = on; }
  [[nodiscard]] AovSet aovs() const { return aovs_; }
  /// The pixel's AOV sums (aov_slot layout), or null when no AOV is kept.
  [[nodiscard]] double* aov_at(int x, int y) {
    return aovs_ ? &aov_sums_[(size_t(y) * size_t(width_) + size_t(x)) * aov_slot::kCount] : nullptr;
  }

  /// Interleaved RGB float means, row-major from the top row.
  [[nodiscard]] std::vector<float> rgb() const;
  /// The same means as an image (what encoders and metrics take).
  [[nodiscard]] RgbImage image() const { return RgbImage{width_, height_, rgb()}; }
  /// The channels an EXR carries beside R, G, B: A (alpha: the fraction of
  /// opaque samples), then the requested AOVs in kAovs order, then "spp"
  /// (samples taken) when the counts differ between pixels or keep_spp_channel().
  [[nodiscard]] std::vector<ChannelPlane> extra_channels() const;
  /// Mean of each channel over the image.
  [[nodiscard]] dvec3 mean_rgb() const;
  /// The sums and the sample count of a pixel (AOVs apart).
  [[nodiscard]] static constexpr size_t bytes_per_pixel() { return sizeof(FilmPixel) + sizeof(uint32_t); }

 private:
  int width_ = 0, height_ = 0;
  std::vector<FilmPixel> pixels_;
  std::vector<uint32_t> taken_;
  bool spp_channel_ = false;
  AovSet aovs_ = 0;
  std::vector<double> aov_sums_;
};

}  // namespace tessera
