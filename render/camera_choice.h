#pragma once
/// Which camera a render looks through: one of the file's cameras, one placed
/// by eye and target, or a view that frames the scene's bounds. A CameraSpec
/// is the validated JSON choice; resolve_camera() turns it into a Camera for
/// one scene and image aspect, without side effects.
///
/// Aspect ratio: the image aspect always comes from the render's width /
/// height. A file camera keeps its vertical extent (perspective yfov,
/// orthographic ymag) and the horizontal one follows the image; when the file
/// gives an aspect ratio (perspective aspectRatio, orthographic xmag / ymag)
/// more than 1% away from the image's, resolve_camera() warns instead of
/// stretching the image or changing yfov.
#include "core/input_error.h"
#include "scene/camera.h"
#include "scene/scene.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace tessera {

/// The framing view's defaults: from the front-right and a little above.
/// glTF has +Y up and its models conventionally face +Z, so azimuth 0 is the
/// model's front; 35° towards +X shows the front and the right side at once
/// (a head-on view of a box is a flat square), and 20° above shows the top
/// without looking down on the model.
inline constexpr double kFramingAzimuthDeg = 35.0;
inline constexpr double kFramingElevationDeg = 20.0;
inline constexpr double kFramingYfovDeg = 40.0;

struct CameraSpec {
  enum class Kind {
    Auto,    ///< the file's first camera; a framing view when it has none
    Index,   ///< Scene::cameras[index] (the file's cameras in node order)
    LookAt,  ///< a perspective camera at `position` looking at `look_at`
    Fit,     ///< a framing view from azimuth_deg / elevation_deg
  };
  Kind kind = Kind::Auto;
  uint32_t index = 0;
  /// LookAt: in the file's coordinates (as the glTF nodes place things), so
  /// the loader's rebase of a far scene does not move the view.
  dvec3 position{0.0, 0.0, 1.0};
  dvec3 look_at{0.0};
  dvec3 up{0.0, 1.0, 0.0};  ///< need not be orthogonal to the view direction, only not parallel
  /// Fit: degrees from +Z towards +X about +Y, and above the XZ plane.
  double azimuth_deg = kFramingAzimuthDeg;
  double elevation_deg = kFramingElevationDeg;
  double yfov_deg = kFramingYfovDeg;  ///< LookAt and Fit: vertical field of view

  bool operator==(const CameraSpec&) const = default;
};

/// Parses the JSON forms
///   "auto" | index | {"position": [x,y,z], "look_at": [x,y,z], "up": [0,1,0], "yfov_deg": 40}
///   | {"fit": true, "azimuth_deg": 35, "elevation_deg": 20, "yfov_deg": 40}
/// (up, yfov_deg, azimuth_deg and elevation_deg optional). Throws InputError
/// naming `field` or the offending member (e.g. "config.camera.position").
[[nodiscard]] CameraSpec parse_camera_spec(const nlohmann::json& j, const std::string& field);
/// The JSON form parse_camera_spec() reads back to the same spec.
[[nodiscard]] nlohmann::json camera_spec_to_json(const CameraSpec& spec);

/// The camera `spec` chooses in `scene` for an image of width / height =
/// `aspect`. Appends to `warnings` what the user should know (a framing view
/// chosen for a scene without camera, an aspect ratio not honoured, other
/// cameras in the file). Throws InputError naming "config.camera" for an
/// index past the scene's cameras or a view that does not fit in float.
[[nodiscard]] Camera resolve_camera(const Scene& scene, const CameraSpec& spec, float aspect,
                                    std::vector<std::string>& warnings);

/// A perspective camera looking at the centre of the sphere around `bounds`
/// from the given direction, at the distance where the sphere just fits both
/// the vertical and the horizontal field of view. Empty bounds frame the unit
/// sphere at the origin.
[[nodiscard]] Camera framing_camera(const AABB& bounds, double azimuth_deg, double elevation_deg, double yfov_deg,
                                    float aspect);

}  // namespace tessera
