#include "material_map.hpp"

#include <cmath>
#include <limits>
#include <set>
#include <tuple>

#include "domain.hpp"
#include "models.hpp"
#include "scene.hpp"
#include "texture_image.hpp"

namespace lobefx {

double n_of_roughness(double r) {
  if (!(r > 0)) return std::numeric_limits<double>::infinity();
  return 2 / (r * r * r * r) - 2;
}

double n_of_texel(const std::string& texel, double factor, double t) {
  if (texel == "roughness") return n_of_roughness(factor * t);
  if (texel == "glossiness") return n_of_roughness(1 - factor * t);
  return factor * t;
}

namespace {

// A lobe before its n is checked against the scene's range.
struct ImportedLobe {
  const AssetMaterial* m = nullptr;
  bool clearcoat = false;
  std::string field;
  double value = 0;
  std::string texel;  // how a texel maps ("roughness", "glossiness", "ns")
  std::optional<AssetTextureRef> tex;
  char channel = 'g';
  std::string zero_specular;  // why it has no lobe ("" it has one)
};

// Scene names: the allowed characters only, at most kNameMax - reserve of them.
std::string valid_name(const std::string& s, std::size_t reserve) {
  std::string out;
  for (const char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    SceneLimits::kNamePunctuation.find(c) != std::string_view::npos;
    out += ok ? c : '_';
  }
  const std::size_t first = out.find_first_not_of(' ');
  out = first == std::string::npos ? "" : out.substr(first, out.find_last_not_of(' ') - first + 1);
  if (out.size() > SceneLimits::kNameMax - reserve) out.resize(SceneLimits::kNameMax - reserve);
  return out;
}

class Names {
 public:
  std::string make(const AssetMaterial& m, bool clearcoat) {
    const std::string suffix = clearcoat ? " (clearcoat)" : "";
    std::string base = valid_name(m.name, suffix.size() + 4);
    if (base.empty()) base = "material " + std::to_string(m.source_index);
    std::string name = base + suffix;
    for (int i = 2; used_.count(name); ++i) name = base + " " + std::to_string(i) + suffix;
    used_.insert(name);
    return name;
  }

