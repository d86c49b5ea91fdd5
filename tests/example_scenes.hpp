#pragma once
// The example scene files of sim/scenes/ (every *.toml, sorted), so that a
// test over "every example scene" covers a scene the day it is added.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>
#include <vector>

#ifndef LOBEFX_SCENE_DIR
#error "LOBEFX_SCENE_DIR must name sim/scenes"
#endif

namespace lobefx::testing_files {

inline std::vector<std::filesystem::path> example_scene_files() {
  std::vector<std::filesystem::path> v;
  for (const auto& e : std::filesystem::directory_iterator(LOBEFX_SCENE_DIR))
    if (e.path().extension() == ".toml") v.push_back(e.path());
  std::sort(v.begin(), v.end());
  return v;
}

// "scene_" and the file's stem with every non-alphanumeric character as '_':
// a valid GoogleTest parameter name.
inline std::string scene_test_name(const std::filesystem::path& p) {
  std::string n = "scene_" + p.stem().string();
  std::replace_if(n.begin(), n.end(), [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); }, '_');
  return n;
}

}  // namespace lobefx::testing_files
