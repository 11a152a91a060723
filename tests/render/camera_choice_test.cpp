// The camera choice: the framing view of a scene without camera (every corner
// of the bounds in the image, the bounding sphere touching the frame, for
// several aspects and angles), the file's cameras by index, a look-at
// camera, the JSON forms and their errors, and the render's default of
// "auto" framing a camera-less scene.
#include "render/camera_choice.h"
#include "scheduler/render_scene.h"
#include "support/test_scenes.h"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <limits>

namespace tessera {
namespace {

using nlohmann::json;

constexpr double kDeg = 3.14159265358979323846 / 180.0;

bool contains(const std::vector<std::string>& ws, const std::string& needle) {
  for (const std::string& w : ws)
    if (w.find(needle) != std::string::npos) return true;
  return false;
}

std::string joined(const std::vector<std::string>& ws) {
  std::string s;
  for (const std::string& w : ws) s += "\n  " + w;
  return s;
}

/// Where a world point lands on the film of a perspective camera, (0,0) top
/// left, as generate_ray() maps film positions to directions; z: depth in front.
struct FilmPoint {
  double fx, fy, depth;
};
FilmPoint project(const Camera& cam, const vec3& p, float aspect) {
  const dvec3 q = dvec3(glm::inverse(dmat4(cam.to_world)) * glm::dvec4(dvec3(p), 1.0));
  const double th = std::tan(0.5 * double(cam.yfov));
  const double sx = q.x / -q.z / (th * double(aspect)), sy = q.y / -q.z / th;
  return {0.5 * (sx + 1.0), 0.5 * (1.0 - sy), -q.z};
}

vec3 forward(const Camera& c) { return c.generate_ray(0.5f, 0.5f, 1.0f).direction(); }

/// In double and through atan2: acos of a dot near 1 would lose small angles.
double angle(const vec3& a, const vec3& b) {
  const dvec3 u = glm::normalize(dvec3(a)), v = glm::normalize(dvec3(b));
  return std::atan2(glm::length(glm::cross(u, v)), glm::dot(u, v));
}

using test::box_mesh;

// ---------------------------------------------------------------- framing

struct FramingCase {
  float aspect;
  double azimuth, elevation, yfov;
};

void PrintTo(const FramingCase& c, std::ostream* os) {
  *os << "aspect " << c.aspect << ", azimuth " << c.azimuth << ", elevation " << c.elevation << ", yfov " << c.yfov;
}

class Framing : public ::testing::TestWithParam<FramingCase> {};

TEST_P(Framing, EveryCornerInsideAndTheSphereTouchesTheFrame) {
  const FramingCase fc = GetParam();
  AABB b;
  b.extend(vec3(-3.0f, 0.5f, -1.0f));
  b.extend(vec3(5.0f, 2.0f, 0.25f));
  const Camera cam = framing_camera(b, fc.azimuth, fc.elevation, fc.yfov, fc.aspect);
  ASSERT_EQ(cam.type, Camera::Type::Perspective);
  EXPECT_NEAR(double(cam.yfov), fc.yfov * kDeg, 1e-6);
  const vec3 eye(cam.to_world[3]);
  const vec3 centre = b.center();
  EXPECT_LT(angle(forward(cam), centre - eye), 1e-5) << "looks at the bounds' centre";

  double lo_x = 1.0, hi_x = 0.0, lo_y = 1.0, hi_y = 0.0;
  for (int i = 0; i < 8; ++i) {
    const vec3 c((i & 1) ? b.hi.x : b.lo.x, (i & 2) ? b.hi.y : b.lo.y, (i & 4) ? b.hi.z : b.lo.z);
    const FilmPoint f = project(cam, c, fc.aspect);
    EXPECT_GT(f.depth, 0.0) << "corner " << i << " in front of the camera";
    EXPECT_GE(f.fx, -1e-6) << "corner " << i;
    EXPECT_LE(f.fx, 1.0 + 1e-6) << "corner " << i;
    EXPECT_GE(f.fy, -1e-6) << "corner " << i;
    EXPECT_LE(f.fy, 1.0 + 1e-6) << "corner " << i;
    // The projection is the one generate_ray() inverts.
    const vec3 d = cam.generate_ray(float(f.fx), float(f.fy), fc.aspect).direction();
    EXPECT_LT(angle(d, c - eye), 1e-4) << "corner " << i;
    lo_x = std::min(lo_x, f.fx), hi_x = std::max(hi_x, f.fx), lo_y = std::min(lo_y, f.fy), hi_y = std::max(hi_y, f.fy);
  }
  // The box is not a dot: it spans a good part of the frame.
  EXPECT_GT(std::max(hi_x - lo_x, hi_y - lo_y), 0.3);

  // The sphere around the box touches the narrower pair of frame edges: its
  // angular radius is the half-angle from the centre ray to that edge.
  const double r = 0.5 * glm::length(dvec3(b.hi) - dvec3(b.lo));
  const double sphere = std::asin(r / glm::length(dvec3(centre) - dvec3(eye)));
  const double to_top = angle(cam.generate_ray(0.5f, 0.0f, fc.aspect).direction(), forward(cam));
  const double to_side = angle(cam.generate_ray(0.0f, 0.5f, fc.aspect).direction(), forward(cam));
  EXPECT_NEAR(sphere, std::min(to_top, to_side), 1e-5);
}

INSTANTIATE_TEST_SUITE_P(AspectsAndAngles, Framing,
                         ::testing::Values(FramingCase{1.0f, 35, 20, 40}, FramingCase{16.0f / 9.0f, 35, 20, 40},
                                           FramingCase{0.5f, 35, 20, 40}, FramingCase{3.0f, -120, 60, 25},
                                           FramingCase{0.3f, 200, -45, 90}, FramingCase{1.25f, 0, 0, 10}));

TEST(Framing, DirectionIsFrontRightAboveWithYUp) {
  AABB b;
  b.extend(vec3(-1.0f));
  b.extend(vec3(1.0f));
  const Camera cam = framing_camera(b, kFramingAzimuthDeg, kFramingElevationDeg, kFramingYfovDeg, 1.0f);
  const vec3 eye(cam.to_world[3]);
  EXPECT_GT(eye.z, 0.0f) << "in front (+Z)";
  EXPECT_GT(eye.x, 0.0f) << "to the right (+X)";
  EXPECT_GT(eye.y, 0.0f) << "above";
  EXPECT_NEAR(std::atan2(double(eye.x), double(eye.z)), 35.0 * kDeg, 1e-5);
  EXPECT_NEAR(std::asin(double(eye.y) / double(glm::length(eye))), 20.0 * kDeg, 1e-5);
  // Image up is world +Y's side, and image right has no vertical tilt.
  EXPECT_GT(cam.generate_ray(0.5f, 0.0f, 1.0f).direction().y, forward(cam).y);
  EXPECT_NEAR(vec3(cam.to_world[0]).y, 0.0f, 1e-6f);
}

TEST(Framing, EmptyBoundsGiveAFiniteCamera) {
  const Camera cam = framing_camera(AABB{}, kFramingAzimuthDeg, kFramingElevationDeg, kFramingYfovDeg, 1.5f);
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) EXPECT_TRUE(std::isfinite(cam.to_world[c][r]));
  EXPECT_LT(angle(forward(cam), -vec3(cam.to_world[3])), 1e-5) << "looks at the origin";
  std::vector<std::string> w;
  const Camera empty_scene = resolve_camera(Scene{}, CameraSpec{}, 1.5f, w);
  EXPECT_TRUE(is_finite(vec3(empty_scene.to_world[3])));
  EXPECT_TRUE(is_finite(empty_scene.generate_ray(0.1f, 0.9f, 1.5f).direction()));
}

// ---------------------------------------------------------------- resolve

/// A box with no camera (as most sample models come).
Scene camera_less_box() {
  test::GltfBuilder b;
  b.node(box_mesh(b, vec3(-1.0f, 0.0f, -0.5f), vec3(1.0f, 1.0f, 0.5f), b.material(vec3(0.5f), vec3(1.0f))));
  return b.load();
}

/// Like the Cameras sample: a perspective then an orthographic camera.
Scene two_camera_box() {
  test::GltfBuilder b;
  b.node(box_mesh(b, vec3(-1.0f), vec3(1.0f), b.material(vec3(0.5f), vec3(1.0f))));
  b.perspective_camera(glm::translate(mat4(1.0f), vec3(0.5f, 0.5f, 3.0f)), 0.66f);
  b.orthographic_camera(glm::translate(mat4(1.0f), vec3(0.0f, 0.0f, 4.0f)), 1.5f, 1.0f);
  return b.load();
}

TEST(ResolveCamera, AutoFramesACameraLessSceneAndSaysHowToChange) {
  const Scene s = camera_less_box();
  ASSERT_TRUE(s.cameras.empty());
  std::vector<std::string> w;
  const Camera cam = resolve_camera(s, CameraSpec{}, 2.0f, w);
  EXPECT_TRUE(contains(w, "no camera")) << joined(w);
  EXPECT_TRUE(contains(w, "config key camera")) << joined(w);
  EXPECT_TRUE(contains(w, "azimuth 35")) << joined(w);
  const Camera expected = framing_camera(s.world_bounds(), 35.0, 20.0, 40.0, 2.0f);
  EXPECT_EQ(cam.to_world, expected.to_world);
  EXPECT_EQ(cam.yfov, expected.yfov);

  CameraSpec fit;
  fit.kind = CameraSpec::Kind::Fit;
  fit.azimuth_deg = -90.0;
  fit.elevation_deg = 0.0;
  std::vector<std::string> w2;
  const Camera side = resolve_camera(s, fit, 2.0f, w2);
  EXPECT_TRUE(w2.empty()) << "a chosen view warns of nothing:" << joined(w2);
  EXPECT_LT(angle(forward(side), vec3(1, 0, 0)), 1e-5) << "from −X looking towards +X";
}

TEST(ResolveCamera, AutoTakesTheFirstFileCameraAndAnIndexAnother) {
  const Scene s = two_camera_box();
  ASSERT_EQ(s.cameras.size(), 2u);
  std::vector<std::string> w;
  const Camera first = resolve_camera(s, CameraSpec{}, 1.0f, w);
  EXPECT_EQ(first.type, Camera::Type::Perspective);
  EXPECT_FLOAT_EQ(first.yfov, 0.66f);
  EXPECT_EQ(vec3(first.to_world[3]), vec3(0.5f, 0.5f, 3.0f));
  EXPECT_TRUE(contains(w, "2 cameras")) << joined(w);
  EXPECT_FALSE(contains(w, "no camera")) << joined(w);

  CameraSpec one;
  one.kind = CameraSpec::Kind::Index;
  one.index = 1;
  w.clear();
  const Camera ortho = resolve_camera(s, one, 1.5f, w);
  EXPECT_EQ(ortho.type, Camera::Type::Orthographic);
  EXPECT_FLOAT_EQ(ortho.ymag, 1.0f);
  EXPECT_TRUE(w.empty()) << "xmag / ymag = 1.5 is the image's aspect:" << joined(w);
  w.clear();
  (void)resolve_camera(s, one, 1.0f, w);
  EXPECT_TRUE(contains(w, "camera 1")) << joined(w);
  EXPECT_TRUE(contains(w, "aspect ratio 1.5")) << joined(w);

  one.index = 2;
  try {
    (void)resolve_camera(s, one, 1.0f, w);
    ADD_FAILURE() << "index 2 of 2 cameras resolved";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "config.camera");
    EXPECT_NE(std::string(e.what()).find("camera index 2 out of range"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("2 cameras"), std::string::npos) << e.what();
  }
  one.index = 0;
  try {
    (void)resolve_camera(camera_less_box(), one, 1.0f, w);
    ADD_FAILURE() << "index 0 of no cameras resolved";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "config.camera");
    EXPECT_NE(std::string(e.what()).find("0 cameras"), std::string::npos) << e.what();
  }
}

