#include "render/camera_choice.h"

#include "render/json_fields.h"

#include <cmath>
#include <cstdio>
#include <limits>

namespace tessera {
namespace {

using nlohmann::json;
using namespace json_fields;

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

const char* const kForms =
    "\"auto\", a camera index, {\"position\": [x,y,z], \"look_at\": [x,y,z], \"up\": [x,y,z], \"yfov_deg\": f} "
    "or {\"fit\": true, \"azimuth_deg\": a, \"elevation_deg\": e, \"yfov_deg\": f}";

double yfov_deg(const json& v, const std::string& field) {
  const double d = number(v, field);
  if (!(d > 0.0 && d < 180.0)) bad(field, "expected degrees in (0, 180)" + got(v));
  return d;
}

std::string fmt(const char* f, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, a);
  return buf;
}

bool finite(const mat4& m) {
  for (int c = 0; c < 4; ++c)
    if (!is_finite(vec3(m[c])) || !std::isfinite(m[c][3])) return false;
  return true;
}

/// A camera at `eye` looking along `forward` (unit), with `up` not parallel
/// to it: glTF's convention, local −z forward and +y up.
Camera oriented(const dvec3& eye, const dvec3& forward, const dvec3& up, double yfov_deg) {
  const dvec3 x = glm::normalize(glm::cross(forward, up));
  const dvec3 z = -forward;
  const dvec3 y = glm::cross(z, x);
  Camera cam;
  cam.type = Camera::Type::Perspective;
  cam.yfov = float(yfov_deg * kDegToRad);
  cam.to_world = mat4(dmat4(glm::dvec4(x, 0.0), glm::dvec4(y, 0.0), glm::dvec4(z, 0.0), glm::dvec4(eye, 1.0)));
  if (!finite(cam.to_world)) bad("config.camera", "the camera's position does not fit in single precision");
  return cam;
}

/// The file's camera `i`, with a warning when its aspect ratio is not the image's.
Camera file_camera(const Scene& scene, size_t i, float aspect, std::vector<std::string>& warnings) {
  const Camera& cam = scene.cameras[i];
  if (cam.aspect_ratio > 0.0f && std::abs(cam.aspect_ratio / aspect - 1.0f) > 0.01f) {
    const bool ortho = cam.type == Camera::Type::Orthographic;
    std::string w = "camera " + std::to_string(i);
    if (cam.node >= 0) w += " (nodes[" + std::to_string(cam.node) + "])";
    w += fmt(" has aspect ratio %.4g", double(cam.aspect_ratio)) + fmt(" but the image's width/height is %.4g", aspect) +
         (ortho ? ": its ymag is kept and the horizontal extent follows the image"
                : ": its vertical field of view is kept and the horizontal one follows the image");
    warnings.push_back(std::move(w));
  }
  return cam;
}

}  // namespace

CameraSpec parse_camera_spec(const json& j, const std::string& field) {
  CameraSpec s;
  if (j.is_string()) {
    if (j.get<std::string>() != "auto") bad(field, std::string("expected ") + kForms + got(j));
    return s;
  }
  if (j.is_number()) {
    // nlohmann holds every non-negative integer as unsigned; 2.0 counts as 2,
    // as for the config's other integers.
    const double d = j.get<double>();
    if (!std::isfinite(d) || d != std::floor(d)) bad(field, "expected an integer camera index" + got(j));
    if (d < 0.0) bad(field, "a camera index must be >= 0" + got(j));
    if (d > double(std::numeric_limits<uint32_t>::max())) bad(field, "camera index too large" + got(j));
    s.kind = CameraSpec::Kind::Index;
    s.index = j.is_number_unsigned() ? uint32_t(j.get<uint64_t>()) : uint32_t(d);
    return s;
  }
  if (!j.is_object()) bad(field, std::string("expected ") + kForms + got(j));

  if (j.contains("fit")) {
    only_keys(j, field, {"fit", "azimuth_deg", "elevation_deg", "yfov_deg"});
    if (j["fit"] != true) bad(field + ".fit", "expected true (without \"fit\", give \"position\" and \"look_at\")" + got(j["fit"]));
    s.kind = CameraSpec::Kind::Fit;
    if (j.contains("azimuth_deg")) s.azimuth_deg = number(j["azimuth_deg"], field + ".azimuth_deg");
    if (j.contains("elevation_deg")) {
      s.elevation_deg = number(j["elevation_deg"], field + ".elevation_deg");
      // Straight above or below, +Y up is parallel to the view: no image "up".
      if (!(std::abs(s.elevation_deg) < 90.0)) bad(field + ".elevation_deg", "expected degrees in (-90, 90)" + got(j["elevation_deg"]));
    }
    if (j.contains("yfov_deg")) s.yfov_deg = yfov_deg(j["yfov_deg"], field + ".yfov_deg");
    return s;
  }

  only_keys(j, field, {"position", "look_at", "up", "yfov_deg"});
  for (const char* k : {"position", "look_at"})
    if (!j.contains(k))
      bad(field + "." + k, std::string("required: a camera object gives \"position\" and \"look_at\" (or \"fit\": true)"));
  s.kind = CameraSpec::Kind::LookAt;
  s.position = vector3(j["position"], field + ".position");
  s.look_at = vector3(j["look_at"], field + ".look_at");
  if (j.contains("up")) s.up = vector3(j["up"], field + ".up");
  if (j.contains("yfov_deg")) s.yfov_deg = yfov_deg(j["yfov_deg"], field + ".yfov_deg");
  const dvec3 d = s.look_at - s.position;
  if (!(glm::length(d) > 0.0)) bad(field + ".look_at", "must differ from position" + got(j["look_at"]));
  if (!(glm::length(s.up) > 0.0)) bad(field + ".up", "must not be zero" + got(j["up"]));
  // Parallel within ~0.06°: the image's horizontal axis would be noise.
  const double sin_angle = glm::length(glm::cross(glm::normalize(d), glm::normalize(s.up)));
  if (!(sin_angle > 1e-3)) bad(field + ".up", "must not be parallel to the view direction (look_at - position)");
  return s;
}

