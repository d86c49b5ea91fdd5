#include "gltf_json.hpp"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "asset_load.hpp"

namespace lobefx {
namespace {

std::uint32_t le32(const std::string& b, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(b[at + static_cast<std::size_t>(i)]);
  return v;
}

// The JSON text of a .gltf, or the first chunk of a .glb (its JSON chunk).
std::string json_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::string b((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (b.size() >= 20 && b.compare(0, 4, "glTF") == 0) {
    const std::uint32_t len = le32(b, 12);
    if (b.compare(16, 4, "JSON") != 0 || 20 + static_cast<std::size_t>(len) > b.size()) return "";
    return b.substr(20, len);
  }
  return b;
}

std::optional<double> number(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_number()) return std::nullopt;
  return it->get<double>();
}

}  // namespace

std::vector<GltfSpecular> gltf_material_specular(const std::string& path) {
  const std::string text = json_text(path);
  if (text.empty()) return {};
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw AssetError(path, std::string("its glTF JSON does not parse: ") + e.what());
  }
  std::vector<GltfSpecular> out;
  const auto mats = doc.find("materials");
  if (mats == doc.end() || !mats->is_array()) return out;
  for (const auto& m : *mats) {
    GltfSpecular s;
    const auto ext = m.find("extensions");
    if (m.is_object() && ext != m.end() && ext->is_object()) {
      const auto sp = ext->find("KHR_materials_specular");
      if (sp != ext->end() && sp->is_object()) {
        s.factor = number(*sp, "specularFactor").value_or(1.0);
        s.colour = Vec3{1, 1, 1};
        const auto c = sp->find("specularColorFactor");
        if (c != sp->end() && c->is_array() && c->size() == 3 && (*c)[0].is_number() && (*c)[1].is_number() &&
            (*c)[2].is_number())
          s.colour = Vec3{(*c)[0].get<double>(), (*c)[1].get<double>(), (*c)[2].get<double>()};
      }
    }
    out.push_back(s);
  }
  return out;
}

}  // namespace lobefx
