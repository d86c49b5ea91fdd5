// The power of a mapped netlist (sim/synth/power.*) held to physics: its
// dynamic part scales with the clock (the energy of an evaluation does not
// depend on it); one vector held, and a stream that stays outside the lobe
// (zero output, inputs that barely move), cost less than random vectors; no
// toggles leave only leakage and the clock; a register bank's switching power
// is 1/2 C V^2 f a with C the liberty's pin capacitances, by hand; the JSON of
// synth --power adds up (stages, frame).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "file_text.hpp"
#include "gate_sim.hpp"
#include "liberty.hpp"
#include "mapped_unit.hpp"
#include "power.hpp"
#include "vec3.hpp"

namespace lobefx {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing_asic::map_unit;

constexpr const char* kOsu018 = "/usr/share/qflow/tech/osu018/osu018_stdcells.lib";

synth::PowerReport power_at(const testing_asic::MappedUnit& m, const synth::GateSimResult& g, double mhz,
                            const std::string& kind) {
  synth::PowerRequest req;
  req.activity = kind;
  req.vectors = g.vectors;
  req.clock_mhz = mhz;
  req.cells = g.activity;
  return synth::analyse_power(m.asic, req);
}

synth::GateSimResult measured(const testing_asic::MappedUnit& m, const std::vector<UnitInput>& v) {
  synth::GateSimOptions o;
  o.with_activity = true;
  auto g = synth::simulate_gate_level(m.asic, m.model, v, o);
  EXPECT_TRUE(g.ok()) << (g.first ? g.first->report() : "results missing");
  return g;
}

double dynamic_mw(const synth::PowerReport& p) { return p.power.internal_mw + p.power.switching_mw; }

TEST(Power, DynamicEnergyOfAnEvaluationDoesNotDependOnTheClock) {
  const auto m = map_unit("", "narrow", "power_clock");
  const auto g = measured(m, testing_asic::random_inputs(m.model, 4, 1000));
  const auto slow = power_at(m, g, 50, "random"), fast = power_at(m, g, 100, "random");
  const double e_slow = dynamic_mw(slow) * 1e3 / 50, e_fast = dynamic_mw(fast) * 1e3 / 100;  // pJ
  std::cout << "narrow, 1000 random vectors: dynamic " << dynamic_mw(slow) << " mW at 50 MHz, " << dynamic_mw(fast)
            << " mW at 100 MHz; " << e_slow << " and " << e_fast << " pJ an evaluation; leakage "
            << slow.power.leakage_mw << " mW\n";
  EXPECT_GT(dynamic_mw(slow), 0);
  EXPECT_NEAR(e_fast / e_slow, 1.0, 0.03);
  EXPECT_NEAR(dynamic_mw(fast) / dynamic_mw(slow), 2.0, 0.06);
  // Leakage is a power, not an energy an evaluation: the same at either clock.
  EXPECT_NEAR(fast.power.leakage_mw, slow.power.leakage_mw, 1e-9);
  EXPECT_GT(slow.power.leakage_mw, 0);
  EXPECT_NEAR(slow.energy_pj_per_eval, slow.power.total_mw() * 1e3 / 50, 1e-9);
  EXPECT_NEAR(fast.energy_pj_per_eval, fast.power.total_mw() * 1e3 / 100, 1e-9);
  // The stages add up to the unit.
  double sum = 0;
  for (const auto& s : fast.stages) sum += s.power.total_mw();
  EXPECT_NEAR(sum, fast.power.total_mw(), 1e-9 * fast.power.total_mw());
  EXPECT_EQ(fast.stages.size(), m.asic.stages.size());
}

// N straight at the viewer, H slowly sweeping beyond every material's cutoff.
std::vector<UnitInput> outside_the_lobe(const UnitModel& model, int count) {
  std::vector<UnitInput> v;
  for (int i = 0; i < count; ++i) {
    const double theta = 1.35 + 0.15 * std::sin(i / 150.0), phi = i / 400.0;
    const Vec3 N{0, 0, 1}, H{std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
    v.push_back({model.quantize(N, H), 0, 0});
  }
  return v;
}

// More toggles, more switching: one vector held (nothing toggles once it is
// in), a stream outside the lobe, random vectors.
TEST(Power, QuieterStreamsCostLessThanRandomVectors) {
  const auto m = map_unit("", "narrow", "power_quiet");
  const auto quiet_v = outside_the_lobe(m.model, 1000);
  for (const auto& x : quiet_v) ASSERT_EQ(m.model.eval(x.in, x.material, x.n).y, 0) << "not outside the lobe";
  const auto random_v = testing_asic::random_inputs(m.model, 4, 1000);
  const std::vector<UnitInput> held_v(200, random_v[7]);
  const auto held = power_at(m, measured(m, held_v), 100, "vectors");
  const auto quiet = power_at(m, measured(m, quiet_v), 100, "vectors");
  const auto random = power_at(m, measured(m, random_v), 100, "random");
  std::cout << "narrow at 100 MHz: one vector held " << held.energy_pj_per_eval << " pJ (mean activity "
            << held.mean_activity << ", switching " << held.power.switching_mw << " mW), outside the lobe "
            << quiet.energy_pj_per_eval << " pJ (mean activity " << quiet.mean_activity << "), random "
            << random.energy_pj_per_eval << " pJ (mean activity " << random.mean_activity << ", switching "
            << random.power.switching_mw << " mW)\n";
  EXPECT_LT(quiet.mean_activity, random.mean_activity / 4);
  EXPECT_LT(quiet.power.switching_mw, random.power.switching_mw / 4);
  EXPECT_LT(quiet.energy_pj_per_eval, random.energy_pj_per_eval);
  // Held: only the first vector's way in toggles, once in 200.
  EXPECT_LT(held.mean_activity, quiet.mean_activity);
  EXPECT_LT(held.mean_activity, 0.01);
  EXPECT_LT(held.power.switching_mw, random.power.switching_mw / 50);
  // What is left is the clock (the flip-flops' clock pins) and leakage.
  EXPECT_GT(held.power.internal_mw, 0);
  EXPECT_LT(held.power.internal_mw, random.power.internal_mw);
  EXPECT_LT(held.energy_pj_per_eval, quiet.energy_pj_per_eval);
  EXPECT_GT(held.energy_pj_per_eval, 0);
  EXPECT_NEAR(held.power.leakage_mw, random.power.leakage_mw, 0.5 * random.power.leakage_mw);
}

// Four flip-flops, each Q driving an inverter and two NAND inputs (or, with
// no flip-flops, the inputs driving them); nothing else switches a load.
struct Bank {
  synth::AsicReport netlist;
  synth::PowerRequest req;
};

Bank register_bank(const std::string& tag, bool flip_flops, const double (&act)[4]) {
  const std::string dir = testing_asic::fresh_dir(tag);
  fs::create_directories(dir);
  std::ofstream net(dir + "/bank.v");
  net << "module lobefx_top(clk, d, y);\n  input clk;\n  input [3:0] d;\n  output [3:0] y;\n"
         "  wire [3:0] q;\n  wire [3:0] nq;\n";
  for (int i = 0; i < 4; ++i) {
    if (flip_flops)
      net << "  DFFPOSX1 r" << i << " (.CLK(clk), .D(d[" << i << "]), .Q(q[" << i << "]));\n";
    else
      net << "  BUFX2 r" << i << " (.A(d[" << i << "]), .Y(q[" << i << "]));\n";
    net << "  INVX1 i" << i << " (.A(q[" << i << "]), .Y(nq[" << i << "]));\n"
        << "  NAND2X1 n" << i << " (.A(q[" << i << "]), .B(q[" << (i + 1) % 4 << "]), .Y(y[" << i << "]));\n";
  }
  net << "endmodule\n";
  Bank b;
  b.netlist.netlist = dir + "/bank.v";
  b.netlist.liberty = kOsu018;
  b.netlist.work_dir = dir;
  b.req.clock_mhz = 200;
  for (int i = 0; i < 4; ++i) {
    b.req.cells["r" + std::to_string(i)] = {act[i], 0.5};
    b.req.cells["i" + std::to_string(i)] = {act[i], 0.5};
    b.req.cells["n" + std::to_string(i)] = {act[i] > 0 ? 0.3 : 0.0, 0.5};
  }
  return b;
}

// The switching power is 1/2 C V^2 f a per Q net, C the load's pin
// capacitances from the .lib (no wire load pre-layout).
TEST(Power, RegisterBankSwitchingIsHalfCV2FaFromTheLiberty) {
  const double act[4] = {0.1, 0.25, 0.4, 0.7};
  auto [r, req] = register_bank("power_bank", true, act);
  const auto p = synth::analyse_power(r, req);

  const synth::Liberty lib = synth::read_liberty(kOsu018);
  const double c_inv = lib.cell("INVX1").pins.at("A").rise_capacitance;
  const double c_a = lib.cell("NAND2X1").pins.at("A").rise_capacitance, c_b = lib.cell("NAND2X1").pins.at("B").rise_capacitance;
  const double v = lib.nom_voltage, f = req.clock_mhz * 1e6;
  double want_w = 0;
  for (int i = 0; i < 4; ++i) {
    const double c_pf = (c_inv + c_a + c_b) * lib.capacitance_unit_pf;  // q[i]: INV A, NAND_i A, NAND_{i-1} B
    want_w += 0.5 * c_pf * 1e-12 * v * v * f * act[i];
  }
  std::cout << "register bank at 200 MHz: switching by hand " << want_w * 1e3 << " mW, OpenSTA "
            << p.power.switching_mw << " mW (C = " << (c_inv + c_a + c_b) << " pF a Q net, V = " << v << ")\n";
  EXPECT_GT(want_w, 0);
  EXPECT_NEAR(p.power.switching_mw / (want_w * 1e3), 1.0, 0.05);
  EXPECT_EQ(p.stages.size(), 1u);
  EXPECT_EQ(p.stages[0].name, "lobefx_top");
  EXPECT_EQ(p.stages[0].cells, 12);
  // A cell OpenSTA has and the activity lacks (or the other way) is an error.
  req.cells.erase("n3");
  EXPECT_THROW(synth::analyse_power(r, req), std::runtime_error);
  req.cells["n3"] = {0.3, 0.5};
  req.cells["ghost"] = {0.3, 0.5};
  EXPECT_THROW(synth::analyse_power(r, req), std::runtime_error);
}

// No toggles: no switching power; what is left is leakage and, where there
// are flip-flops, the clock's internal power at their clock pins.
TEST(Power, NoTogglesLeaveOnlyLeakageAndTheClock) {
  const double none[4] = {0, 0, 0, 0}, some[4] = {0.1, 0.25, 0.4, 0.7};
  auto [regs, regs_req] = register_bank("power_still_regs", true, none);
  const auto still = synth::analyse_power(regs, regs_req);
  auto [regs2, busy_req] = register_bank("power_busy_regs", true, some);
  const auto busy = synth::analyse_power(regs2, busy_req);
  auto [logic, logic_req] = register_bank("power_still_logic", false, none);
  const auto still_logic = synth::analyse_power(logic, logic_req);
  std::cout << "register bank at 200 MHz, no toggles: internal " << still.power.internal_mw << " mW (the clock), "
            << "switching " << still.power.switching_mw << ", leakage " << still.power.leakage_mw
            << "; with toggles: internal " << busy.power.internal_mw << ", switching " << busy.power.switching_mw
            << "; the bank without flip-flops, no toggles: internal " << still_logic.power.internal_mw << ", leakage "
            << still_logic.power.leakage_mw << " mW\n";
  EXPECT_EQ(still.power.switching_mw, 0);
  EXPECT_GT(still.power.internal_mw, 0);  // four clock pins, two edges a period
  EXPECT_GT(still.power.leakage_mw, 0);
  EXPECT_NEAR(still.power.total_mw(), still.power.internal_mw + still.power.leakage_mw, 1e-15);
  EXPECT_GT(busy.power.internal_mw, still.power.internal_mw);
  EXPECT_GT(busy.power.switching_mw, 0);
  EXPECT_NEAR(busy.power.leakage_mw, still.power.leakage_mw, 1e-12);
  // No clock pin: nothing but leakage.
  EXPECT_EQ(still_logic.power.switching_mw, 0);
  EXPECT_EQ(still_logic.power.internal_mw, 0);
  EXPECT_GT(still_logic.power.leakage_mw, 0);
  EXPECT_NEAR(still_logic.energy_pj_per_eval, still_logic.power.leakage_mw * 1e3 / 200, 1e-15);
}

void write_small_scene(const std::string& file) {
  std::ofstream(file) << "[unit]\noutput_bits = 8\naccuracy_ulps = 1\n"
                         "[frame]\nwidth = 64\nheight = 48\nlights = 2\n"
                         "[[material]]\nname = \"satin\"\nn = 20\nk = 2\n";
}

// synth --power --json on a small scene: the figures and how they relate.
TEST(Power, SynthJsonOfASmallSceneAddsUp) {
  const std::string dir = testing_asic::fresh_dir("power_cli");
  fs::create_directories(dir);
  write_small_scene(dir + "/small.toml");
  const auto r = testing_cli::run({"synth", dir + "/small.toml", "--target", "asic-osu018", "--out", dir + "/rtl",
                                   "--power", "--frame-sample", "1000", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  const auto& g = j["gate_level"];
  EXPECT_EQ(g["activity"], "frame");
  EXPECT_EQ(g["vectors"], 1000);
  EXPECT_EQ(g["mismatches"], 0);
  const auto& p = j["power"];
  for (const char* k : {"activity", "vectors", "clock_mhz", "internal_mw", "switching_mw", "leakage_mw", "total_mw",
                        "energy_pj_per_eval", "energy_mj_per_frame", "stages"})
    EXPECT_TRUE(p.contains(k)) << k;
  EXPECT_EQ(p["activity"], "frame");
  EXPECT_EQ(p["vectors"], 1000);
  // Natural depth, no clock asked for: the unit runs at fmax.
  EXPECT_NEAR(p["clock_mhz"].get<double>(), j["fmax_mhz"].get<double>(), 1e-9);
  const double total = p["total_mw"].get<double>();
  EXPECT_NEAR(total, p["internal_mw"].get<double>() + p["switching_mw"].get<double>() + p["leakage_mw"].get<double>(),
              1e-9 * total);
  double sum = 0;
  for (const auto& s : p["stages"]) sum += s["total_mw"].get<double>();
  EXPECT_NEAR(sum, total, 1e-9 * total);
  EXPECT_NEAR(p["energy_pj_per_eval"].get<double>(), total * 1e3 / p["clock_mhz"].get<double>(), 1e-9 * total);
  const long long evals = 64 * 48 * 2;
  EXPECT_EQ(j["frame"]["evaluations"], evals);
  EXPECT_NEAR(p["energy_mj_per_frame"].get<double>(), p["energy_pj_per_eval"].get<double>() * evals * 1e-9, 1e-15);
  std::cout << "small scene (64x48, 2 lights) at " << p["clock_mhz"] << " MHz: " << total << " mW, "
            << p["energy_pj_per_eval"] << " pJ an evaluation, " << p["energy_mj_per_frame"] << " mJ a frame\n";
}

// Slow: run (a unit verilated at run time, the whole job) with a standard-cell target.
TEST(PowerSlow, RunOnAStandardCellTargetReportsThePower) {
  const std::string dir = testing_asic::fresh_dir("power_run");
  fs::create_directories(dir);
  write_small_scene(dir + "/small.toml");
  const auto r = testing_cli::run({"run", dir + "/small.toml", "--target", "asic-osu018", "--cosim-vectors", "2000",
                                   "--out", dir + "/report"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json s = json::parse(testing_files::file_text(dir + "/report/summary.json"));
  ASSERT_TRUE(s.contains("power")) << s.dump(1);
  EXPECT_EQ(s["gate_level"]["mismatches"], 0);
  EXPECT_EQ(s["power"]["activity"], "frame");
  EXPECT_GT(s["power"]["energy_pj_per_eval"].get<double>(), 0);
  EXPECT_NEAR(s["power"]["energy_mj_per_frame"].get<double>(),
              s["power"]["energy_pj_per_eval"].get<double>() * 64 * 48 * 2 * 1e-9, 1e-15);
  EXPECT_NEAR(s["power"]["clock_mhz"].get<double>(), s["hardware"]["measured"]["fmax_mhz"].get<double>(), 1e-9);
}

// Slow (two more mappings): narrow on the three libraries, the same vectors.
// Energy goes as C V^2, and the larger cells have the larger C: from one
// library to the next the energy of an evaluation grows by more than V^2.
TEST(PowerSlow, LargerCellsAtHigherVoltagesCostMoreThanTheirVoltage) {
  double last_pj = 0, last_v = 0;
  for (const char* target : {"asic-osu018", "asic-osu035", "asic-osu050"}) {
    const auto m = map_unit("", "narrow", std::string("power_lib_") + target, 0, target);
    const auto g = measured(m, testing_asic::random_inputs(m.model, 4, 300));
    const auto p = power_at(m, g, 50, "random");
    const double v = synth::read_liberty(m.asic.liberty).nom_voltage;
    std::cout << "narrow on " << target << " (" << v << " V) at 50 MHz, 300 random vectors: " << p.energy_pj_per_eval
              << " pJ an evaluation\n";
    if (last_pj > 0) {
      EXPECT_GT(v, last_v) << target;
      EXPECT_GT(p.energy_pj_per_eval / last_pj, (v / last_v) * (v / last_v)) << target;
    }
    last_pj = p.energy_pj_per_eval;
    last_v = v;
  }
}

// Slow: the default unit (a mapping of minutes) at two clocks.
TEST(PowerSlow, DefaultUnitDynamicEnergyDoesNotDependOnTheClock) {
  const auto m = map_unit("", "default", "power_default");
  const auto g = measured(m, testing_asic::random_inputs(m.model, 4, 600));
  const auto a = power_at(m, g, 25, "random"), b = power_at(m, g, 70, "random");
  std::cout << "default, 600 random vectors: " << a.energy_pj_per_eval << " pJ an evaluation at 25 MHz, "
            << b.energy_pj_per_eval << " at 70 MHz\n";
  EXPECT_NEAR(dynamic_mw(b) * 1e3 / 70 / (dynamic_mw(a) * 1e3 / 25), 1.0, 0.03);
}

}  // namespace
}  // namespace lobefx
