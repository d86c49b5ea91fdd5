// lobefx import ASSET [--out SCENE.toml] [--json]: the asset's materials as
// a scene (core/asset/material_map.hpp), [frame] asset naming it, so that
// `lobefx run SCENE.toml` renders the asset's frame. The scene goes to
// --out (written whole or not at all) or to standard output; --json prints
// the import's materials, what was left out and the warnings instead. A
// file Assimp refuses, a texture that does not decode, or an asset with no
// specular lobe at all: exit code 1, the file and the reason on standard
// error, nothing written.
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <ostream>

#include "asset_load.hpp"
#include "context.hpp"
#include "flag_checks.hpp"
#include "import_scene.hpp"
#include "material_map.hpp"
#include "output_file.hpp"
#include "scene.hpp"

namespace lobefx::cli {
namespace {

namespace fs = std::filesystem;

struct ImportArgs {
  std::string asset, out;
  bool json = false;
};

// text into path, whole: a file beside it renamed over it.
void write_whole(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp-" + std::to_string(getpid());
  try {
    write_file(tmp, text);  // checked; removed when it is not whole
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot write " + path.string() + " (" + e.what() + ")");
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw std::runtime_error("cannot write " + path.string() + ": " + ec.message());
  }
}

void import_job(Context& ctx, const ImportArgs& a) {
  const LoadedAsset asset = load_asset(a.asset);
  const MaterialMapping m = map_materials(asset);
  for (const auto& w : asset.warnings) ctx.err << "lobefx import: warning: " << a.asset << ": " << w << "\n";
  for (const auto& w : m.warnings) ctx.err << "lobefx import: warning: " << a.asset << ": " << w << "\n";
  if (a.json) ctx.out << import_json(asset, m).dump(2) << "\n";
  const fs::path out = a.out.empty() ? fs::path() : fs::absolute(a.out);
  const std::string text = import_toml(asset, m, a.out.empty() ? std::string() : out.parent_path().string());
  // The scene must be one the parser takes (it would be our error, not the asset's).
  parse_scene(text, a.out.empty() ? (fs::current_path() / "import.toml").string() : out.string());
  if (!a.out.empty()) {
    write_whole(out, text);
    if (!a.json)
      ctx.out << "lobefx import: " << a.asset << " -> " << a.out << ": " << m.materials.size() << " material lobes, "
              << m.left_out.size() << " left out\n";
  } else if (!a.json) {
    ctx.out << text;
  }
}

}  // namespace

void register_import(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand("import", "A 3D asset's materials as a scene (glTF, OBJ and whatever Assimp reads)");
  auto args = std::make_shared<ImportArgs>();
  add_path(cmd, "asset", args->asset, "the asset file", "an asset file")->required();
  add_path(cmd, "--out", args->out, "write the scene here (default: standard output)",
           "a scene file to write (leave the flag out for standard output)");
  cmd->add_flag("--json", args->json, "print the materials, what was left out and the warnings as JSON");
  cmd->callback([&ctx, args] {
    try {
      import_job(ctx, *args);
    } catch (const std::exception& e) {  // the message names the file
      ctx.err << "lobefx import: " << e.what() << "\n";
      ctx.exit_code = 1;
    }
  });
}

}  // namespace lobefx::cli