TEST(ResolveCamera, LookAtForwardUpAndTheRebase) {
  const CameraSpec spec = parse_camera_spec(
      json{{"position", {4.0, 3.0, 5.0}}, {"look_at", {1.0, 0.0, 1.0}}, {"up", {0.0, 2.0, 0.5}}, {"yfov_deg", 30}},
      "config.camera");
  ASSERT_EQ(spec.kind, CameraSpec::Kind::LookAt);
  Scene s;
  std::vector<std::string> w;
  const Camera cam = resolve_camera(s, spec, 1.0f, w);
  EXPECT_TRUE(w.empty()) << joined(w);
  EXPECT_EQ(cam.type, Camera::Type::Perspective);
  EXPECT_NEAR(double(cam.yfov), 30.0 * kDeg, 1e-6);
  EXPECT_EQ(vec3(cam.to_world[3]), vec3(4, 3, 5));
  EXPECT_LT(angle(forward(cam), vec3(-3, -3, -4)), 1e-6);
  // Image up is the part of `up` orthogonal to the view; right is orthogonal to both.
  const vec3 f = glm::normalize(vec3(-3, -3, -4)), up = glm::normalize(vec3(0, 2, 0.5f));
  const vec3 y(cam.to_world[1]), x(cam.to_world[0]);
  EXPECT_NEAR(glm::dot(y, f), 0.0f, 1e-6f);
  EXPECT_NEAR(glm::dot(x, up), 0.0f, 1e-6f);
  EXPECT_GT(glm::dot(y, up), 0.0f);
  EXPECT_GT(cam.generate_ray(0.5f, 0.0f, 1.0f).direction().y, forward(cam).y) << "image top towards up";
  // The position is in the file's coordinates: a rebased scene moves it too.
  s.origin_in_file = dvec3(1e5, 0.0, -2e5);
  const Camera rebased = resolve_camera(s, spec, 1.0f, w);
  EXPECT_EQ(vec3(rebased.to_world[3]), vec3(dvec3(4, 3, 5) - s.origin_in_file));
  EXPECT_EQ(mat3(rebased.to_world), mat3(cam.to_world));
}

