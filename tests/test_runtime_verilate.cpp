// Units verilated at run time (sim/cosim/runtime_verilate.hpp): a scene's
// plan co-simulates bit for bit, the build is cached, a failing tool is named;
// and the cost model's cycles equal the cycles Verilator counts, for scene
// plans and for the configurations verilated at build time.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <map>

#include "cosim.hpp"
#include "cost_model.hpp"
#include "plan.hpp"
#include "rtl_emit.hpp"
#include "runtime_verilate.hpp"

namespace lobefx::cosim {
namespace {

std::shared_ptr<VerilatedUnit> unit_of(const std::string& scene) {
  static std::map<std::string, std::shared_ptr<VerilatedUnit>> built;
  auto& u = built[scene];
  if (!u) {
    const Plan p = derive_plan(load_scene(std::string(LOBEFX_SCENE_DIR) + "/" + scene + ".toml"), {300, 1});
    u = verilate_unit(std::make_shared<const UnitModel>(p.cfg));
  }
  return u;
}

TEST(RuntimeVerilate, ScenePlansCoSimulateBitExact) {
  for (const char* scene : {"glossy", "mixed"}) {
    CosimOptions o = cosim_options_for(unit_of(scene));
    o.vectors = 20000;
    o.stall = 0.2;
    o.gap = 0.1;
    o.directed = true;
    const CosimResult r = run_cosim(o);
    EXPECT_TRUE(r.ok()) << scene << ": " << (r.first ? r.first->report() : "lost/extra");
    EXPECT_GT(r.vectors, 20000u) << scene;  // the directed corners came first
    EXPECT_EQ(r.latency_cycles, static_cast<std::uint64_t>(o.model->shape().latency)) << scene;
  }
}

TEST(RuntimeVerilate, SecondBuildComesFromTheCache) {
  const auto first = unit_of("glossy");
  const auto again = verilate_unit(first->model());
  EXPECT_TRUE(again->from_cache());
  EXPECT_EQ(again->dir(), first->dir());
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(again->dir()) / "rtl" / "lobefx_cfg_pkg.sv"));
  EXPECT_NE(unit_of("mixed")->dir(), first->dir());  // another plan, another entry
}

TEST(RuntimeVerilate, AWrongReferenceIsCaught) {
  const auto u = unit_of("mixed");
  auto h = u->make_harness();
  const auto& m = *u->model();
  const Reference wrong = [&m](const Vector& v) {
    UnitOutput o = m.eval(v.in, v.material);
    if (v.in[0] == 7) o.y ^= 1;  // vector 17 below carries this code
    return o;
  };
  std::vector<Vector> vs(40);
  for (std::size_t i = 0; i < vs.size(); ++i) vs[i] = random_vector(m, 5, i + 1000), vs[i].in[0] = 100;
  vs[17].in[0] = 7;
  RunOptions ro;
  const RunResult r = h->run(list_source(vs), wrong, ro);
  EXPECT_EQ(r.mismatches, 1u);
  ASSERT_TRUE(r.first.has_value());
  EXPECT_EQ(r.first->index, 17u);
}

TEST(RuntimeVerilate, AFailingToolIsNamedWithItsCommandAndLog) {
  VerilateOptions o;
  o.verilator = "/nonexistent/verilator";
  const auto dir = std::filesystem::temp_directory_path() / "lobefx_test_broken_tool";
  std::filesystem::remove_all(dir);
  o.cache_dir = dir.string();  // an empty cache: never found built; the failed build's logs stay there
  try {
    verilate_unit(unit_of("glossy")->model(), o);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("verilator failed"), std::string::npos) << w;
    EXPECT_NE(w.find("/nonexistent/verilator"), std::string::npos) << w;
    EXPECT_NE(w.find("log: " + dir.string()), std::string::npos) << w;
  }
  std::filesystem::remove_all(dir);
}

namespace fs = std::filesystem;

std::shared_ptr<const UnitModel> model_of(const std::string& scene) {
  const Plan p = derive_plan(load_scene(std::string(LOBEFX_SCENE_DIR) + "/" + scene + ".toml"), {300, 1});
  return std::make_shared<const UnitModel>(p.cfg);
}

// The pid of a process that is gone (a child, exited and reaped).
pid_t gone_pid() {
  const pid_t pid = fork();
  if (pid == 0) _exit(0);
  int st = 0;
  waitpid(pid, &st, 0);
  return pid;
}

