#include "gate_sim.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "cell_netlist.hpp"
#include "liberty.hpp"
#include "rtl_emit.hpp"
#include "output_file.hpp"
#include "text_files.hpp"
#include "tool.hpp"
#include "vcd_activity.hpp"

namespace lobefx::synth {

extern const char* const kGateTbV;

namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace {

constexpr const char* kTb = "lobefx_gate_tb";
// The testbench's instance of lobefx_top: the root scope of its waveform.
constexpr const char* kDutScope = "dut";
// Verilator's flags beyond the build's: -fno-const-bit-op-tree, see gate_sim.hpp.
const std::vector<std::string> kVerilatorFlags = {
    "--binary", "-j", "1", "-O3", "-fno-const-bit-op-tree", "--trace", "--trace-underscore",
    "-Wno-fatal", "-Wno-lint", "-Wno-style", "-Wno-UNOPTFLAT",
    "-MAKEFLAGS", "OPT_FAST=-O2 OPT_SLOW=-O0 OPT_GLOBAL=-O1"};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string hex(std::int64_t v, int width) {
  const std::uint64_t mask = width >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << width) - 1;
  char b[24];
  std::snprintf(b, sizeof b, "%llx", static_cast<unsigned long long>(static_cast<std::uint64_t>(v) & mask));
  return b;
}

// 64-bit FNV-1a over the texts, each followed by a separator.
std::string text_hash(const std::vector<std::string>& texts) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const auto& t : texts) {
    for (const unsigned char c : t) h = (h ^ c) * 0x100000001b3ULL;
    h = (h ^ 0xffU) * 0x100000001b3ULL;
  }
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

std::string need_program(const std::string& prog, const std::string& what) {
  const std::string p = find_program(prog);
  if (p.empty())
    throw ToolError(prog, prog, "", "program not found or not executable: " + prog + " (" + what + ")");
  return p;
}

void check_run(const ToolRun& run, const std::string& tool, const std::string& log, int timeout_s) {
  if (run.timed_out) throw ToolError(tool, run.command, log, "timed out after " + std::to_string(timeout_s) + " s");
  if (run.exit_code != 0)
    throw ToolError(tool, run.command, log,
                    "failed (exit " + std::to_string(run.exit_code) + "):" + log_excerpt(log));
}

// The waveform, read from a pipe in a thread while the simulator writes it.
class PipeReader {
 public:
  explicit PipeReader(fs::path fifo) : fifo_(std::move(fifo)) {
    std::error_code ec;
    fs::remove(fifo_, ec);
    if (::mkfifo(fifo_.c_str(), 0600) != 0)
      throw std::runtime_error("cannot make the pipe " + fifo_.string() + ": " + std::strerror(errno));
    thread_ = std::thread([this] {
      std::ifstream f(fifo_, std::ios::binary);  // blocks until the simulator opens it
      try {
        if (!f) throw std::runtime_error("cannot open the pipe " + fifo_.string());
        activity_.read(f, fifo_.string(), kDutScope);
      } catch (...) {
        error_ = std::current_exception();
        // Drain it: a writer left with a full pipe would never finish.
        f.clear();
        while (f.ignore(std::numeric_limits<std::streamsize>::max())) {
        }
      }
      done_ = true;
    });
  }
  PipeReader(const PipeReader&) = delete;
  PipeReader& operator=(const PipeReader&) = delete;
  ~PipeReader() {
    if (thread_.joinable()) finish();
  }

