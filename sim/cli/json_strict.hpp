#pragma once
// JSON read strictly: nlohmann's parser keeps one of two equal keys of an
// object without a word, so a shard edited by hand could carry a count
// twice and be read by the one it was not checked by. Here a key twice is
// an error naming it.
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace lobefx::cli {

struct DuplicateKeyError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The document of `text`; nlohmann::json::parse_error when it is not JSON,
// DuplicateKeyError (`the key "shard.index" appears twice in one object`,
// the key's path from the top, "[3]" an array's element) when an object has
// a key twice.
nlohmann::ordered_json parse_json_strict(const std::string& text);

}  // namespace lobefx::cli
