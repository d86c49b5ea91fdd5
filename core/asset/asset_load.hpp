#pragma once
// A 3D asset read through Assimp (glTF 2.0, OBJ/MTL and every format it
// reads) into plain values: world-space triangle meshes, the materials'
// specular parameters with where each came from, the first camera, the
// punctual lights and the embedded textures. Nothing of Assimp's types
// leaves core/asset.
//
// Reading: Assimp with aiProcess_Triangulate, SortByPType (points and lines
// dropped), ValidateDataStructure (indices out of range, empty meshes: an
// error) and, only where a mesh has no normals, GenSmoothNormals with a
// warning naming the mesh. Assimp runs first in a child process under a
// memory and CPU limit (import_guard.hpp), so that a file built to make it
// allocate without end or loop is an error, not a hang.
// Checked here: some triangles, every position finite, every normal finite
// and non-zero (a zero one: the face normal, with a warning), UVs finite.
#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "vec3.hpp"

namespace lobefx {

// A bad asset: the message names the file and what is wrong (Assimp's own
// message where it refused the file).
class AssetError : public std::runtime_error {
 public:
  AssetError(const std::string& file, const std::string& what) : std::runtime_error(file + ": " + what) {}
};

struct AssetLimits {
  // Assimp's child process: address space beyond the parent's, CPU seconds.
  static constexpr std::size_t kImportMemoryBytes = std::size_t{4} << 30;  // 4 GiB
  static constexpr int kImportCpuSeconds = 60;
  static constexpr std::size_t kTrianglesMax = std::size_t{1} << 26;
};

// One triangle mesh in world space (the node transforms applied).
struct AssetMesh {
  std::string name;
  std::vector<float> position;  // x, y, z per vertex
  std::vector<float> normal;    // x, y, z per vertex, unit length
  std::vector<std::vector<float>> uv;  // per UV set: u, v per vertex
  std::vector<std::uint32_t> index;    // three per triangle
  std::uint32_t material = 0;
  std::size_t vertices() const { return position.size() / 3; }
  std::size_t triangles() const { return index.size() / 3; }
};

// How a texture is sampled outside [0, 1].
enum class TextureWrap { repeat, clamp, mirror };
const char* name(TextureWrap w);

// A texture a material names: a file (resolved against the asset's folder)
// or "*N", the asset's embedded texture N.
struct AssetTextureRef {
  std::string path;
  std::string given;  // as the asset wrote it
  unsigned uv = 0;    // the UV set
  TextureWrap wrap_u = TextureWrap::repeat, wrap_v = TextureWrap::repeat;
  bool transformed = false;  // a UV transform (KHR_texture_transform) the frame does not apply
};

// A material's specular parameters as the asset holds them (absent: the
// format does not give it).
struct AssetMaterial {
  std::string name;  // as the asset names it ("" none)
  std::uint32_t index = 0;         // Assimp's (the meshes' material numbers)
  std::uint32_t source_index = 0;  // the file's own (a glTF's materials[i]; Assimp's order differs)
  bool used = false;       // some mesh has it
  bool assimp_default = false;  // Assimp's own default material, not the file's
  // glTF 2.0
  std::optional<double> roughness, metallic, glossiness;  // roughnessFactor, metallicFactor, glossinessFactor
  std::optional<AssetTextureRef> metallic_roughness_texture;  // G = roughness
  std::optional<AssetTextureRef> specular_glossiness_texture;  // A = glossiness
  std::optional<double> clearcoat, clearcoat_roughness;
  std::optional<AssetTextureRef> clearcoat_texture, clearcoat_roughness_texture;
  std::optional<double> specular_factor;  // KHR_materials_specular
  std::optional<Vec3> specular_colour_factor;
  // Phong-style formats (OBJ/MTL and the rest)
  std::optional<Vec3> specular_colour;  // Ks
  std::optional<double> shininess;      // Ns
  std::optional<AssetTextureRef> shininess_texture;  // map_Ns
};

struct AssetCamera {
  std::string name;
  Vec3 position, forward, up;  // world space, unit forward and up
  bool orthographic = false;
  double yfov = 0;       // perspective: the vertical field of view, radians
  double half_height = 0;  // orthographic: half the view's height
  double aspect = 0;     // the camera's own width / height (0: not given)
};

struct AssetLight {
  enum class Kind { directional, point, spot };
  std::string name;
  Kind kind = Kind::directional;
  Vec3 position, direction;  // direction: where the light shines, unit
  double outer_cone = 0;     // spot: half angle, radians
};

// A texture held inside the asset: compressed bytes (PNG, JPEG ...) or raw
// BGRA texels as Assimp gives them.
struct EmbeddedTexture {
  std::string name;
  std::vector<std::uint8_t> bytes;  // compressed
  int width = 0, height = 0;        // raw: texels in rgba, width x height
  std::vector<std::uint8_t> rgba;
};

struct LoadedAsset {
  std::string file;
  std::string format;  // "gltf" (glTF 2.0) or Assimp's importer name
  std::vector<AssetMesh> meshes;
  std::vector<AssetMaterial> materials;  // by Assimp's material index
  std::vector<AssetCamera> cameras;      // the first is the frame's
  std::vector<AssetLight> lights;
  std::vector<EmbeddedTexture> textures;
  Vec3 lo, hi;  // bounding box of every position
  std::vector<std::string> warnings;  // what was done to read it (generated normals ...)
  std::size_t triangles() const;
};

// Reads the asset; AssetError on a file Assimp refuses or one this checks.
LoadedAsset load_asset(const std::string& path);

}  // namespace lobefx
