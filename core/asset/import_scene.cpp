#include "import_scene.hpp"

#include <assimp/Importer.hpp>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "domain.hpp"
#include "models.hpp"

namespace lobefx {
namespace {

namespace fs = std::filesystem;

// A TOML basic string.
std::string quoted(const std::string& s) {
  std::string o = "\"";
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (u < 0x20 || u == 0x7f) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", u);
      o += b;
    } else {
      o += c;
    }
  }
  return o + "\"";
}

std::string path_for(const std::string& p, const std::string& scene_dir) {
  if (!p.empty() && p.front() == '*') return p;  // the asset's embedded texture
  const fs::path abs = fs::absolute(p).lexically_normal();
  if (scene_dir.empty()) return abs.string();
  // Relative where the file lies under the scene's folder (they move together), else absolute.
  const fs::path rel = abs.lexically_relative(fs::absolute(scene_dir).lexically_normal());
  return rel.empty() || *rel.begin() == ".." ? abs.string() : rel.string();
}

std::string what_format(const LoadedAsset& a) { return a.format == "gltf" ? "glTF 2.0" : a.format; }

}  // namespace

std::string import_toml(const LoadedAsset& asset, const MaterialMapping& m, const std::string& scene_dir) {
  if (m.materials.empty()) {
    std::string why;
    for (const auto& l : m.left_out) why += "; " + l.name + ": " + l.reason;
    throw std::invalid_argument(asset.file + ": no material has a specular lobe (" + std::to_string(m.left_out.size()) +
                                " left out" + why + ")");
  }
  std::ostringstream o;
  o << "# lobefx import of " << echo(asset.file, 200) << " (" << what_format(asset) << ", through Assimp): "
    << m.materials.size() << " material lobes, " << m.left_out.size() << " left out.\n"
    << "# n from roughness r: n = 2 / r^4 - 2 (alpha = r^2, n = 2 / alpha^2 - 2); from OBJ/MTL: n = Ns.\n";
  for (const auto& l : m.left_out) o << "# left out: " << l.name << ": " << echo(l.reason, 200) << "\n";
  for (const auto& w : asset.warnings) o << "# warning: " << echo(w, 300) << "\n";
  for (const auto& w : m.warnings) o << "# warning: " << echo(w, 300) << "\n";
  o << "\n[frame]\n"
    << "asset = " << quoted(path_for(asset.file, scene_dir)) << "\n"
    << "width = 1920\nheight = 1080\n"
    << "lights = 1  # the frame's lights when the asset has none (KHR_lights_punctual)"
    << (asset.lights.empty() ? "" : ": it has " + std::to_string(asset.lights.size())) << "\n";
  for (const ImportedMaterial& im : m.materials) {
    o << "\n[[material]]\n# source: material " << im.source_index << " "
      << (im.source_name.empty() ? std::string("(unnamed)") : quoted(echo(im.source_name, 120)))
      << (im.clearcoat ? ", its clearcoat" : "") << ": " << im.field << " = " << format_double(im.value);
    if (im.clamped) o << "; n = " << format_double(im.n_unclamped) << " clamped";
    o << "\nname = " << quoted(im.name) << "\n";
    if (im.texture) {
      const ImportedTexture& t = *im.texture;
      o << "n = { per_pixel = [" << format_double(im.n_lo) << ", " << format_double(im.n) << "] }\n"
        << "texture = " << quoted(path_for(t.ref.path, scene_dir)) << "\n"
        << "channel = \"" << t.channel << "\"\n"
        << "texel = " << quoted(t.texel) << "\n"
        << "texel_factor = " << format_double(t.factor) << "\n"
        << "wrap = [\"" << name(t.ref.wrap_u) << "\", \"" << name(t.ref.wrap_v) << "\"]\n";
    } else {
      o << "n = " << format_double(im.n) << "\n";
    }
    if (im.k == 0)
      o << "k = \"auto\"\nmax_delta = " << format_double(kImportMaxDelta) << "\n";
    else if (im.texture)
      o << "k = " << im.k << "  # a per-pixel n takes a number: the k of least epicenter delta at n = "
        << format_double(im.n_lo) << "\n";
    else
      o << "k = " << im.k << "  # no k meets max_delta = " << format_double(kImportMaxDelta)
        << ": the k of least epicenter delta\n";
  }
  return o.str();
}

nlohmann::ordered_json import_json(const LoadedAsset& asset, const MaterialMapping& m) {
  nlohmann::ordered_json j;
  j["source"] = asset.file;
  j["format"] = what_format(asset);
  j["materials"] = nlohmann::ordered_json::array();
  for (const ImportedMaterial& im : m.materials) {
    nlohmann::ordered_json e;
    e["name"] = im.name;
    e["n"] = im.n;
    e["k"] = im.k == 0 ? nlohmann::ordered_json("auto") : nlohmann::ordered_json(im.k);
    if (im.texture)
      e["per_pixel"] = {{"lo", im.n_lo},
                        {"hi", im.n},
                        {"texture", im.texture->ref.path},
                        {"channel", std::string(1, im.texture->channel)},
                        {"texel", im.texture->texel},
                        {"factor", im.texture->factor},
                        {"wrap", {name(im.texture->ref.wrap_u), name(im.texture->ref.wrap_v)}}};
    else
      e["per_pixel"] = nullptr;
    e["source"] = {{"index", im.source_index}, {"name", im.source_name}, {"field", im.field}, {"value", im.value}};
    e["clearcoat"] = im.clearcoat;
    e["clamped"] = im.clamped;
    e["n_unclamped"] = im.n_unclamped;
    j["materials"].push_back(e);
  }
  j["left_out"] = nlohmann::ordered_json::array();
  for (const auto& l : m.left_out)
    j["left_out"].push_back(
        {{"name", l.name}, {"reason", l.reason}, {"source", {{"index", l.source_index}, {"name", l.source_name}}}});
  j["warnings"] = nlohmann::ordered_json::array();
  for (const auto& w : asset.warnings) j["warnings"].push_back(w);
  for (const auto& w : m.warnings) j["warnings"].push_back(w);
  return j;
}

bool is_asset_file(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext.empty() || ext == ".toml") return false;
  return Assimp::Importer().IsExtensionSupported(ext);
}

Scene scene_of_asset(const std::string& path, std::vector<std::string>& warnings) {
  const LoadedAsset asset = load_asset(path);
  const MaterialMapping m = map_materials(asset);
  warnings.insert(warnings.end(), asset.warnings.begin(), asset.warnings.end());
  warnings.insert(warnings.end(), m.warnings.begin(), m.warnings.end());
  const fs::path abs = fs::absolute(path).lexically_normal();
  return parse_scene(import_toml(asset, m, abs.parent_path().string()), abs.string());
}

}  // namespace lobefx
