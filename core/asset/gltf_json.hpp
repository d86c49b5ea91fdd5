#pragma once
// What a glTF 2.0 file holds that Assimp 5.2 does not pass on, read from its
// JSON (a .gltf file, or a .glb's JSON chunk) once Assimp has accepted it:
// KHR_materials_specular.
#include <optional>
#include <string>
#include <vector>

#include "vec3.hpp"

namespace lobefx {

struct GltfSpecular {
  std::optional<double> factor;  // specularFactor
  std::optional<Vec3> colour;    // specularColorFactor
};

// Per glTF material index (materials[i]); an empty vector when the file has
// no materials or its JSON cannot be found (AssetError for JSON that does
// not parse).
std::vector<GltfSpecular> gltf_material_specular(const std::string& path);

}  // namespace lobefx
