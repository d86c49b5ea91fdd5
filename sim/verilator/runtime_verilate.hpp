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

#include "cosim.hpp"

namespace lobefx::cosim {

struct VerilateOptions {
  std::string cache_dir;  // "" : default_cache_dir()
  std::string name = "scene";
  std::string verilator;  // "" : the one this build used
  std::function<void(const std::string&)> progress;  // a line per long step
};

// $LOBEFX_CACHE_DIR if set, else the build tree's vl_cache directory.
std::string default_cache_dir();
// The hdl/ sources verilated at run time: $LOBEFX_HDL_DIR if set (a copy of
// hdl/, e.g. a mutant), else the source tree's hdl/.
std::string hdl_dir();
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
  // A fresh harness (a fresh verilated model instance on each run).
  std::unique_ptr<Harness> make_harness() const;

 private:
  friend std::shared_ptr<VerilatedUnit> verilate_unit(std::shared_ptr<const UnitModel>,
                                                      const VerilateOptions&);
  using Factory = Harness* (*)(const std::shared_ptr<const UnitModel>*, const char*);
  std::shared_ptr<const UnitModel> model_;
  std::string dir_, name_, damaged_;
  bool from_cache_ = false;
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

}  // namespace lobefx::cosim