  // After the simulator has ended: a reader still waiting for it to open the
  // pipe (it failed first) is let go with an end of file.
  const VcdActivity& finish() {
    while (!done_) {
      const int fd = ::open(fifo_.c_str(), O_WRONLY | O_NONBLOCK);
      if (fd >= 0) {
        ::close(fd);
        break;
      }
      if (errno != ENXIO) break;  // ENXIO: the reader has not opened it yet
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    thread_.join();
    std::error_code ec;
    fs::remove(fifo_, ec);
    if (error_) std::rethrow_exception(error_);
    return activity_;
  }

 private:
  fs::path fifo_;
  std::thread thread_;
  std::atomic<bool> done_{false};
  std::exception_ptr error_;
  VcdActivity activity_;
};

// The Verilator build of this netlist's testbench: cache_dir/gate-HASH/Vlobefx_gate_tb,
// built in a private directory and renamed into place (the first build wins).
std::string verilator_build(const AsicReport& mapped, const std::string& tb_text, const GateSimOptions& opt,
                            const fs::path& work, GateSimResult& r) {
  const std::string verilator = find_program(opt.verilator), yosys = find_program(opt.yosys);
  // The version is part of the key: a newer Verilator builds anew.
  const fs::path ver_log = work / "verilator_version.log";
  std::error_code ec;
  fs::remove(ver_log, ec);
  const ToolRun vr = run_tool({verilator, "--version"}, ver_log.string(), 60);
  check_run(vr, opt.verilator, ver_log.string(), 60);
  std::vector<std::string> key = {read_text(mapped.netlist), read_text(mapped.liberty), tb_text, read_text(ver_log)};
  key.insert(key.end(), kVerilatorFlags.begin(), kVerilatorFlags.end());
  const fs::path cache = opt.cache_dir.empty() ? work / "verilator" : fs::path(opt.cache_dir);
  const fs::path entry = fs::absolute(cache / ("gate-" + text_hash(key)));
  const fs::path exe = entry / (std::string("V") + kTb);
  if (find_program(exe.string()).empty()) {
    const fs::path tmp = fs::absolute(cache / ("gate-build-" + std::to_string(::getpid())));
    fs::remove_all(tmp, ec);
    fs::create_directories(tmp);
    const auto t0 = std::chrono::steady_clock::now();
    // The cells' functions as plain Verilog (read_liberty without -lib).
    const fs::path cells = tmp / "cells.v", ylog = tmp / "cells_yosys.log";
    const ToolRun y = run_tool({yosys, "-q", "-p", "read_liberty " + mapped.liberty + "; write_verilog -noattr " + cells.string()},
                               ylog.string(), opt.build_timeout_s);
    check_run(y, opt.yosys, ylog.string(), opt.build_timeout_s);
    write_file(tmp / "gate_tb.v", tb_text);
    std::vector<std::string> argv = {verilator};
    argv.insert(argv.end(), kVerilatorFlags.begin(), kVerilatorFlags.end());
    argv.insert(argv.end(), {"--top-module", kTb, "--Mdir", tmp.string(), cells.string(), mapped.netlist,
                             (tmp / "gate_tb.v").string()});
    const fs::path blog = tmp / "verilator_build.log";
    const ToolRun b = run_tool(argv, blog.string(), opt.build_timeout_s);
    check_run(b, opt.verilator, blog.string(), opt.build_timeout_s);
    if (find_program((tmp / exe.filename()).string()).empty())
      throw ToolError(opt.verilator, b.command, blog.string(), "built no " + (tmp / exe.filename()).string());
    r.build_seconds = seconds_since(t0);
    fs::create_directories(cache);
    fs::rename(tmp, entry, ec);
    if (ec) {  // another process built it meanwhile
      fs::remove_all(tmp, ec);
      if (find_program(exe.string()).empty())
        throw std::runtime_error("cannot move the Verilator build " + tmp.string() + " to " + entry.string());
    }
  } else {
    r.cached_build = true;
  }
  return exe.string();
}

// Icarus's runtime: --vvp, else vvp beside the compiler.
std::string vvp_program(const GateSimOptions& opt) {
  if (!find_program(opt.vvp).empty()) return opt.vvp;
  return (fs::path(find_program(opt.iverilog)).parent_path() / "vvp").string();
}

// The simulator's command for the run (building it first where needed).
std::vector<std::string> simulator_command(const AsicReport& mapped, const std::string& tb_text, const GateSimOptions& opt,
                                           const fs::path& work, GateSimResult& r) {
  check_gate_tools(opt, mapped.liberty);
  if (opt.simulator == "verilator") return {verilator_build(mapped, tb_text, opt, work, r)};
  const fs::path tb = work / "gate_tb.v", image = work / "gate_tb.vvp", log = work / "gate_build.log";
  write_file(tb, tb_text);
  std::error_code ec;
  fs::remove(log, ec);
  const auto t0 = std::chrono::steady_clock::now();
  const ToolRun c = run_tool({find_program(opt.iverilog), "-g2012", "-o", image.string(), "-s", kTb, mapped.netlist,
                              cell_models_for(mapped.liberty), tb.string()},
                             log.string(), opt.build_timeout_s);
  check_run(c, opt.iverilog, log.string(), opt.build_timeout_s);
  r.build_seconds = seconds_since(t0);
  return {vvp_program(opt), "-n", image.string()};
}

std::optional<std::int64_t> parse_hex(const std::string& s) {
  if (s.empty() || s.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos || s.size() > 15)
    return std::nullopt;
  return static_cast<std::int64_t>(std::stoull(s, nullptr, 16));
}

// Every cell's output net in the waveform, per vector.
std::map<std::string, CellActivity> cell_activity(const AsicReport& mapped, const VcdActivity& vcd,
                                                  std::uint64_t vectors) {
  const Liberty lib = read_liberty(mapped.liberty);
  const CellNetlist net = read_cell_netlist(mapped.netlist, "lobefx_top");
  const double span = vcd.end_time() - vcd.start_time();
  std::map<std::string, CellActivity> out;
  std::vector<std::string> missing;
  for (const NetlistCell& c : net.cells) {
    const LibertyCell& lc = lib.cell(c.type);
    const auto outs = lc.outputs();
    if (outs.size() != 1)
      throw std::runtime_error(mapped.netlist + ": cell " + c.full_name() + " (" + c.type + ") has " +
                               std::to_string(outs.size()) + " outputs; the activity is counted for cells of one output");
    const NetBit* n = c.pin(outs[0]);
    CellActivity a;
    if (n && !n->constant()) {
      std::string path;
      for (std::size_t i = 0; i + 1 < c.path.size(); ++i) path += c.path[i] + "/";
      const auto b = vcd.find(path + n->name, n->bit);
      if (!b) {
        if (missing.size() < 5) missing.push_back(path + n->name + (n->bit >= 0 ? "[" + std::to_string(n->bit) + "]" : ""));
        continue;
      }
      a.toggles_per_vector = static_cast<double>(b->toggles) / static_cast<double>(vectors);
      a.duty = span > 0 ? b->high_time / span : 0;
    }
    out[c.full_name()] = a;
  }
  if (!missing.empty()) {
    std::string list;
    for (const auto& m : missing) list += " " + m;
    throw std::runtime_error("the waveform of " + mapped.netlist + " has no net" + list +
                             " (a cell's output; the simulator dropped it?)");
  }
  return out;
}

}  // namespace

