#pragma once
// A unit mapped onto the OSU 0.18 um cells for the gate-level and power
// tests: its RTL emitted, Yosys and OpenSTA run (sim/synth/asic_flow.hpp),
// and the vectors those tests drive it with.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <optional>
#include <string>
#include <vector>

#include "asic_flow.hpp"
#include "cli/unit_rtl.hpp"
#include "cosim.hpp"
#include "random_vectors.hpp"
#include "unit_io.hpp"
#include "unit_model.hpp"

namespace lobefx::testing_asic {

inline std::string fresh_dir(const std::string& name) {
  const std::filesystem::path d = std::filesystem::temp_directory_path() / ("lobefx_test_gate_" + name);
  std::filesystem::remove_all(d);
  return d.string();
}

struct MappedUnit {
  cli::ChosenUnit unit;
  UnitModel model;
  synth::AsicReport asic;
};

#ifdef LOBEFX_GATE_NARROW_DIR
// The fixture's mapping of narrow (tests/CMakeLists.txt gate_narrow_mapping)
// copied into dir, when the fixture's RTL is the one just emitted into dir.
inline std::optional<synth::AsicReport> fixture_mapping(const std::string& dir) {
  namespace fs = std::filesystem;
  const fs::path fix = LOBEFX_GATE_NARROW_DIR;
  if (!fs::is_regular_file(fix / "synth/asic-osu018/asic_net.v")) return std::nullopt;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    std::ifstream a(e.path(), std::ios::binary), b(fix / e.path().filename(), std::ios::binary);
    std::ostringstream sa, sb;
    sa << a.rdbuf();
    sb << b.rdbuf();
    if (!b || sa.str() != sb.str()) return std::nullopt;
  }
  fs::create_directories(fs::path(dir) / "synth");
  fs::copy(fix / "synth/asic-osu018", fs::path(dir) / "synth", fs::copy_options::recursive);
  return synth::load_asic(dir, (fs::path(dir) / "synth").string(), "asic-osu018");
}
#endif

// scene or config as choose_unit takes them, pipelined to clock_mhz (0: the
// natural depth), mapped onto target; narrow at its natural depth on osu018
// from the fixture when it can.
inline MappedUnit map_unit(const std::string& scene, const std::string& config, const std::string& tag,
                           double clock_mhz = 0, const std::string& target = "asic-osu018") {
  cli::PipelineRequest req;
  req.clock_mhz = clock_mhz;
  cli::ChosenUnit u = cli::choose_unit(scene, config, req);
  const std::string dir = fresh_dir(tag);
  cli::write_rtl_dir(u, dir);
  std::optional<synth::AsicReport> r;
#ifdef LOBEFX_GATE_NARROW_DIR
  if (scene.empty() && config == "narrow" && clock_mhz == 0 && target == "asic-osu018") r = fixture_mapping(dir);
#endif
  if (!r)
    r = synth::synthesise_asic(dir, dir + "/synth", target,
                               clock_mhz > 0 ? std::optional<double>(clock_mhz) : std::nullopt);
  UnitModel m(u.cfg);
  return {std::move(u), std::move(m), std::move(*r)};
}

inline UnitInput to_input(const cosim::Vector& v) { return {v.in, v.material, v.n}; }

inline std::vector<UnitInput> random_inputs(const UnitModel& m, std::uint64_t seed, std::uint64_t n) {
  const cosim::RandomVectors gen(m, seed);
  std::vector<UnitInput> v;
  for (std::uint64_t i = 0; i < n; ++i) v.push_back(to_input(gen.at(i)));
  return v;
}

// The directed corners (every saturation and clamp the unit reaches), then n random vectors.
inline std::vector<UnitInput> corners_and_random(const UnitModel& m, std::uint64_t seed, std::uint64_t n) {
  std::vector<UnitInput> v;
  for (const auto& d : cosim::directed_vectors(m)) v.push_back(to_input(d));
  for (const auto& r : random_inputs(m, seed, n)) v.push_back(r);
  return v;
}

}  // namespace lobefx::testing_asic