// ---------------------------------------------------------------- parsing

void expect_parse_error(const json& j, const std::string& field, const std::string& needle) {
  try {
    (void)parse_camera_spec(j, "config.camera");
    ADD_FAILURE() << j.dump() << " parsed";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), field) << j.dump() << ": " << e.what();
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << j.dump() << ": " << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  }
}

TEST(CameraSpecJson, FormsAndDefaults) {
  EXPECT_EQ(parse_camera_spec("auto", "config.camera").kind, CameraSpec::Kind::Auto);
  const CameraSpec i = parse_camera_spec(3, "config.camera");
  EXPECT_EQ(i.kind, CameraSpec::Kind::Index);
  EXPECT_EQ(i.index, 3u);
  EXPECT_EQ(parse_camera_spec(2.0, "config.camera").index, 2u);
  const CameraSpec f = parse_camera_spec(json{{"fit", true}}, "config.camera");
  EXPECT_EQ(f.kind, CameraSpec::Kind::Fit);
  EXPECT_EQ(f.azimuth_deg, kFramingAzimuthDeg);
  EXPECT_EQ(f.elevation_deg, kFramingElevationDeg);
  EXPECT_EQ(f.yfov_deg, kFramingYfovDeg);
  const CameraSpec l = parse_camera_spec(json{{"position", {0, 0, 5}}, {"look_at", {0, 0, 0}}}, "config.camera");
  EXPECT_EQ(l.up, dvec3(0, 1, 0));
  EXPECT_EQ(l.yfov_deg, kFramingYfovDeg);
  EXPECT_EQ(RenderConfig().camera, CameraSpec{}) << "a render's default is auto";

  CameraSpec fit;
  fit.kind = CameraSpec::Kind::Fit;
  fit.azimuth_deg = -12.5;
  fit.elevation_deg = 70.0;
  fit.yfov_deg = 25.0;
  CameraSpec look;
  look.kind = CameraSpec::Kind::LookAt;
  look.position = dvec3(1, 2, 3);
  look.look_at = dvec3(-1, 0.5, 0);
  look.up = dvec3(0, 0, 1);
  look.yfov_deg = 60.0;
  for (const CameraSpec& s : {CameraSpec{}, i, fit, look})
    EXPECT_EQ(parse_camera_spec(camera_spec_to_json(s), "config.camera"), s) << camera_spec_to_json(s).dump();
}

