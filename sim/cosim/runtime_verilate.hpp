#pragma once
// A unit verilated at run time: the RTL of any UnitConfig (a scene's plan),
// emitted, verilated and built with its co-simulation harness into a cached
// build directory, then loaded into this process. The cache key is a hash of
// everything the build depends on (the package and tables, the hdl/ sources,
// the harness, the compiler and its flags, Verilator's version, coverage and
// --lint-warn), so a second run with the same plan loads the built unit
// without building it again. Concurrent builds of one key are safe: each
// builds in its own temporary directory and the first rename wins.
//
// An entry is published with a MANIFEST (vl_cache.hpp). An entry that does
// not match it (a truncated, emptied or deleted file) is never loaded: it is
// moved aside under a lock on the cache directory and rebuilt, and the
// progress callback says so. Opening the cache removes the private build
// directories of processes that are gone (interrupted builds). Loading a
// valid entry writes nothing: a read-only cache serves what it holds, and
// only a build needs to write (the error then says the cache is read-only).
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "cosim.hpp"
#include "coverage_counts.hpp"
#include "vl_cache.hpp"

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
  // Verilator's line, branch and toggle coverage in the model (a cache entry
  // of its own: it simulates slower); VerilatedUnit::collect_coverage.
  bool coverage = false;
  // Verilator's lint warnings are errors (naming each warning) unless this
  // is set: then they are passed to progress and the build goes on.
  bool lint_warn = false;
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
  bool coverage() const { return coverage_; }
  // Verilator's lint warnings on the RTL (VerilateOptions::lint_warn), each
  // its first line with the user's file name; kept in the entry.
  const std::vector<std::string>& lint_warnings() const { return lint_warnings_; }
  // A coverage unit: every run of its harnesses from now on adds its counts
  // to `counts` (nullptr: to none); std::logic_error for a unit built without
  // coverage. The counts must outlive the runs.
  void collect_coverage(CoverageCounts* counts) const;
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
  using CoverageHook = int (*)(CoverageCounts*);
  std::shared_ptr<const UnitModel> model_;
  std::string dir_, name_, damaged_, top_, rtl_hash_;
  bool from_cache_ = false, stage_probe_ = true, coverage_ = false;
  std::vector<std::string> lint_warnings_;
  double build_seconds_ = 0;
  Factory factory_ = nullptr;  // in the loaded shared object (never unloaded)
  CoverageHook coverage_hook_ = nullptr;
};

// Emits, verilates and builds the unit of model (or finds it in the cache)
// and loads it. Throws std::runtime_error naming the failing tool, its
// command and its log file; for lint warnings (without lint_warn) each
// warning's line and the way on (--lint-warn); for a build in a cache that
// cannot be written, the cache and that it is read-only.
std::shared_ptr<VerilatedUnit> verilate_unit(std::shared_ptr<const UnitModel> model,
                                             const VerilateOptions& o = {});

// The options of run_cosim for a unit verilated at run time.
CosimOptions cosim_options_for(const std::shared_ptr<VerilatedUnit>& unit);

// The unit of a named configuration (DomainError for an unknown name),
// verilated once per process with o (its name is the configuration's; one
// unit with coverage, one without).
std::shared_ptr<VerilatedUnit> named_unit(const std::string& config, const VerilateOptions& o = {});

// While it lives, what the simulation writes to standard output (the RTL's
// $display, Verilator's $finish line: C stdio on file descriptor 1) goes to
// standard error instead, so that standard output carries only what the
// command prints (its JSON). Process-wide: hold one around a whole run.
class SimulatorOutputToStderr {
 public:
  SimulatorOutputToStderr();
  ~SimulatorOutputToStderr();
  SimulatorOutputToStderr(const SimulatorOutputToStderr&) = delete;
  SimulatorOutputToStderr& operator=(const SimulatorOutputToStderr&) = delete;

 private:
  int saved_ = -1;  // the real standard output
};

}  // namespace lobefx::cosim
