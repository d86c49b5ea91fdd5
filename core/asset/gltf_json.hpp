#pragma once
// What a glTF 2.0 file holds that Assimp 5.2 does not pass on, read from its
// JSON (a .gltf file, or a .glb's JSON chunk) once Assimp has accepted it:
// KHR_materials_specular, and each material's index in the file (Assimp
// numbers them in the order it reads them, not the file's).
#include <optional>
#include <string>
#include <vector>

#include "vec3.hpp"

namespace lobefx {

struct GltfSpecular {
  std::optional<double> factor;  // specularFactor
  std::optional<Vec3> colour;    // specularColorFactor
};

struct GltfMaterial {
  std::size_t file_index = 0;  // materials[file_index]
  std::string name;            // its "name" ("" none)
  GltfSpecular specular;
};

// The file's materials in the order Assimp 5.2's glTF reader makes them: a
// material when a primitive first names it, walking the default scene's
// nodes depth first (a node's children before its own mesh), then the
// nodes only skins and animations name. Empty when the file has no
// materials or its JSON cannot be found (AssetError for JSON that does not
// parse).
std::vector<GltfMaterial> gltf_materials_in_read_order(const std::string& path);

}  // namespace lobefx