json camera_spec_to_json(const CameraSpec& s) {
  switch (s.kind) {
    case CameraSpec::Kind::Auto: return "auto";
    case CameraSpec::Kind::Index: return s.index;
    case CameraSpec::Kind::LookAt:
      return json{{"position", {s.position.x, s.position.y, s.position.z}},
                  {"look_at", {s.look_at.x, s.look_at.y, s.look_at.z}},
                  {"up", {s.up.x, s.up.y, s.up.z}},
                  {"yfov_deg", s.yfov_deg}};
    case CameraSpec::Kind::Fit:
      return json{{"fit", true}, {"azimuth_deg", s.azimuth_deg}, {"elevation_deg", s.elevation_deg}, {"yfov_deg", s.yfov_deg}};
  }
  return "auto";
}

Camera framing_camera(const AABB& bounds, double azimuth_deg, double elevation_deg, double yfov_deg, float aspect) {
  dvec3 centre(0.0);
  double r = 1.0;
  if (!bounds.empty()) {
    centre = 0.5 * (dvec3(bounds.lo) + dvec3(bounds.hi));
    r = 0.5 * glm::length(dvec3(bounds.hi) - dvec3(bounds.lo));
    if (!(r > 0.0)) r = 1.0;  // a single point: any distance shows it
  }
  // The sphere's silhouette is a circle: it fits the frame when its angular
  // radius is the smaller of the vertical and horizontal half-angles.
  const double half_y = 0.5 * yfov_deg * kDegToRad;
  const double a = aspect > 0.0f && std::isfinite(aspect) ? double(aspect) : 1.0;
  const double half_x = std::atan(a * std::tan(half_y));
  const double dist = r / std::sin(std::min(half_y, half_x));
  const double az = azimuth_deg * kDegToRad, el = elevation_deg * kDegToRad;
  const dvec3 back(std::sin(az) * std::cos(el), std::sin(el), std::cos(az) * std::cos(el));  // centre → eye
  // znear stays 0: the eye lies outside the sphere, so nothing of the scene
  // is between it and the sphere to clip, and rays start at the eye.
  return oriented(centre + dist * back, -back, dvec3(0.0, 1.0, 0.0), yfov_deg);
}

Camera resolve_camera(const Scene& scene, const CameraSpec& spec, float aspect, std::vector<std::string>& warnings) {
  const size_t n = scene.cameras.size();
  switch (spec.kind) {
    case CameraSpec::Kind::Auto:
      if (n == 0) {
        warnings.push_back(
            "the scene has no camera: a framing view looks at its bounds from azimuth " + fmt("%g", kFramingAzimuthDeg) +
            " deg (from +Z towards +X) and elevation " + fmt("%g", kFramingElevationDeg) +
            " deg; the config key camera chooses another view ({\"fit\": true, \"azimuth_deg\": a, "
            "\"elevation_deg\": e} or {\"position\": [x,y,z], \"look_at\": [x,y,z]})");
        return framing_camera(scene.world_bounds(), kFramingAzimuthDeg, kFramingElevationDeg, kFramingYfovDeg, aspect);
      }
      if (n > 1)
        warnings.push_back("the scene has " + std::to_string(n) +
                           " cameras: rendering camera 0 (the first in node order); the config key camera takes another index");
      return file_camera(scene, 0, aspect, warnings);
    case CameraSpec::Kind::Index:
      if (spec.index >= n)
        bad("config.camera", "camera index " + std::to_string(spec.index) + " out of range: the scene has " +
                                 std::to_string(n) + (n == 1 ? " camera" : " cameras") +
                                 (n == 0 ? " (use \"auto\" or a camera object)" : " (0 to " + std::to_string(n - 1) + ", in node order)"));
      return file_camera(scene, spec.index, aspect, warnings);
    case CameraSpec::Kind::LookAt: {
      const dvec3 eye = spec.position - scene.origin_in_file;
      return oriented(eye, glm::normalize(spec.look_at - spec.position), spec.up, spec.yfov_deg);
    }
    case CameraSpec::Kind::Fit:
      return framing_camera(scene.world_bounds(), spec.azimuth_deg, spec.elevation_deg, spec.yfov_deg, aspect);
  }
  return framing_camera(scene.world_bounds(), kFramingAzimuthDeg, kFramingElevationDeg, kFramingYfovDeg, aspect);
}

}  // namespace tessera