void check_gate_tools(const GateSimOptions& opt, const std::string& liberty) {
  if (opt.simulator == "verilator") {
    need_program(opt.verilator, "Debian package verilator; bootstrap.sh installs it");
    need_program(opt.yosys, "Yosys writes the liberty's cells as Verilog; Debian package yosys");
    return;
  }
  need_program(opt.iverilog, "Icarus Verilog: Debian package iverilog; bootstrap.sh installs it");
  need_program(vvp_program(opt), "Icarus Verilog's runtime: Debian package iverilog");
  if (cell_models_for(liberty).empty())
    throw std::runtime_error(liberty + ": no Verilog model of its cells beside it (" +
                             fs::path(liberty).replace_extension(".v").string() +
                             "), which Icarus needs; use --gate-sim verilator (the liberty's functions)");
}

const std::vector<std::string>& gate_simulators() {
  static const std::vector<std::string> v = {"icarus", "verilator"};
  return v;
}

std::string cell_models_for(const std::string& liberty) {
  fs::path v = liberty;
  v.replace_extension(".v");
  std::error_code ec;
  return fs::is_regular_file(v, ec) ? v.string() : "";
}

std::string GateMismatch::report() const {
  std::ostringstream o;
  o << "MISMATCH at vector " << index << " (the gate-level netlist against the model)\n"
    << "  input: nx ny nz hx hy hz = " << v.in[0] << " " << v.in[1] << " " << v.in[2] << " " << v.in[3] << " "
    << v.in[4] << " " << v.in[5] << ", material " << v.material << ", n code " << v.n << "\n"
    << "  gate:  y = 0x" << gate_y << " out = 0x" << gate_out << "\n"
    << "  model: y = 0x" << hex(model.y, 64) << " out = 0x" << hex(model.out, 64) << " (y = " << model.y
    << ", out = " << model.out << ")\n"
    << "--- model stages (core/fixed/unit_model.hpp names) ---\n"
    << model_stages;
  return o.str();
}

