#include "gltf_json.hpp"

#include <cstdint>
#include <cstring>
#include <functional>
#include <set>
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

// The material's KHR_materials_specular (m an object).
GltfSpecular specular_of(const nlohmann::json& m) {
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
  return s;
}

// An unsigned index member of j, or -1.
long long index_member(const nlohmann::json& j, const char* key) {
  const auto it = j.is_object() ? j.find(key) : j.end();
  return it != j.end() && it->is_number_unsigned() ? it->get<long long>() : -1;
}

// The element at i of doc's array `key`, or null.
const nlohmann::json* element(const nlohmann::json& doc, const char* key, long long i) {
  const auto a = doc.find(key);
  if (i < 0 || a == doc.end() || !a->is_array() || static_cast<std::size_t>(i) >= a->size()) return nullptr;
  return &(*a)[static_cast<std::size_t>(i)];
}

}  // namespace

std::vector<GltfMaterial> gltf_materials_in_read_order(const std::string& path) {
  const std::string text = json_text(path);
  if (text.empty()) return {};
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw AssetError(path, std::string("its glTF JSON does not parse: ") + e.what());
  }
  if (!doc.is_object()) return {};
  std::vector<long long> order;
  std::set<long long> nodes_seen, meshes_seen, materials_seen;
  const auto mesh = [&](long long mi) {
    const nlohmann::json* m = element(doc, "meshes", mi);
    if (!m || !meshes_seen.insert(mi).second || !m->is_object()) return;
    const auto prims = m->find("primitives");
    if (prims == m->end() || !prims->is_array()) return;
    for (const auto& p : *prims) {
      const long long mat = index_member(p, "material");
      if (element(doc, "materials", mat) && materials_seen.insert(mat).second) order.push_back(mat);
    }
  };
  std::function<void(long long)> node = [&](long long ni) {
    const nlohmann::json* n = element(doc, "nodes", ni);
    if (!n || !n->is_object() || !nodes_seen.insert(ni).second) return;
    const auto children = n->find("children");
    if (children != n->end() && children->is_array())
      for (const auto& c : *children)
        if (c.is_number_unsigned()) node(c.get<long long>());
    mesh(index_member(*n, "mesh"));
  };
  if (const nlohmann::json* scene = element(doc, "scenes", index_member(doc, "scene")); scene && scene->is_object()) {
    const auto roots = scene->find("nodes");
    if (roots != scene->end() && roots->is_array())
      for (const auto& r : *roots)
        if (r.is_number_unsigned()) node(r.get<long long>());
  }
  for (const char* key : {"skins", "animations"}) {
    const auto a = doc.find(key);
    if (a == doc.end() || !a->is_array()) continue;
    for (const auto& x : *a) {
      if (!x.is_object()) continue;
      if (const auto joints = x.find("joints"); joints != x.end() && joints->is_array())
        for (const auto& j : *joints)
          if (j.is_number_unsigned()) node(j.get<long long>());
      if (const auto channels = x.find("channels"); channels != x.end() && channels->is_array())
        for (const auto& c : *channels)
          if (c.is_object() && c.contains("target")) node(index_member(c["target"], "node"));
    }
  }
  std::vector<GltfMaterial> out;
  for (const long long i : order) {
    const nlohmann::json& m = *element(doc, "materials", i);
    GltfMaterial g;
    g.file_index = static_cast<std::size_t>(i);
    if (m.is_object() && m.contains("name") && m["name"].is_string()) g.name = m["name"].get<std::string>();
    g.specular = m.is_object() ? specular_of(m) : GltfSpecular{};
    out.push_back(g);
  }
  return out;
}

}  // namespace lobefx
