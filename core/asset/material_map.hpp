#pragma once
// An asset's materials as a scene's [[material]]s: the specular exponent n
// of each lobe, from what the format holds.
//
//   glTF metallic-roughness   alpha = r^2, n = 2 / alpha^2 - 2 = 2 / r^4 - 2
//                             (the Beckmann-Blinn-Phong correspondence of
//                             Walter et al. 2007), r = roughnessFactor (1 when
//                             absent), times the metallicRoughnessTexture's G
//   KHR_materials_pbrSpecularGlossiness   r = 1 - glossinessFactor (times the
//                             specularGlossinessTexture's A)
//   KHR_materials_clearcoat   a second lobe "NAME (clearcoat)" where
//                             clearcoatFactor > 0: r = clearcoatRoughnessFactor
//                             (times the clearcoatRoughnessTexture's G)
//   OBJ/MTL and the rest      n = Ns (times the map_Ns texture's value)
//
// A texture makes n per pixel: [lo, hi] from its texels' actual range after
// the factor. A lobe whose specular colour is zero (Ks 0 0 0,
// KHR_materials_specular factor or colour 0) is left out; so is one whose n
// falls below SceneLimits::kNMin (named with its source value and its n); an
// n above kNMax is clamped to it, with a warning naming both. Names are made
// valid and unique for the scene format (SceneLimits); every material keeps
// its provenance.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "asset_load.hpp"

namespace lobefx {

// n from a glTF roughness r (r <= 0: infinite).
double n_of_roughness(double r);
// n of a texel value t in [0, 1] for a texture's mapping (SceneTexture::texel):
// "roughness" r = factor t, "glossiness" r = 1 - factor t, "ns" n = factor t.
double n_of_texel(const std::string& texel, double factor, double t);

struct ImportedTexture {
  AssetTextureRef ref;
  char channel = 'g';
  std::string texel;    // "roughness", "glossiness", "ns" (SceneTexture)
  double factor = 1;
  double texel_lo = 0, texel_hi = 0;  // the channel's range over the texture
};

// One lobe of an asset material.
struct ImportedMaterial {
  std::string name;         // valid and unique in the scene
  std::string source_name;  // as the asset names its material ("" none)
  std::uint32_t asset_index = 0;   // AssetMaterial::index (Assimp's)
  std::uint32_t source_index = 0;  // AssetMaterial::source_index (the file's), for provenance
  bool clearcoat = false;   // the material's clearcoat lobe
  std::string field;        // where n comes from: "roughnessFactor", "Ns" ...
  double value = 0;         // that field's value
  double n = 0;             // fixed n, or the upper end of the per-pixel range
  double n_lo = 0;          // the lower end (== n when fixed)
  std::optional<ImportedTexture> texture;  // per-pixel n
  bool clamped = false;     // n was above SceneLimits::kNMax
  double n_unclamped = 0;
  int k = 0;                // 0: k = "auto" with kImportMaxDelta
};

struct LeftOutMaterial {
  std::string name;  // as the scene would have named it
  std::string source_name;
  std::uint32_t asset_index = 0;
  std::uint32_t source_index = 0;
  bool clearcoat = false;
  std::string reason;
};

struct MaterialMapping {
  std::vector<ImportedMaterial> materials;
  std::vector<LeftOutMaterial> left_out;
  std::vector<std::string> warnings;
};

// The epicenter budget of the k = "auto" an import writes where some k meets it.
inline constexpr double kImportMaxDelta = 0.02;

// Decodes the lobe textures (AssetError when one does not).
MaterialMapping map_materials(const LoadedAsset& asset);

}  // namespace lobefx
