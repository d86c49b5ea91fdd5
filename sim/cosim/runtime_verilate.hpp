#pragma once
// A unit verilated at run time: the RTL of any UnitConfig (a scene's plan),
// emitted, verilated and built with its co-simulation harness into a cached
// build directory, then loaded into this process. The cache key is a hash of
// everything the build depends on (the package and tables, the hdl/ sources,
// the harness, the compiler and its flags, Verilator's version), so a second
// run with the same plan loads the built unit without building it again.
// Concurrent builds of one key are safe: each builds in its own temporary
// directory and the first rename wins.
//
// An entry is published with a MANIFEST (written last: the size and FNV-1a
// hash of harness.so and of every rtl/ file). An entry that does not match
// it (a truncated, emptied or deleted file) is never loaded: it is moved
// aside under a lock on the cache directory and rebuilt, and the progress
// callback says so. Opening the cache removes the private build directories
// of processes that are gone (interrupted builds).
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "cosim.hpp"

namespace lobefx::cosim {

struct VerilateOptions {
  std::string cache_dir;  // "" : default_cache_dir()
  std::string name = "scene";
  std::string verilator;  // "" : the one this build used
  std::function<void(const std::string&)> progress;  // a line per long step
  // The RTL: "" is hdl_dir() (hdl/ or $LOBEFX_HDL_DIR). Another directory is
  // the user's own RTL of the unit (rtl_sources()), verilated with the unit's
  // generated package and tables; `top` is its top module, which must have
  // lobefx_top's ports (hdl/README.md, the unit's contract).
  std::string rtl_dir;
  std::string top = "lobefx_top";
};

// The sources of an RTL directory, in order: those its lobefx.f lists, or
// without one every .sv and .v file in it by name; a lobefx_cfg_pkg.sv is
// left out (the unit's own package goes first). std::runtime_error naming
// the directory when it is missing or holds no source.
std::vector<std::string> rtl_sources(const std::string& dir);

// A hash of everything that makes the unit's datapath: its generated package
// and its tables (16 hex digits, FNV-1a). Two units with the same hash are
// the same unit bit for bit; vector manifests and the DPI model carry it.
std::string unit_hash(const UnitModel& model);

// $LOBEFX_CACHE_DIR if set, else the build tree's vl_cache directory.
std::string default_cache_dir();
// "" when the cache entry matches its manifest, else what does not (the first
// file missing, of another size or another hash; no or a cut manifest).
std::string check_cache_entry(const std::string& entry_dir);
// Removes cache_dir/.build-<pid>-<n> and .stale-<pid>-<n> directories whose
// process is gone (not this one's); returns how many.
std::size_t remove_stale_builds(const std::string& cache_dir);

class VerilatedUnit {
 public:
  const std::shared_ptr<const UnitModel>& model() const { return model_; }
  const std::string& dir() const { return dir_; }    // the cache entry
  const std::string& name() const { return name_; }
  bool from_cache() const { return from_cache_; }
  // Why the entry that was there was rebuilt ("" : it was valid, or absent).
  const std::string& damaged() const { return damaged_; }
  double build_seconds() const { return build_seconds_; }
  const std::string& top() const { return top_; }
  // A hash of the RTL it was verilated from (the top module, the sources'
  // names and text): with unit_hash(), what makes two runs of one unit.
  const std::string& rtl_hash() const { return rtl_hash_; }
  // Whether the RTL has lobefx_top's stage signals, so that a mismatch
  // report shows the RTL's stage values (a user's RTL may not).
  bool stage_probe() const { return stage_probe_; }
  // A fresh harness (a fresh verilated model instance on each run).
  std::unique_ptr<Harness> make_harness() const;
  // The same RTL checked against another golden model (tests: a model that
  // is deliberately wrong must be caught where it differs). It must drive
  // the same pins: std::invalid_argument naming what differs (input bits,
  // materials, per-pixel n, normalise, latency) otherwise.
  std::unique_ptr<Harness> make_harness(std::shared_ptr<const UnitModel> golden) const;

 private:
  friend std::shared_ptr<VerilatedUnit> verilate_unit(std::shared_ptr<const UnitModel>,
                                                      const VerilateOptions&);
  using Factory = Harness* (*)(const std::shared_ptr<const UnitModel>*, const char*);
  std::shared_ptr<const UnitModel> model_;
  std::string dir_, name_, damaged_, top_, rtl_hash_;
  bool from_cache_ = false, stage_probe_ = true;
  double build_seconds_ = 0;
  Factory factory_ = nullptr;  // in the loaded shared object (never unloaded)
};

// Emits, verilates and builds the unit of model (or finds it in the cache)
// and loads it. Throws std::runtime_error naming the failing tool, its
// command and its log file.
std::shared_ptr<VerilatedUnit> verilate_unit(std::shared_ptr<const UnitModel> model,
                                             const VerilateOptions& o = {});

// The options of run_cosim for a unit verilated at run time.
CosimOptions cosim_options_for(const std::shared_ptr<VerilatedUnit>& unit);

// The unit of a named configuration (DomainError for an unknown name),
// verilated once per process with o (its name is the configuration's).
std::shared_ptr<VerilatedUnit> named_unit(const std::string& config, const VerilateOptions& o = {});

}  // namespace lobefx::cosim