TEST(CameraSpecJson, ErrorsNameTheField) {
  const json eye = {0.0, 0.0, 5.0}, origin = {0.0, 0.0, 0.0};
  expect_parse_error("front", "config.camera", "\"auto\"");
  expect_parse_error(true, "config.camera", "got true");
  expect_parse_error(nullptr, "config.camera", "got null");
  expect_parse_error(json::array({1, 2}), "config.camera", "got [1,2]");
  expect_parse_error(-1, "config.camera", ">= 0");
  expect_parse_error(1.5, "config.camera", "integer");
  expect_parse_error(1e12, "config.camera", "too large");
  expect_parse_error(json::object(), "config.camera.position", "required");
  expect_parse_error(json{{"position", eye}}, "config.camera.look_at", "required");
  expect_parse_error(json{{"position", {0.0, 0.0, "5"}}, {"look_at", origin}}, "config.camera.position[2]", "number");
  expect_parse_error(json{{"position", {0.0, 5.0}}, {"look_at", origin}}, "config.camera.position", "[x, y, z]");
  expect_parse_error(json{{"position", eye}, {"look_at", "origin"}}, "config.camera.look_at", "[x, y, z]");
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  expect_parse_error(json{{"position", {nan, 0.0, 5.0}}, {"look_at", origin}}, "config.camera.position[0]", "finite");
  expect_parse_error(json{{"position", eye}, {"look_at", {0.0, inf, 0.0}}}, "config.camera.look_at[1]", "finite");
  expect_parse_error(json{{"position", {1e39, 0.0, 5.0}}, {"look_at", origin}}, "config.camera.position[0]", "float");
  expect_parse_error(json{{"position", eye}, {"look_at", eye}}, "config.camera.look_at", "differ from position");
  expect_parse_error(json{{"position", {0.0, 5.0, 0.0}}, {"look_at", origin}}, "config.camera.up", "parallel");
  expect_parse_error(json{{"position", eye}, {"look_at", origin}, {"up", {0.0, 0.0, -2.0}}}, "config.camera.up", "parallel");
  expect_parse_error(json{{"position", eye}, {"look_at", origin}, {"up", origin}}, "config.camera.up", "zero");
  for (double bad : {0.0, 180.0, -10.0, 400.0})
    expect_parse_error(json{{"position", eye}, {"look_at", origin}, {"yfov_deg", bad}}, "config.camera.yfov_deg", "(0, 180)");
  expect_parse_error(json{{"position", eye}, {"look_at", origin}, {"yfov_deg", "wide"}}, "config.camera.yfov_deg", "number");
  expect_parse_error(json{{"position", eye}, {"look_at", origin}, {"fov", 40}, {"zoom", 2}}, "config.camera.fov",
                     "'fov', 'zoom'");
  expect_parse_error(json{{"fit", false}}, "config.camera.fit", "expected true");
  expect_parse_error(json{{"fit", 1}}, "config.camera.fit", "expected true");
  expect_parse_error(json{{"fit", true}, {"position", eye}}, "config.camera.position", "unknown key");
  expect_parse_error(json{{"fit", true}, {"elevation_deg", 90.0}}, "config.camera.elevation_deg", "(-90, 90)");
  expect_parse_error(json{{"fit", true}, {"azimuth_deg", "left"}}, "config.camera.azimuth_deg", "number");
  expect_parse_error(json{{"fit", true}, {"yfov_deg", 0}}, "config.camera.yfov_deg", "(0, 180)");
  // The field is the caller's: the server may nest the config.
  try {
    (void)parse_camera_spec(json{{"fit", true}, {"elevation_deg", -95}}, "job.config.camera");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "job.config.camera.elevation_deg");
  }
}