 private:
  std::set<std::string> used_;
};

// The k an import writes: "auto" (0) where some k meets kImportMaxDelta at
// n_lo, else the k of least epicenter delta there. A per-pixel lobe gets
// that k as a number (its n range is the plan's to check).
int import_k(double n_lo, bool per_pixel) {
  int best_k = 1;
  double best = std::numeric_limits<double>::infinity();
  for (int k = 1; k <= SceneLimits::kKMax && k < n_lo && kModA * n_lo >= k; ++k) {
    const double d = max_epicenter_delta(n_lo, k, kModA).delta;
    if (d <= kImportMaxDelta && !per_pixel) return 0;
    if (d < best) best = d, best_k = k;
  }
  return best_k;
}

std::vector<ImportedLobe> lobes_of(const AssetMaterial& m, bool gltf) {
  std::vector<ImportedLobe> out;
  if (gltf) {
    ImportedLobe b;
    b.m = &m;
    if (m.glossiness) {
      b.field = "glossinessFactor", b.value = *m.glossiness, b.texel = "glossiness";
      b.tex = m.specular_glossiness_texture, b.channel = 'a';
    } else {
      b.field = "roughnessFactor", b.value = m.roughness.value_or(1.0), b.texel = "roughness";
      b.tex = m.metallic_roughness_texture, b.channel = 'g';
    }
    if (m.specular_factor && *m.specular_factor == 0)
      b.zero_specular = "KHR_materials_specular specularFactor = 0: no specular lobe";
    else if (m.specular_colour_factor && norm(*m.specular_colour_factor) == 0)
      b.zero_specular = "KHR_materials_specular specularColorFactor = [0, 0, 0]: no specular lobe";
    out.push_back(b);
    if (m.clearcoat && *m.clearcoat > 0) {
      ImportedLobe c{&m, true, "clearcoatRoughnessFactor", m.clearcoat_roughness.value_or(0.0), "roughness",
             m.clearcoat_roughness_texture, 'g', ""};
      out.push_back(c);
    }
    return out;
  }
  ImportedLobe p{&m, false, "Ns", m.shininess.value_or(0.0), "ns", m.shininess_texture, 'r', ""};
  if (m.specular_colour && norm(*m.specular_colour) == 0)
    p.zero_specular = "specular colour Ks = 0 0 0: no specular lobe";
  else if (!m.shininess)
    p.zero_specular = "no shininess (Ns): no specular lobe";
  out.push_back(p);
  return out;
}

std::string material_label(const AssetMaterial& m) {
  return "material " + std::to_string(m.source_index) + (m.name.empty() ? "" : " '" + echo(m.name) + "'");
}

}  // namespace

MaterialMapping map_materials(const LoadedAsset& asset) {
  MaterialMapping out;
  Names names;
  const bool gltf = asset.format == "gltf";
  const double lo_n = SceneLimits::kNMin, hi_n = SceneLimits::kNMax;
  for (const AssetMaterial& am : asset.materials) {
    if (am.assimp_default && !am.used) continue;  // Assimp's, and nothing uses it
    for (const ImportedLobe& lobe : lobes_of(am, gltf)) {
      const std::string name = names.make(am, lobe.clearcoat);
      const std::string what = material_label(am) + (lobe.clearcoat ? " clearcoat" : "");
      auto leave = [&](const std::string& reason) {
        out.left_out.push_back({name, am.name, am.index, am.source_index, lobe.clearcoat, reason});
      };
      if (!am.used) {
        leave("no mesh uses it");
        continue;
      }
      if (!lobe.zero_specular.empty()) {
        leave(lobe.zero_specular);
        continue;
      }
      ImportedMaterial im;
      im.name = name;
      im.source_name = am.name;
      im.asset_index = am.index;
      im.source_index = am.source_index;
      im.clearcoat = lobe.clearcoat;
      im.field = lobe.field;
      im.value = lobe.value;
      // The n range of the lobe: the factor alone, or over the texture's texels.
      double n_a = n_of_texel(lobe.texel, lobe.value, 1), n_b = n_a;
      if (lobe.tex) {
        const TextureImage img = TextureImage::load(lobe.tex->path, &asset);
        ImportedTexture t{*lobe.tex, lobe.channel, lobe.texel, lobe.value};
        std::tie(t.texel_lo, t.texel_hi) = img.range(channel_index(lobe.channel));
        n_a = n_of_texel(lobe.texel, lobe.value, t.texel_lo);
        n_b = n_of_texel(lobe.texel, lobe.value, t.texel_hi);
        im.field += std::string(" x ") + (lobe.clearcoat ? "clearcoatRoughnessTexture" : lobe.texel == "ns" ? "map_Ns" :
                                         lobe.texel == "glossiness" ? "specularGlossinessTexture" :
                                                                      "metallicRoughnessTexture") +
                    "." + lobe.channel;
        if (lobe.tex->transformed)
          out.warnings.push_back(name + ": its texture's UV transform (KHR_texture_transform) is not applied");
        im.texture = t;
      }
      double n_lo = std::min(n_a, n_b), n_hi = std::max(n_a, n_b);
      const std::string source = lobe.field + " = " + format_double(lobe.value);
      if (!(n_hi >= lo_n)) {
        leave(source + (lobe.tex ? " with its texture" : "") + " gives n = " +
              (lobe.tex ? format_double(n_lo) + ".." : std::string()) + format_double(n_hi) +
              ", below the scene's minimum n = " + format_double(lo_n) + ": no specular lobe");
        continue;
      }
      if (lobe.tex && n_lo < lo_n) {
        out.warnings.push_back(name + ": texels give n down to " + format_double(n_lo) + ", below the minimum " +
                               format_double(lo_n) + ": those pixels have no lobe; the range starts at " +
                               format_double(lo_n));
        n_lo = lo_n;
      }
      im.n_unclamped = n_hi;
      if (n_hi > hi_n) {
        im.clamped = true;
        out.warnings.push_back(name + " (" + what + "): " + source + " gives n = " + format_double(n_hi) +
                               ", above the scene's maximum: clamped to n = " + format_double(hi_n));
        n_hi = hi_n;
        n_lo = std::min(n_lo, hi_n);
      }
      if (im.texture && !(n_lo < n_hi)) im.texture.reset();  // a uniform texture: one n
      im.n = n_hi;
      im.n_lo = im.texture ? n_lo : n_hi;
      im.k = import_k(im.n_lo, im.texture.has_value());
      out.materials.push_back(std::move(im));
    }
  }
  for (const AssetMaterial& am : asset.materials)
    if (am.clearcoat_texture && am.clearcoat && *am.clearcoat > 0)
      out.warnings.push_back(material_label(am) +
                             ": clearcoatTexture (the coat's weight) is not applied: the coat lobe is evaluated "
                             "wherever clearcoatFactor > 0");
  return out;
}

}  // namespace lobefx