GateSimResult simulate_gate_level(const AsicReport& mapped, const UnitModel& model, const std::vector<UnitInput>& vectors,
                                  const GateSimOptions& opt) {
  bool known = false;
  for (const auto& s : gate_simulators()) known = known || s == opt.simulator;
  if (!known) throw std::invalid_argument("gate-level simulator '" + opt.simulator + "': allowed icarus | verilator");
  if (vectors.empty()) throw std::invalid_argument("gate-level simulation: no vectors");
  const fs::path work = fs::absolute(fs::path(mapped.work_dir) / "gate");
  fs::create_directories(work);
  for (const std::string& p : {work.string(), mapped.netlist, mapped.liberty})
    if (p.find_first_of(" \t\n\"';") != std::string::npos)
      throw std::runtime_error("path " + p + ": no blanks, quotes or ';' allowed (simulator arguments)");

  GateSimResult r;
  r.simulator = opt.simulator;
  r.netlist = mapped.netlist;
  r.work_dir = work.string();
  const UnitConfig& c = model.config();
  const int b = c.input_bits, mw = rtl_material_index_bits(model.materials().size());
  const int nw = c.per_pixel_n ? c.n_fmt().width : 1;
  const std::string tb_text = fill_template(kGateTbV, {{"B", std::to_string(b)},
                                                       {"MW", std::to_string(mw)},
                                                       {"NW", std::to_string(nw)},
                                                       {"YW", std::to_string(model.shape().y_w)},
                                                       {"OW", std::to_string(model.shape().out_w)}});
  const std::vector<std::string> cmd = simulator_command(mapped, tb_text, opt, work, r);

  const fs::path inputs = work / "inputs.hex", outputs = work / "outputs.hex", fifo = work / "activity.vcd";
  {
    std::ofstream f(inputs, std::ios::binary);
    for (const UnitInput& v : vectors) {
      for (int k = 0; k < 6; ++k) f << hex(v.in[static_cast<std::size_t>(k)], b) << ' ';
      f << hex(v.material, mw) << ' ' << hex(v.n, nw) << '\n';
    }
    if (!f) throw std::runtime_error("cannot write " + inputs.string());
  }
  std::vector<std::string> argv = cmd;
  argv.insert(argv.end(), {"+inputs=" + inputs.string(), "+outputs=" + outputs.string(),
                           "+count=" + std::to_string(vectors.size())});
  if (opt.with_activity) argv.push_back("+vcd=" + fifo.string());
  r.log = (work / "gate_sim.log").string();
  std::error_code ec;
  fs::remove(r.log, ec);
  fs::remove(outputs, ec);

  const auto t0 = std::chrono::steady_clock::now();
  std::optional<PipeReader> pipe;
  if (opt.with_activity) pipe.emplace(fifo);
  const ToolRun run = run_tool(argv, r.log, opt.sim_timeout_s);
  const VcdActivity* vcd = pipe ? &pipe->finish() : nullptr;
  r.seconds = seconds_since(t0);
  check_run(run, opt.simulator, r.log, opt.sim_timeout_s);

  // LOBEFX_GATE DONE sent results cycles
  {
    std::ifstream lf(r.log);
    bool done = false;
    for (std::string line; std::getline(lf, line);) {
      std::istringstream s(line);
      std::string tag, what;
      s >> tag >> what;
      if (tag != "LOBEFX_GATE") continue;
      if (what == "FAIL")
        throw ToolError(opt.simulator, run.command, r.log, "the testbench failed:" + line.substr(line.find("FAIL") + 4));
      if (what == "DONE") done = static_cast<bool>(s >> r.vectors >> r.results >> r.cycles);
    }
    if (!done) throw ToolError(opt.simulator, run.command, r.log, "the testbench did not finish:" + log_excerpt(r.log));
  }

  std::ifstream of(outputs);
  if (!of) throw std::runtime_error("the simulator wrote no " + outputs.string());
  std::uint64_t i = 0;
  for (std::string y, out; of >> y >> out; ++i) {
    if (i >= vectors.size()) break;
    const UnitInput& v = vectors[i];
    const UnitOutput m = model.eval(v.in, v.material, v.n);
    const auto gy = parse_hex(y), go = parse_hex(out);
    if (gy && go && *gy == m.y && *go == m.out) continue;
    if (r.mismatches++ == 0) r.first = GateMismatch{i, v, y, out, m, to_string(model.trace(v.in, v.material, v.n))};
  }
  r.results = i;
  r.missing = vectors.size() > i ? vectors.size() - i : 0;
  if (vcd) {
    r.activity = cell_activity(mapped, *vcd, vectors.size());
    r.vcd_changes = vcd->changes();
  }
  return r;
}

ordered_json to_json(const GateSimResult& r) {
  ordered_json j;
  j["simulator"] = r.simulator;
  j["vectors"] = r.vectors;
  j["mismatches"] = r.mismatches;
  j["seconds"] = r.seconds;
  j["results"] = r.results;
  j["missing"] = r.missing;
  j["cycles"] = r.cycles;
  j["build_seconds"] = r.build_seconds;
  j["cached_build"] = r.cached_build;
  j["vectors_per_second"] = r.seconds > 0 ? static_cast<double>(r.vectors) / r.seconds : 0.0;
  if (r.first) {
    const auto& m = *r.first;
    j["first_mismatch"] = {{"index", m.index},
                           {"input", {m.v.in[0], m.v.in[1], m.v.in[2], m.v.in[3], m.v.in[4], m.v.in[5]}},
                           {"material", m.v.material},
                           {"n", m.v.n},
                           {"gate_y", m.gate_y},
                           {"gate_out", m.gate_out},
                           {"model_y", m.model.y},
                           {"model_out", m.model.out}};
  } else {
    j["first_mismatch"] = nullptr;
  }
  j["log"] = r.log;
  return j;
}

}  // namespace lobefx::synth
