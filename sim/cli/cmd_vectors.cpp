// lobefx vectors [SCENE | --config NAME] --count N --seed S --out DIR
// [--directed] [--stages]: golden vectors for any simulator. Writes the input
// codes and the expected outputs of the unit as $readmemh files (one value a
// line, one file per port: nx ny nz hx hy hz mat n y out), the same in one
// CSV (vectors.csv, decimal) and a manifest (vectors.json: the ports and
// their widths, the latency, the unit's hash, seed, count, the files). Vector
// i is random vector i of the seed, as in `lobefx cosim` (with --directed the
// directed corners come first, as in cosim's block 0). --stages adds every
// stage value of the spec (core/fixed/unit_model.hpp names), as 64-bit two's
// complement in stage_<name>.memh and as CSV columns. sim/tb/lobefx_tb.sv is
// a self-checking testbench that reads them.
//
// The folder is written beside DIR and published by a rename, as lobefx run
// publishes its reports (report_dir.hpp): DIR holds one whole set, never a
// part of one or the files of an earlier run beside it; a failed write (a
// full disk) or SIGINT / SIGTERM leaves DIR as it was.
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "context.hpp"
#include "cosim.hpp"
#include "flag_checks.hpp"
#include "output_file.hpp"
#include "random_vectors.hpp"
#include "report_dir.hpp"
#include "rtl_emit.hpp"
#include "runtime_verilate.hpp"
#include "sigint.hpp"
#include "unit_model.hpp"
#include "unit_rtl.hpp"

