#pragma once
/// Pinhole perspective and orthographic cameras in glTF's convention: the
/// camera looks down its local −z with +y up; the image aspect comes from
/// the render size, not from the file.
#include "core/math.h"
#include "core/ray.h"

namespace tessera {

struct Camera {
  enum class Type { Perspective, Orthographic };
  Type type = Type::Perspective;
  mat4 to_world{1.0f};   ///< rigid part of the camera node's world transform
  float yfov = 0.6981317f;  ///< radians, perspective
  float ymag = 1.0f;        ///< half height of the view volume, orthographic
  float znear = 0.0f;
  /// The file's width / height for this camera (perspective aspectRatio, or
  /// orthographic xmag / ymag); 0 when not given. Recorded, not obeyed: the
  /// image aspect always comes from the render size (see render/camera_choice.h).
  float aspect_ratio = 0.0f;
  int node = -1;  ///< glTF node that placed it, for messages; −1 when not from a file

  /// tan(yfov / 2), the image plane's half height at distance 1: a render
  /// takes it once, not per camera ray (tanf per ray would be 2% of a render).
  [[nodiscard]] float tan_half_yfov() const { return std::tan(0.5f * yfov); }

  /// Ray through film position (fx, fy) in [0,1]^2, y down (row 0 is the top).
  [[nodiscard]] Ray generate_ray(float fx, float fy, float aspect) const {
    return generate_ray(fx, fy, aspect, tan_half_yfov());
  }
  /// The same with tan_half_yfov() given.
  [[nodiscard]] Ray generate_ray(float fx, float fy, float aspect, float tan_half) const {
    const float sx = 2.0f * fx - 1.0f;
    const float sy = 1.0f - 2.0f * fy;
    const vec3 eye = vec3(to_world[3]);
    if (type == Type::Perspective) {
      const float th = tan_half;
      const vec3 d_cam(sx * th * aspect, sy * th, -1.0f);
      const vec3 d = glm::normalize(mat3(to_world) * d_cam);
      return Ray(eye, d);
    }
    const vec3 o_cam(sx * ymag * aspect, sy * ymag, 0.0f);
    const vec3 o = vec3(to_world * vec4(o_cam, 1.0f));
    const vec3 d = glm::normalize(mat3(to_world) * vec3(0.0f, 0.0f, -1.0f));
    return Ray(o, d);
  }
};

}  // namespace tessera
