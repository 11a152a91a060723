#include "io/gltf_materials.h"

#include "io/texture_decode.h"

#include <tiny_gltf.h>

#include <initializer_list>

namespace tessera::gltf {

bool known_material_extension(const std::string& e) {
  return e == "KHR_materials_emissive_strength" || e == "KHR_materials_ior" || e == "KHR_materials_transmission" ||
         e == "KHR_materials_volume" || e == "KHR_materials_specular" || e == "KHR_materials_clearcoat" ||
         e == "KHR_materials_sheen";
}

namespace {

std::string idx(const char* array, int i) { return std::string(array) + "[" + std::to_string(i) + "]"; }


TextureWrap wrap_mode(int gl) {
  switch (gl) {
    case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE: return TextureWrap::Clamp;
    case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT: return TextureWrap::Mirror;
    default: return TextureWrap::Repeat;
  }
}

}  // namespace

MaterialConverter::MaterialConverter(const tinygltf::Model& m, std::string name, const LoadOptions& opt, Scene& out,
                                     SceneBudget& budget, bool decode, WarnFn warn, ReadFn read)
    : m_(m),
      name_(std::move(name)),
      opt_(opt),
      out_(out),
      budget_(budget),
      decode_(decode),
      warn_(std::move(warn)),
      read_(std::move(read)) {}

void MaterialConverter::fail(const std::string& field, const std::string& msg) const {
  throw InputError(InputError::Kind::Invalid, name_ + ": " + field, msg);
}

uint32_t MaterialConverter::material(int gi) {
  if (gi < 0) {
    if (default_material_ < 0) {
      // glTF 3.9.2: no material means white, metallic 1, roughness 1.
      Material mat;
      mat.name = "default";
      mat.base_color = vec3(1.0f);
      mat.metallic = 1.0f;
      mat.roughness = 1.0f;
      mat.lambert = false;
      default_material_ = int(out_.materials.size());
      out_.materials.push_back(mat);
    }
    return uint32_t(default_material_);
  }
  if (auto it = material_map_.find(gi); it != material_map_.end()) return it->second;
  if (gi >= int(m_.materials.size())) fail("materials", "material index " + std::to_string(gi) + " out of range");
  const tinygltf::Material& g = m_.materials[gi];
  const std::string f = idx("materials", gi) + (g.name.empty() ? "" : " '" + g.name + "'");
  Material mat = convert(g, f);
  const uint32_t id = uint32_t(out_.materials.size());
  out_.materials.push_back(std::move(mat));
  material_map_[gi] = id;
  return id;
}

bool MaterialConverter::fully_transparent(uint32_t id, bool vertex_alpha) const {
  const Material& m = out_.materials[id];
  if (m.alpha_mode != AlphaMode::Mask) return false;
  // With a constant alpha the test has one answer for every hit; alpha 0
  // stays 0 whatever a texture or vertex colour multiplies it by.
  if (!m.base_color_tex.used() && !vertex_alpha) return m.alpha < m.alpha_cutoff;
  return m.alpha <= 0.0f && m.alpha_cutoff > 0.0f;
}

bool MaterialConverter::needs_alpha_test(uint32_t id, bool vertex_alpha) const {
  const Material& m = out_.materials[id];
  return m.alpha_mode == AlphaMode::Mask && (m.base_color_tex.used() || vertex_alpha) && !fully_transparent(id, vertex_alpha);
}

Material MaterialConverter::convert(const tinygltf::Material& g, const std::string& f) {
  Material mat;
  mat.name = g.name;
  auto finite01 = [&](double v, const std::string& field) {
    if (!std::isfinite(v)) fail(f + "." + field, "not finite");
    return float(std::clamp(v, 0.0, 1.0));
  };
  const auto& pbr = g.pbrMetallicRoughness;
  if (pbr.baseColorFactor.size() != 4) fail(f + ".pbrMetallicRoughness.baseColorFactor", "expected 4 numbers");
  mat.base_color = vec3(finite01(pbr.baseColorFactor[0], "pbrMetallicRoughness.baseColorFactor"),
                        finite01(pbr.baseColorFactor[1], "pbrMetallicRoughness.baseColorFactor"),
                        finite01(pbr.baseColorFactor[2], "pbrMetallicRoughness.baseColorFactor"));
  mat.alpha = finite01(pbr.baseColorFactor[3], "pbrMetallicRoughness.baseColorFactor");
  mat.metallic = finite01(pbr.metallicFactor, "pbrMetallicRoughness.metallicFactor");
  mat.roughness = finite01(pbr.roughnessFactor, "pbrMetallicRoughness.roughnessFactor");
  mat.double_sided = g.doubleSided;

  if (pbr.baseColorTexture.index >= 0)
    mat.base_color_tex = slot(pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord, pbr.baseColorTexture.extensions,
                              true, f + ".pbrMetallicRoughness.baseColorTexture");
  if (pbr.metallicRoughnessTexture.index >= 0)
    mat.metallic_roughness_tex =
        slot(pbr.metallicRoughnessTexture.index, pbr.metallicRoughnessTexture.texCoord,
             pbr.metallicRoughnessTexture.extensions, false, f + ".pbrMetallicRoughness.metallicRoughnessTexture");
  if (g.normalTexture.index >= 0) {
    mat.normal_tex = slot(g.normalTexture.index, g.normalTexture.texCoord, g.normalTexture.extensions, false,
                          f + ".normalTexture");
    if (!std::isfinite(g.normalTexture.scale)) fail(f + ".normalTexture.scale", "not finite");
    mat.normal_scale = float(g.normalTexture.scale);
  }
  if (g.emissiveTexture.index >= 0)
    mat.emissive_tex =
        slot(g.emissiveTexture.index, g.emissiveTexture.texCoord, g.emissiveTexture.extensions, true, f + ".emissiveTexture");
  if (g.occlusionTexture.index >= 0)
    warn_(f + ": occlusionTexture ignored (a path tracer computes occlusion; baked AO would darken twice)");

  if (g.alphaMode == "MASK" || g.alphaMode == "BLEND") {
    if (!std::isfinite(g.alphaCutoff) || g.alphaCutoff < 0.0) fail(f + ".alphaCutoff", "must be a finite number >= 0");
    mat.alpha_mode = AlphaMode::Mask;
    mat.alpha_cutoff = g.alphaMode == "MASK" ? float(g.alphaCutoff) : 0.5f;
    if (g.alphaMode == "BLEND")
      warn_(f + ": alphaMode BLEND rendered as MASK with cutoff 0.5 (no partial transparency)");
  } else if (g.alphaMode != "OPAQUE" && !g.alphaMode.empty()) {
    fail(f + ".alphaMode", "'" + g.alphaMode + "' is not OPAQUE, MASK or BLEND");
  }

  float strength = 1.0f;
  bool has_ior = false, has_transmission = false, has_specular = false;
  // Named references, not a structured binding: lambdas below capture them
  // (clang before 16 cannot capture a binding).
  for (const auto& entry : g.extensions) {
    const std::string& ext = entry.first;
    const tinygltf::Value& v = entry.second;
    const std::string ef = f + ".extensions." + ext;
    auto number = [&](const char* key, double def) {
      if (!v.IsObject() || !v.Has(key)) return def;
      const tinygltf::Value& x = v.Get(key);
      if (!x.IsNumber() || !std::isfinite(x.GetNumberAsDouble())) fail(ef + "." + key, "expected a finite number");
      return x.GetNumberAsDouble();
    };
    auto unit = [&](const char* key, double def) {
      const double x = number(key, def);
      if (x < 0.0 || x > 1.0) fail(ef + "." + key, "must be in [0, 1]");
      return float(x);
    };
    auto colour = [&](const char* key, vec3 def, double max) {
      if (!v.IsObject() || !v.Has(key)) return def;
      const tinygltf::Value& x = v.Get(key);
      if (!x.IsArray() || x.ArrayLen() != 3) fail(ef + "." + key, "expected 3 numbers");
      vec3 c;
      for (int i = 0; i < 3; ++i) {
        const tinygltf::Value& e = x.Get(i);
        const double d = e.IsNumber() ? e.GetNumberAsDouble() : -1.0;
        if (!std::isfinite(d) || d < 0.0 || d > max)
          fail(ef + "." + key + "[" + std::to_string(i) + "]", "must be a number in [0, " + (max > 1.0 ? std::string("1e6") : std::string("1")) + "]");
        c[i] = float(d);
      }
      return c;
    };
    // Textures of the layer extensions are not read: their factors apply everywhere.
    auto ignored_textures = [&](std::initializer_list<const char*> keys) {
      for (const char* k : keys)
        if (v.IsObject() && v.Has(k)) warn_(f + ": " + ext + " " + k + " ignored (its factor applies everywhere)");
    };
    if (ext == "KHR_materials_emissive_strength") {
      strength = float(number("emissiveStrength", 1.0));
      if (!(strength >= 0.0f)) fail(ef + ".emissiveStrength", "must be a finite number >= 0");
    } else if (ext == "KHR_materials_ior") {
      const double ior = number("ior", 1.5);
      // The extension allows 0 as a stand-in for an infinite index; treat it as a mirror-like 100.
      if (!(ior == 0.0 || ior >= 1.0)) fail(ef + ".ior", "must be >= 1 (or 0)");
      mat.ior = float(ior == 0.0 ? 100.0 : std::clamp(ior, 1.0001, 100.0));
      has_ior = true;
    } else if (ext == "KHR_materials_transmission") {
      const double t = number("transmissionFactor", 0.0);
      if (t < 0.0 || t > 1.0) fail(ef + ".transmissionFactor", "must be in [0, 1]");
      mat.transmission = float(t);
      has_transmission = t > 0.0;
      if (v.IsObject() && v.Has("transmissionTexture"))
        warn_(f + ": transmissionTexture ignored (the transmissionFactor applies everywhere)");
    } else if (ext == "KHR_materials_volume") {
      const double thickness = number("thicknessFactor", 0.0);
      if (thickness < 0.0) fail(ef + ".thicknessFactor", "must be >= 0");
      mat.thin_walled = !(thickness > 0.0);
      if (v.IsObject() && (v.Has("attenuationDistance") || v.Has("attenuationColor")))
        warn_(f + ": KHR_materials_volume attenuation ignored (the volume is clear)");
      if (v.IsObject() && v.Has("thicknessTexture")) warn_(f + ": KHR_materials_volume thicknessTexture ignored");
    } else if (ext == "KHR_materials_specular") {
      mat.specular = unit("specularFactor", 1.0);
      mat.specular_color = colour("specularColorFactor", vec3(1.0f), 1e6);
      has_specular = mat.specular != 1.0f || mat.specular_color != vec3(1.0f);
      ignored_textures({"specularTexture", "specularColorTexture"});
    } else if (ext == "KHR_materials_clearcoat") {
      mat.clearcoat = unit("clearcoatFactor", 0.0);
      mat.clearcoat_roughness = unit("clearcoatRoughnessFactor", 0.0);
      ignored_textures({"clearcoatTexture", "clearcoatRoughnessTexture", "clearcoatNormalTexture"});
    } else if (ext == "KHR_materials_sheen") {
      mat.sheen_color = colour("sheenColorFactor", vec3(0.0f), 1.0);
      mat.sheen_roughness = unit("sheenRoughnessFactor", 0.0);
      ignored_textures({"sheenColorTexture", "sheenRoughnessTexture"});
    } else if (!known_material_extension(ext)) {
      warn_(f + ": extension '" + ext + "' not supported, ignored");
    }
  }
  if (g.emissiveFactor.size() == 3) {
    mat.emission = vec3(float(g.emissiveFactor[0]), float(g.emissiveFactor[1]), float(g.emissiveFactor[2])) * strength;
    if (!is_finite(mat.emission) || glm::any(glm::lessThan(mat.emission, vec3(0.0f))))
      fail(f + ".emissiveFactor", "must be finite and >= 0");
  } else if (!g.emissiveFactor.empty()) {
    fail(f + ".emissiveFactor", "expected 3 numbers");
  }
  if (has_transmission && mat.alpha_mode == AlphaMode::Mask && mat.alpha < 1.0f)
    warn_(f + ": alpha and transmission together: alpha is tested, transmission applies where the surface remains");
  // Scenes' convention (scenes/README.md): a fully rough non-metal without
  // further specular data is exactly Lambertian.
  mat.lambert = mat.metallic == 0.0f && mat.roughness == 1.0f && !mat.metallic_roughness_tex.used() && !has_ior &&
                !has_transmission && !has_specular && !mat.layered();
  return mat;
}

TextureSlot MaterialConverter::slot(int index, int texcoord, const std::map<std::string, tinygltf::Value>& ext,
                                    bool srgb, const std::string& field) {
  TextureSlot s;
  if (index >= int(m_.textures.size())) fail(field + ".index", "texture index " + std::to_string(index) + " out of range");
  const tinygltf::Texture& t = m_.textures[index];
  const std::string tf = idx("textures", index);
  if (t.source < 0) {
    std::string why = "it has no source image";
    for (const auto& [e, v] : t.extensions) {
      (void)v;
      why = "its image is in extension " + e + "'s format, which is not supported";
    }
    warn_(field + ": " + tf + " ignored: " + why);
    return s;
  }
  if (t.source >= int(m_.images.size())) fail(tf + ".source", "image index " + std::to_string(t.source) + " out of range");
  for (const auto& entry : ext) {
    const std::string& e = entry.first;
    const tinygltf::Value& v = entry.second;  // captured below: see convert()
    if (e != "KHR_texture_transform") {
      warn_(field + ": extension '" + e + "' ignored");
      continue;
    }
    const std::string xf = field + ".extensions.KHR_texture_transform";
    if (!v.IsObject()) fail(xf, "expected an object");
    auto pair = [&](const char* key, vec2 def) {
      if (!v.Has(key)) return def;
      const tinygltf::Value& a = v.Get(key);
      if (!a.IsArray() || a.ArrayLen() != 2 || !a.Get(0).IsNumber() || !a.Get(1).IsNumber())
        fail(xf + "." + key, "expected two numbers");
      const vec2 r(float(a.Get(0).GetNumberAsDouble()), float(a.Get(1).GetNumberAsDouble()));
      if (!std::isfinite(r.x) || !std::isfinite(r.y)) fail(xf + "." + key, "not finite");
      return r;
    };
    const vec2 offset = pair("offset", vec2(0.0f));
    const vec2 scale = pair("scale", vec2(1.0f));
    float rotation = 0.0f;
    if (v.Has("rotation")) {
      const tinygltf::Value& r = v.Get("rotation");
      if (!r.IsNumber() || !std::isfinite(r.GetNumberAsDouble())) fail(xf + ".rotation", "expected a finite number");
      rotation = float(r.GetNumberAsDouble());
    }
    if (v.Has("texCoord")) {
      const tinygltf::Value& tc = v.Get("texCoord");
      if (!tc.IsInt()) fail(xf + ".texCoord", "expected an integer");
      texcoord = tc.Get<int>();
    }
    // uv' = T·R·S·uv. R turns UVs counter-clockwise in glTF's y-down UV
    // space (glTF issue #1563; as three.js, Babylon.js, Blender and the
    // TextureTransformTest sample model do).
    const float c = std::cos(rotation), sn = std::sin(rotation);
    s.has_transform = offset != vec2(0.0f) || scale != vec2(1.0f) || rotation != 0.0f;
    s.m[0] = c * scale.x;
    s.m[1] = -sn * scale.x;
    s.m[2] = sn * scale.y;
    s.m[3] = c * scale.y;
    s.m[4] = offset.x;
    s.m[5] = offset.y;
  }
  if (texcoord < 0 || texcoord > 1) {
    warn_(field + ": TEXCOORD_" + std::to_string(texcoord) + " not supported (only sets 0 and 1): texture ignored");
    return TextureSlot{};
  }
  s.texcoord = uint8_t(texcoord);
  s.srgb = srgb;
  if (t.sampler >= 0) {
    if (t.sampler >= int(m_.samplers.size())) fail(tf + ".sampler", "sampler index " + std::to_string(t.sampler) + " out of range");
    const tinygltf::Sampler& smp = m_.samplers[t.sampler];
    s.wrap_s = wrap_mode(smp.wrapS);
    s.wrap_t = wrap_mode(smp.wrapT);
    s.nearest = smp.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST;
    if (smp.minFilter >= TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_NEAREST && smp.minFilter <= TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR)
      warn_("mipmapped minification not supported: textures are filtered bilinearly at full resolution "
            "(minified detail is averaged by the pixel samples instead)");
  }
  s.image = image(t.source, tf + ".source");
  if (s.image < 0) return TextureSlot{};
  return s;
}

int32_t MaterialConverter::image(int ii, const std::string& field) {
  if (auto it = image_map_.find(ii); it != image_map_.end()) return it->second;
  const tinygltf::Image& img = m_.images[ii];
  const std::string f = idx("images", ii) + (img.name.empty() ? "" : " '" + img.name + "'");
  std::span<const uint8_t> bytes;
  std::vector<uint8_t> file;
  std::string why = "no image data";
  if (img.bufferView >= 0) {
    if (img.bufferView >= int(m_.bufferViews.size())) fail(f + ".bufferView", "out of range");
    const tinygltf::BufferView& bv = m_.bufferViews[img.bufferView];
    if (bv.buffer < 0 || bv.buffer >= int(m_.buffers.size())) fail(idx("bufferViews", img.bufferView) + ".buffer", "out of range");
    const tinygltf::Buffer& buf = m_.buffers[bv.buffer];
    if (bv.byteOffset > buf.data.size() || bv.byteLength > buf.data.size() - bv.byteOffset)
      fail(idx("bufferViews", img.bufferView), "overruns its buffer");
    bytes = std::span<const uint8_t>(buf.data.data() + bv.byteOffset, bv.byteLength);
  } else if (img.as_is && !img.image.empty()) {
    bytes = std::span<const uint8_t>(img.image.data(), img.image.size());  // a data: URI
  } else if (!img.uri.empty()) {
    // A file beside the scene, read only now that a used material needs it.
    why = "'" + img.uri + "' " + (read_ ? read_(img.uri, file) : std::string("cannot be read (no file access)"));
    if (!file.empty()) bytes = std::span<const uint8_t>(file.data(), file.size());
  }
  int32_t id = -1;
  if (bytes.empty()) {
    warn_(f + ": " + why + ": texture ignored");
  } else {
    TextureImage tex;
    tex.name = img.name.empty() ? (img.uri.empty() || img.uri.rfind("data:", 0) == 0 ? f : img.uri) : img.name;
    std::string note;
    const ImageLimits limits{opt_.max_texture_dimension, opt_.max_texture_pixels};
    // The header first: its size is charged before a pixel is decoded.
    ImageHeader header;
    std::string err = read_image_header(bytes, limits, header);
    if (err.empty() && texture_bytes_ + header.rgba_bytes() > opt_.max_texture_bytes) {
      warn_(f + ": the scene's textures would exceed " + std::to_string(opt_.max_texture_bytes) +
            " bytes: texture ignored");
    } else if (err.empty()) {
      budget_.charge(header.decode_bytes(), f,
                     std::to_string(header.width) + "x" + std::to_string(header.height) + " pixels decoded");
      if (decode_) {
        err = decode_image(bytes, limits, tex, note);
      } else {  // a check: the size as the header says, no pixels
        tex.width = header.width;
        tex.height = header.height;
      }
      if (err.empty()) {
        if (!note.empty()) warn_(f + ": " + note.substr(0, note.size() - 2));
        texture_bytes_ += header.rgba_bytes();
        id = int32_t(out_.textures.size());
        out_.textures.push_back(std::move(tex));
      }
    }
    if (!err.empty()) warn_(f + ": " + err + ": texture ignored");
  }
  (void)field;
  image_map_[ii] = id;
  return id;
}

}  // namespace tessera::gltf