namespace lobefx::cli {
namespace {

namespace fs = std::filesystem;

struct VectorsArgs {
  std::string scene, config, out;
  std::uint64_t count = 1000, seed = 1;
  bool directed = false, stages = false;
};

// v as `width` bits of two's complement, in hex digits enough for the width.
std::string hex(std::int64_t v, int width) {
  const std::uint64_t mask = width >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << width) - 1;
  char b[24];
  std::snprintf(b, sizeof b, "%0*llx", (width + 3) / 4, static_cast<unsigned long long>(static_cast<std::uint64_t>(v) & mask));
  return b;
}

// The stage values of the spec, by name (StageTrace).
std::vector<std::pair<std::string, std::int64_t>> stage_values(const StageTrace& t) {
  std::vector<std::pair<std::string, std::int64_t>> v = {
      {"d0", t.d[0]},     {"d1", t.d[1]},   {"d2", t.d[2]},     {"q_full", t.q_full}, {"t_le0", t.t_le0},
      {"q_hi", t.q_hi},   {"q", t.q},       {"i_r", t.i_r},     {"f_r", t.f_r},       {"r0", t.r0},
      {"r1", t.r1},       {"r", t.r},       {"theta2", t.theta2}, {"s2", t.s2},       {"w_r", t.w_r},
      {"cut", t.cut},     {"w", t.w},       {"i_c", t.i_c},     {"f_c", t.f_c},       {"c0", t.c0},
      {"c1", t.c1},       {"c_i", t.c_i},   {"c", t.c}};
  for (int j = 1; j <= t.k_max; ++j) v.emplace_back("p_" + std::to_string(j), t.p[static_cast<std::size_t>(j - 1)]);
  for (const auto& kv : std::vector<std::pair<std::string, std::int64_t>>{
           {"y_pre", t.y_pre}, {"y", t.y}, {"coef", t.coef}, {"out", t.out}})
    v.push_back(kv);
  return v;
}

// What a vectors folder holds: an existing --out DIR with anything else is refused.
const DirKind& vectors_kind() {
  static const DirKind k{"a lobefx vectors file", "a vectors directory",
                         [](const std::string& n) {
                           return n == "vectors.csv" || n == "vectors.json" ||
                                  (n.size() > 5 && n.compare(n.size() - 5, 5, ".memh") == 0);
                         },
                         false};
  return k;
}

struct Interrupted : std::runtime_error {
  Interrupted() : std::runtime_error("interrupted (" + interrupt_name() + ")") {}
};

// The files into rd's temporary directory; returns the manifest.
nlohmann::ordered_json write_vectors(const ReportDir& rd, const VectorsArgs& a, const ChosenUnit& u) {
  const auto model = std::make_shared<const UnitModel>(u.cfg);
  const UnitConfig& c = model->config();
  const DatapathShape& s = model->shape();
  const int b = c.input_bits, mw = rtl_material_index_bits(model->materials().size());
  const int nw = c.per_pixel_n ? c.n_fmt().width : 1;
  std::vector<cosim::Vector> vs = a.directed ? cosim::directed_vectors(*model) : std::vector<cosim::Vector>{};
  const std::size_t directed = vs.size();
  {
    const cosim::RandomVectors gen(*model, a.seed);
    const std::size_t at = vs.size();
    vs.resize(at + a.count);
    for (std::uint64_t i = 0; i < a.count; ++i) vs[at + i] = gen.at(i);
  }
  const fs::path& dir = rd.tmp();
  struct Port {
    const char* file;  // <file>.memh
    const char* port;  // lobefx_top's
    bool input;
    int width;
  };
  const std::vector<Port> ports = {{"nx", "in_nx", true, b},         {"ny", "in_ny", true, b},
                                   {"nz", "in_nz", true, b},         {"hx", "in_hx", true, b},
                                   {"hy", "in_hy", true, b},         {"hz", "in_hz", true, b},
                                   {"mat", "in_mat", true, mw},      {"n", "in_n", true, nw},
                                   {"y", "out_y", false, s.y_w},     {"out", "out_val", false, s.out_w}};
  std::vector<std::unique_ptr<OutputFile>> memh;
  auto open = [&](const std::string& name) { return std::make_unique<OutputFile>(dir / name); };
  for (const Port& p : ports) memh.push_back(open(std::string(p.file) + ".memh"));
  OutputFile csv(dir / "vectors.csv");
  csv << "index,nx,ny,nz,hx,hy,hz,mat,n,y,out";
  std::vector<std::string> stage_names;
  std::vector<std::unique_ptr<OutputFile>> stage_memh;
  if (a.stages && !vs.empty()) {
    for (const auto& [name, v] : stage_values(model->trace(vs[0].in, vs[0].material, vs[0].n))) {
      (void)v;
      stage_names.push_back(name);
      stage_memh.push_back(open("stage_" + name + ".memh"));
      csv << ",stage_" << name;
    }
  }
  csv << "\n";
  for (std::size_t i = 0; i < vs.size(); ++i) {
    if (i % 4096 == 0 && interrupted()) throw Interrupted();
    const cosim::Vector& v = vs[i];
    const UnitOutput o = model->eval(v.in, v.material, v.n);
    const std::int64_t vals[10] = {v.in[0], v.in[1], v.in[2], v.in[3], v.in[4], v.in[5],
                                   v.material, v.n, o.y, o.out};
    csv << i;
    for (int k = 0; k < 10; ++k) {
      *memh[static_cast<std::size_t>(k)] << hex(vals[k], ports[static_cast<std::size_t>(k)].width) << "\n";
      csv << ',' << vals[k];
    }
    if (!stage_names.empty()) {
      const auto sv = stage_values(model->trace(v.in, v.material, v.n));
      for (std::size_t k = 0; k < sv.size(); ++k) {
        *stage_memh[k] << hex(sv[k].second, 64) << "\n";
        csv << ',' << sv[k].second;
      }
    }
    csv << "\n";
  }
  for (auto& f : memh) f->close();
  for (auto& f : stage_memh) f->close();
  csv.close();

  nlohmann::ordered_json j;
  j["kind"] = "vectors";
  j["unit"] = u.name;
  if (!a.scene.empty()) j["scene"] = a.scene;
  j["unit_hash"] = cosim::unit_hash(*model);
  j["seed"] = a.seed;
  j["count"] = vs.size();
  j["random_vectors"] = a.count;
  j["directed_vectors"] = directed;
  j["latency"] = s.latency;
  j["normalise"] = c.normalise;
  nlohmann::ordered_json pj = nlohmann::ordered_json::object();
  for (const Port& p : ports)
    pj[p.port] = {{"direction", p.input ? "input" : "output"}, {"width", p.width}, {"file", std::string(p.file) + ".memh"}};
  j["ports"] = pj;
  j["csv"] = "vectors.csv";
  j["stage_width"] = stage_names.empty() ? 0 : 64;
  nlohmann::ordered_json st = nlohmann::ordered_json::object();
  for (const auto& n : stage_names) st[n] = "stage_" + n + ".memh";
  j["stages"] = st;
  j["replay"] = "lobefx cosim " + (a.scene.empty() ? "--config " + u.name : "--scene " + a.scene) + " --seed " +
                std::to_string(a.seed) + " --vectors " + std::to_string(a.count) + (a.directed ? " --directed" : "");
  write_file(dir / "vectors.json", j.dump(2) + "\n");
  return j;
}

void run_vectors(Context& ctx, const VectorsArgs& a) {
  const ChosenUnit u = choose_unit(a.scene, a.config);
  ReportDir rd(a.out, vectors_kind());
  const SigintGuard signals;
  nlohmann::ordered_json j;
  try {
    j = write_vectors(rd, a, u);
    if (interrupted()) throw Interrupted();
    rd.publish();
  } catch (const std::exception& e) {
    // The files were written beside DIR: name them where they would have been.
    ctx.err << "lobefx vectors: " << rd.with_tmp_as(e.what(), rd.shown()) << "; " << rd.shown()
            << (rd.existed() ? "/ is unchanged\n" : "/ was not created\n");
    ctx.exit_code = interrupted() ? interrupt_exit_code() : 1;
    return;
  }
  ctx.out << (fs::path(a.out) / "vectors.json").string() << "\n"
          << j["count"].get<std::size_t>() << " vectors (" << j["directed_vectors"].get<std::size_t>()
          << " directed, " << a.count << " random, seed " << a.seed << ") of unit " << u.name << " (hash "
          << j["unit_hash"].get<std::string>() << ", latency " << j["latency"].get<int>() << ")\n";
}

}  // namespace

void register_vectors(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand("vectors", "golden vectors for any simulator: $readmemh files, CSV, JSON manifest");
  auto a = std::make_shared<VectorsArgs>();
  add_path(cmd, "scene", a->scene, "scene file (TOML); the built-in scene if omitted",
           "a scene file (TOML); leave the argument out for the built-in scene");
  add_choice(cmd, "--config", a->config, "a named configuration instead: default | narrow | minimal",
             rtl_config_names());
  add_whole(cmd, "--count", a->count, "random vectors", std::uint64_t{1}, FlagLimits::kVectorsCountMax)
      ->capture_default_str();
  add_seed(cmd, "--seed", a->seed, "seed of the vectors (vector i from seed and i, as in cosim)")
      ->capture_default_str();
  add_out_dir(cmd, "--out", a->out, "output directory (created if missing)")->required();
  cmd->add_flag("--directed", a->directed, "the directed corners first (as in cosim --directed)");
  cmd->add_flag("--stages", a->stages, "every stage value of the spec too (stage_<name>.memh, CSV columns)");
  cmd->callback([&ctx, a] {
    try {
      run_vectors(ctx, *a);
    } catch (const std::exception& e) {
      ctx.err << "lobefx vectors: " << e.what() << "\n";
      ctx.exit_code = 1;
    }
  });
}

}  // namespace lobefx::cli
