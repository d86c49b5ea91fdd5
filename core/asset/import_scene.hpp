#pragma once
// An import (material_map.hpp) as the scene file `lobefx import` writes and
// as --json: the scene is an ordinary one ([frame] asset naming the asset,
// one [[material]] per lobe, each with its provenance in a comment above it)
// that the user edits and runs.
#include <nlohmann/json.hpp>
#include <string>

#include "asset_load.hpp"
#include "material_map.hpp"
#include "scene.hpp"

namespace lobefx {

// The scene's TOML text. Paths (the asset, its textures) relative to
// scene_dir, the folder the scene file will be in; absolute for "".
// std::invalid_argument when no material has a lobe (nothing to plan).
std::string import_toml(const LoadedAsset& asset, const MaterialMapping& m, const std::string& scene_dir);

// {"source", "format", "materials": [{"name", "n", "k", "per_pixel": {"lo", "hi", "texture", "channel",
// "texel", "factor", "wrap"} | null, "source": {"index", "name", "field", "value"}, "clamped",
// "n_unclamped"}], "left_out": [{"name", "reason", "source": {"index", "name"}}], "warnings": [...]}
nlohmann::ordered_json import_json(const LoadedAsset& asset, const MaterialMapping& m);

// Whether `path` names a file Assimp reads by its extension (not a scene's .toml).
bool is_asset_file(const std::string& path);

// `lobefx run ASSET`: the scene an import of the asset would write, parsed
// as written beside the asset (nothing is written). The import's warnings
// are appended to `warnings`. AssetError as load_asset; std::invalid_argument
// when no material has a lobe.
Scene scene_of_asset(const std::string& path, std::vector<std::string>& warnings);

}  // namespace lobefx