// A damaged entry (a truncated, an emptied, a deleted file) is never loaded:
// it is rebuilt and the progress callback says so. The entry is first built
// by a child process: this one must not have it loaded when it is truncated.
TEST(RuntimeVerilateCache, ADamagedEntryIsRebuiltAndSaysSo) {
  const fs::path dir = fs::temp_directory_path() / ("lobefx_test_damaged_cache_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const auto model = model_of("glossy");
  VerilateOptions o;
  o.cache_dir = dir.string();
  const pid_t child = fork();
  if (child == 0) {
    try {
      verilate_unit(model, o);
      _exit(0);
    } catch (...) {
      _exit(1);
    }
  }
  int st = 0;
  ASSERT_EQ(waitpid(child, &st, 0), child);
  ASSERT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << "the first build failed";
  fs::path entry;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_directory() && e.path().filename().string()[0] != '.') entry = e.path();
  ASSERT_FALSE(entry.empty());
  ASSERT_EQ(check_cache_entry(entry.string()), "");

  struct Damage {
    const char* what;
    std::function<void()> apply;
    std::string expect;  // in the reason
  };
  const Damage damages[] = {
      {"truncated", [&] { fs::resize_file(entry / "harness.so", fs::file_size(entry / "harness.so") / 2); },
       "harness.so has "},
      {"emptied", [&] { fs::resize_file(entry / "rtl" / "lobefx_c.memh", 0); }, "rtl/lobefx_c.memh has 0 bytes"},
      {"deleted", [&] { fs::remove(entry / "rtl" / "lobefx_cfg_pkg.sv"); }, "rtl/lobefx_cfg_pkg.sv is missing"},
  };
  for (const Damage& d : damages) {
    d.apply();
    EXPECT_NE(check_cache_entry(entry.string()).find(d.expect), std::string::npos)
        << d.what << ": " << check_cache_entry(entry.string());
    std::vector<std::string> lines;
    VerilateOptions vo = o;
    vo.progress = [&lines](const std::string& l) { lines.push_back(l); };
    const auto u = verilate_unit(model, vo);
    EXPECT_FALSE(u->from_cache()) << d.what;
    EXPECT_NE(u->damaged().find(d.expect), std::string::npos) << d.what << ": " << u->damaged();
    ASSERT_FALSE(lines.empty()) << d.what;
    EXPECT_NE(lines[0].find("is damaged (" + d.expect), std::string::npos) << lines[0];
    EXPECT_NE(lines[0].find(entry.string()), std::string::npos) << lines[0];
    EXPECT_EQ(check_cache_entry(entry.string()), "") << d.what;
    CosimOptions co = cosim_options_for(u);
    co.vectors = 2000;
    co.directed = true;
    const CosimResult r = run_cosim(co);
    EXPECT_TRUE(r.ok()) << d.what << ": " << (r.first ? r.first->report() : "lost/extra");
  }
  // Nothing of the damaged entries is left beside the rebuilt one.
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    EXPECT_TRUE(n == entry.filename().string() || n == ".lock") << n;
  }
  fs::remove_all(dir);
}

// The private build directories of processes that are gone (interrupted
// builds) are removed when the cache is opened; a live process's are kept.
TEST(RuntimeVerilateCache, BuildsOfGoneProcessesAreRemoved) {
  const fs::path dir = fs::temp_directory_path() / ("lobefx_test_stale_cache_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const pid_t gone = gone_pid();
  const std::string g = std::to_string(gone);
  for (const std::string& n : {".build-" + g + "-0", ".stale-" + g + "-3", ".build-" + std::to_string(getpid()) + "-5",
                              std::string(".build-1-0"), std::string(".build-x-0"), std::string("0123abcd")})
    fs::create_directories(dir / n / "vl");
  EXPECT_EQ(remove_stale_builds(dir.string()), 2u);
  EXPECT_FALSE(fs::exists(dir / (".build-" + g + "-0")));
  EXPECT_FALSE(fs::exists(dir / (".stale-" + g + "-3")));
  EXPECT_TRUE(fs::exists(dir / (".build-" + std::to_string(getpid()) + "-5")));  // this process's
  EXPECT_TRUE(fs::exists(dir / ".build-1-0"));                                   // pid 1 is alive
  EXPECT_TRUE(fs::exists(dir / ".build-x-0"));
  EXPECT_TRUE(fs::exists(dir / "0123abcd"));
  fs::remove_all(dir);

  // Opening the cache does it: an interrupted build in the default cache is
  // gone after a plan is loaded from it.
  const auto u = unit_of("glossy");
  const fs::path stale = fs::path(u->dir()).parent_path() / (".build-" + std::to_string(gone_pid()) + "-0");
  fs::create_directories(stale / "rtl");
  EXPECT_TRUE(verilate_unit(u->model())->from_cache());
  EXPECT_FALSE(fs::exists(stale));
}

// Runs f in a child process that cannot write `dir` (as nobody when this
// process is root, whom permissions do not stop); its exit code, and what it
// wrote into the pipe (an error's message).
std::pair<int, std::string> in_child_without_write(const fs::path& dir, const std::function<void(int fd)>& f) {
  for (const auto& e : fs::recursive_directory_iterator(dir))
    fs::permissions(e.path(), fs::perms::owner_write | fs::perms::group_write | fs::perms::others_write,
                    fs::perm_options::remove);
  fs::permissions(dir, fs::perms::owner_write | fs::perms::group_write | fs::perms::others_write,
                  fs::perm_options::remove);
  int fds[2];
  if (pipe(fds) != 0) return {-1, "pipe"};
  const pid_t child = fork();
  if (child == 0) {
    ::close(fds[0]);
    if (geteuid() == 0 && (setgid(65534) != 0 || setuid(65534) != 0)) _exit(3);
    f(fds[1]);
    _exit(0);
  }
  ::close(fds[1]);
  std::string msg;
  char b[4096];
  for (ssize_t n; (n = ::read(fds[0], b, sizeof b)) > 0;) msg.append(b, static_cast<std::size_t>(n));
  ::close(fds[0]);
  int st = 0;
  waitpid(child, &st, 0);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, msg};
}

