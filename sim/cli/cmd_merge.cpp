// lobefx merge FILE...: the JSON of a campaign's shards (cosim --shard I/N
// --json, quant --grid --shard I/N --json) combined into the whole run's
// (merge.hpp), printed as one JSON document. Exit code 1 when a file cannot
// be read or parsed (a key twice in an object included), when the files are
// not the shards of one campaign (one unit by its hashes, one set of
// parameters), when a shard's counts do not add up (merge_checks.hpp), or do
// not cover it exactly once, and when the merged co-simulation has a
// mismatch, a lost or an extra result (its first mismatch's replay command
// goes to stderr, as cosim's does).
#include <filesystem>
#include <fstream>
#include <memory>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "context.hpp"
#include "json_strict.hpp"
#include "merge.hpp"

namespace lobefx::cli {

void register_merge(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand("merge", "add up the JSON of a campaign's shards (cosim, quant --grid --shard)");
  auto files = std::make_shared<std::vector<std::string>>();
  cmd->add_option("files", *files, "the shards' JSON files (cosim --json, quant --grid --json)")->required();
  cmd->callback([&ctx, files] {
    try {
      std::vector<MergeInput> in;
      for (const auto& f : *files) {
        std::error_code ec;
        // A directory opens as a stream on Linux and reads as empty text.
        if (std::filesystem::is_directory(f, ec)) throw MergeError(f + ": is a directory, not a shard's JSON file");
        std::ifstream s(f);
        if (!s) throw MergeError(f + ": cannot be read");
        std::stringstream text;
        text << s.rdbuf();
        if (s.bad()) throw MergeError(f + ": cannot be read");
        MergeInput m{f, {}};
        try {
          m.json = parse_json_strict(text.str());
        } catch (const nlohmann::json::parse_error& e) {
          throw MergeError(f + ": not JSON (" + e.what() + ")");
        } catch (const DuplicateKeyError& e) {
          throw MergeError(f + ": " + e.what() + " (which one is the shard's?)");
        }
        in.push_back(std::move(m));
      }
      const nlohmann::ordered_json j = merge_shards(in);
      ctx.out << j.dump(2) << "\n";
      if (j.is_object()) {
        const bool ok = j["mismatches"] == 0 && j["lost"] == 0 && j["extra"] == 0;
        if (j.contains("first_mismatch")) {
          const auto& f = j["first_mismatch"];
          if (f.contains("report")) ctx.err << f["report"].get<std::string>();
          if (f.contains("replay")) ctx.err << "replay (that block alone): " << f["replay"].get<std::string>() << "\n";
        }
        if (!ok) {
          ctx.err << "lobefx merge: the campaign failed: mismatches = " << j["mismatches"] << ", lost = " << j["lost"]
                  << ", extra = " << j["extra"] << "\n";
          ctx.exit_code = 1;
        }
      }
    } catch (const MergeError& e) {
      ctx.err << "lobefx merge: " << e.what() << "\n";
      ctx.exit_code = 1;
    }
  });
}

}  // namespace lobefx::cli