// ---------------------------------------------------------------- render

TEST(RenderCamera, ACameraLessSceneRendersFramedAndTheStatsSaySo) {
  const Scene s = camera_less_box();
  RenderConfig cfg;
  cfg.width = 40;
  cfg.height = 24;
  cfg.spp = {1, 1};
  cfg.max_depth = 0;
  cfg.threads = 1;
  ArenaPool pool;
  const RenderResult r = render_scene(pool, s, cfg);
  EXPECT_TRUE(contains(r.stats.warnings, "no camera")) << joined(r.stats.warnings);
  // The emissive box fills the middle and leaves the corners to the background.
  EXPECT_GT(r.film.at(20, 12).mean(0), 0.5);
  EXPECT_EQ(r.film.at(0, 0).mean(0), 0.0);
  EXPECT_EQ(r.film.at(39, 23).mean(0), 0.0);
  int lit = 0;
  for (const FilmPixel& p : r.film.pixels()) lit += p.mean(0) > 0.0;
  EXPECT_GT(lit, 40 * 24 / 10) << "the box is not a speck";

  const Scene cams = two_camera_box();
  cfg.camera.kind = CameraSpec::Kind::Index;
  cfg.camera.index = 1;
  cfg.width = 24;  // the orthographic camera's xmag / ymag: no aspect warning
  cfg.height = 16;
  const RenderResult ortho = render_scene(pool, cams, cfg);
  EXPECT_FALSE(contains(ortho.stats.warnings, "camera")) << joined(ortho.stats.warnings);
  cfg.camera.index = 5;
  EXPECT_THROW((void)render_scene(pool, cams, cfg), InputError);
}

}  // namespace
}  // namespace tessera
