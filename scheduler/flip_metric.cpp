#include "scheduler/flip_metric.h"

#include "scheduler/script_runner.h"

#include <nlohmann/json.hpp>

namespace tessera {

FlipResult hdr_flip(const RgbImage& image, const RgbImage& reference) {
  FlipResult r;
  if (image.width != reference.width || image.height != reference.height) {
    r.note = "image and reference differ in size";
    return r;
  }
  // Input: "W H\n", then the reference and the image as float32 RGB.
  std::string input = std::to_string(image.width) + " " + std::to_string(image.height) + "\n";
  input.append(reinterpret_cast<const char*>(reference.rgb.data()), reference.rgb.size() * sizeof(float));
  input.append(reinterpret_cast<const char*>(image.rgb.data()), image.rgb.size() * sizeof(float));
  const ScriptResult s = run_tool_script("flip_metric.py", {}, input);
  if (!s.started) {
    r.note = "flip not computed: no Python interpreter (" + python_interpreter() + ")";
    return r;
  }
  try {
    const nlohmann::json j = nlohmann::json::parse(s.last_line());
    if (s.ok() && j.contains("flip") && j["flip"].is_number()) {
      r.value = j["flip"].get<double>();
      r.note = j.value("tool", std::string("flip-evaluator")) + ", HDR-FLIP, default viewing conditions (67 ppd)";
    } else {
      r.note = "flip not computed: " + j.value("error", std::string("no result"));
    }
  } catch (const nlohmann::json::exception&) {
    r.note = "flip not computed: tools/flip_metric.py failed: " + s.last_line();
  }
  return r;
}

}  // namespace tessera