void restore_write(const fs::path& dir) {
  fs::permissions(dir, fs::perms::owner_write, fs::perm_options::add);
  for (const auto& e : fs::recursive_directory_iterator(dir))
    fs::permissions(e.path(), fs::perms::owner_write, fs::perm_options::add);
}

// A read-only cache that holds the unit's valid entry loads it and writes
// nothing; a unit it does not hold is an error that says the cache is
// read-only and names it.
TEST(RuntimeVerilateCache, AReadOnlyCacheServesItsEntries) {
  const auto u = unit_of("glossy");
  const fs::path ro = fs::temp_directory_path() / ("lobefx_test_ro_cache_" + std::to_string(getpid()));
  fs::remove_all(ro);
  fs::create_directories(ro);
  fs::copy(u->dir(), ro / fs::path(u->dir()).filename(), fs::copy_options::recursive);
  const auto other = model_of("mixed");  // not in it
  const auto [code, msg] = in_child_without_write(ro, [&](int fd) {
    auto say = [fd](const std::string& m) { (void)!::write(fd, m.data(), m.size()); };
    VerilateOptions o;
    o.cache_dir = ro.string();
    try {
      const auto hit = verilate_unit(u->model(), o);
      if (!hit->from_cache()) {
        say("the entry was rebuilt");
        _exit(1);
      }
      CosimOptions co = cosim_options_for(hit);
      co.vectors = 2000;
      if (!run_cosim(co).ok()) {
        say("the loaded unit disagrees with the model");
        _exit(1);
      }
    } catch (const std::exception& e) {
      say(std::string("loading: ") + e.what());
      _exit(1);
    }
    try {
      verilate_unit(other, o);
      say("a build in a read-only cache did not fail");
      _exit(1);
    } catch (const std::exception& e) {
      say(e.what());
    }
  });
  restore_write(ro);
  EXPECT_EQ(code, 0) << msg;
  EXPECT_NE(msg.find("the cache directory " + ro.string() + " is read-only"), std::string::npos) << msg;
  EXPECT_NE(msg.find("--cache-dir"), std::string::npos) << msg;
  // Nothing was written into it.
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(ro)) names.push_back(e.path().filename().string());
  EXPECT_EQ(names, std::vector<std::string>{fs::path(u->dir()).filename().string()});
  fs::remove_all(ro);
}

// Cycles from the first input to the last result, as Verilator counts them,
// against UnitCost::cycles_for: back to back, and with back-pressure (each
// refused result costs one cycle).
void expect_cycles_match(Harness& h, const UnitCost& cost, const std::string& what) {
  for (std::uint64_t n : {1u, 2u, 13u, 5000u}) {
    for (double stall : {0.0, 0.25}) {
      RunOptions ro;
      ro.stall = stall;
      ro.seed = n;
      const RunResult r = h.run(random_source(h.model(), 3, n), ro);
      ASSERT_TRUE(r.ok()) << what;
      EXPECT_EQ(r.outputs, n) << what;
      if (stall == 0) {
        EXPECT_EQ(r.blocked_cycles, 0u) << what;
      }
      EXPECT_EQ(static_cast<long long>(r.busy_cycles()),
                cost.cycles_for(static_cast<long long>(n), static_cast<long long>(r.blocked_cycles)))
          << what << " n=" << n << " stall=" << stall;
    }
  }
}

TEST(CostModel, EstimatedCyclesEqualVerilatorCycles) {
  for (const char* scene : {"glossy", "mixed"}) {
    const auto u = unit_of(scene);
    auto h = u->make_harness();
    expect_cycles_match(*h, unit_cost(u->model()->config(), u->model()->materials().size()), scene);
  }
  for (const auto& name : configs()) {
    auto h = make_harness(name);
    expect_cycles_match(*h, unit_cost(h->model().config(), h->model().materials().size()), name);
  }
}

}  // namespace
}  // namespace lobefx::cosim
