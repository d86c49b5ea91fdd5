#include "timing_model.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <stdexcept>

#include "datapath_shape.hpp"
#include "osu018_fit.hpp"
#include "tables.hpp"

namespace lobefx {

namespace {

// The osu018 model: the block fits and the area factors generated at build
// time from sim/synth/calibration (constants.py: fit.py of cal.csv,
// fit_units.py's area_factors.csv). The rest is fitted to the stages of
// pipelined units in STA, not to blocks: the load-enable mux, the power
// stage's select, the ready chain (a base and a step per register), the
// partial products' sum step and the share of q * r that adds after the R
// table's read, and the planner's margin for the model's error.
TargetModel osu018() {
  namespace F = osu018_fit;
  TargetModel m{};
  m.target = "asic-osu018";
  m.description = "OSU 0.18 um cells, calibrated by OpenSTA on 76 blocks (sim/synth/calibration)";
  m.mul_c0 = F::mul_c0, m.mul_c1 = F::mul_c1;
  m.smul_c0 = F::smul_c0, m.smul_c1 = F::smul_c1;
  m.add_c0 = F::add_c0, m.add_c1 = F::add_c1;
  m.cmpc_c0 = F::cmpc_c0, m.cmpc_c1 = F::cmpc_c1;
  m.shr_c0 = F::shr_c0, m.shr_c1 = F::shr_c1;
  m.rom_c0 = F::rom_c0, m.rom_ca = F::rom_ca, m.rom_cd = F::rom_cd;
  m.romi_c0 = F::romi_c0, m.romi_ca = F::romi_ca, m.romi_cd = F::romi_cd;
  m.t_reg = F::t_reg;
  m.t_enable = 0.25;
  m.power_mux = 0.3;
  m.ctrl_c0 = 0.96, m.ctrl_c1 = 0.135;
  m.plan_margin = 0.05;
  m.sum_step = 0.57;
  m.chain_product = 0.7;
  m.mul_a2 = F::mul_a2, m.mul_a1 = F::mul_a1;
  m.smul_a2 = F::smul_a2, m.smul_a1 = F::smul_a1;
  m.add_a1 = F::add_a1;
  m.cmpc_a1 = F::cmpc_a1;
  m.rom_a0 = F::rom_a0, m.rom_ae = F::rom_ae, m.rom_ad = F::rom_ad;
  m.romi_a0 = F::romi_a0, m.romi_aa = F::romi_aa, m.romi_ad = F::romi_ad, m.romi_as = F::romi_as;
  m.flop_area = F::flop_area;  // a flip-flop and its load-enable mux
  static_assert(std::size(F::area_factor) == kAreaKinds);
  std::copy(std::begin(F::area_factor), std::end(F::area_factor), m.area_factor);
  return m;
}

// The other OSU libraries: osu018's fits scaled by narrow's measured ratio
// (osu035 11.41 / 7.25 ns, 800312 / 200070 um^2; osu050 13.53 ns,
// 1797003 um^2): not calibrated block by block.
TargetModel scaled(const std::string& target, const std::string& what, double d, double a) {
  TargetModel m = osu018();
  m.target = target;
  m.description = what + ": osu018's model scaled by narrow's measured delay and area ratios (not calibrated)";
  m.calibrated = false;
  m.delay_scale = d;
  m.area_scale = a;
  return m;
}

// The iCE40UP5K (nextpnr-ice40 after synth_ice40 -dsp -abc9): osu018's
// shapes with the LUT logic scaled to nextpnr's paths on narrow at several
// depths (sim/synth/calibration/ice40_cal.csv, ice40_run.sh). Every cut
// runs at 54.6 MHz, its worst piece cos's clamp (18.3 ns): the scale is the
// one that puts the model's worst piece of every cut there. The 5 x 5
// squares in LUTs measure 1.5 times osu018's shape (16.7 ns), a compare with
// a constant is a carry chain as long as an adder's (scale's rounding and
// saturation after its SB_MAC16, 27.3 ns uncut), the ready chain 27.2 ns
// through 12 registers (5 ns, then 1.85 a register). On the merged RTL a
// chain of 5 to 8 registers costs 18.3 to 21.4 ns over nextpnr seeds 1-3,
// one of 20 up to 32.1 ns (ice40_chain_cal.csv): flatter than the line.
// Planned on that refit (15.5 ns + 0.8 a register, the slowest seed),
// narrow at 50 MHz takes skid buffers down to chains of 4 and reaches 46.8
// to 52.2 MHz (seeds 1-4), against 50.2 to 54.6 (seeds 1-8) on the line: a
// skid buffer costs the UP5K about what the chain it shortens saves, so the
// planner keeps the line. An SB_MAC16 product
// costs the route into it: nextpnr times the DSP's ports as registers
// (0.1 ns setup), not its multiplier. Fitted on one unit's points, not
// block by block; its area is LUTs and DSPs (ice40_resources), not um^2.
TargetModel ice40() {
  TargetModel m = scaled("ice40-up5k", "iCE40UP5K", 5.66, 0.0);
  m.description =
      "iCE40UP5K: osu018's shapes scaled to nextpnr-ice40 on narrow at 7 depths (sim/synth/calibration/ice40_cal.csv; "
      "area in LUT4 and SB_MAC16: area_model.hpp's ice40_resources)";
  m.mul_c0 *= 1.5, m.mul_c1 *= 1.5, m.smul_c0 *= 1.5, m.smul_c1 *= 1.5;
  m.cmpc_c0 = m.add_c0, m.cmpc_c1 = m.add_c1;
  m.ctrl_c0 = 5.0 / 5.66, m.ctrl_c1 = 1.85 / 5.66;
  m.slices = false;  // a slice is one more SB_MAC16: narrow's 7 whole ones leave 1 of the 8
  m.dsp_ns = 4.0;
  m.block_regs = true;
  m.fpga_resources = true;
  return m;
}

double lg(double x) { return std::log2(std::max(1.0, x)); }

// The planner's most slices for one multiplier: past 8 a wide product (36 x
// 36 bits in the default unit) still needs a few more to reach 250 MHz, each
// a partial product's register.
constexpr int kMaxSlices = 16;

struct Seg {
  double ns = 0;
  int cut = -1;       // the Cut after it; -1: the stage's output register
  int mul = -1;       // a multiplier's partial products: its Mul (the planner slices it)
  bool table = false; // part of a table read with interpolation (scaled as one)
  int sum_of = -1;    // the sums of a multiplier's partial products in groups: its Mul (the planner groups them)
};

struct Blocks {
  const TargetModel& t;
  double L(double d) const { return std::max(0.0, d - t.t_reg); }  // logic only
  bool dsp(double a, double b) const { return t.dsp_ns > 0 && a <= 16 && b <= 16 && a + b >= 11; }
  double mul(double a, double b) const {
    return dsp(a, b) ? t.dsp_ns / t.delay_scale : L(t.mul_c0 + t.mul_c1 * lg(std::sqrt(a * b)));
  }
  double smul(double a, double b) const {
    return dsp(a, b) ? t.dsp_ns / t.delay_scale : L(t.smul_c0 + t.smul_c1 * lg(std::sqrt(a * b)));
  }
  double add(double w) const { return L(t.add_c0 + t.add_c1 * lg(w)); }
  double cmpc(double w) const { return L(t.cmpc_c0 + t.cmpc_c1 * lg(w)); }
  double rom(int a, int d) const { return L(t.rom_c0 + t.rom_ca * a + t.rom_cd * lg(d)); }
  double shr(double w) const { return L(t.shr_c0 + t.shr_c1 * lg(w)); }
  double romi(int a, int d, int s) const { return L(t.romi_c0 + t.romi_ca * a + t.romi_cd * lg(std::max(d, s))); }
  // nb partial products summed (lobefx_mul_sum): one adder, and a step per
  // term past the second: the mapped sum behaves as a chain, not a tree
  // (pipelined default on osu018: 8 terms of 72 bits 5.4 ns, 6 of 65 4.4 ns).
  // With block_regs one product's register is at the SB_MAC16's output: the
  // rounding its adder folded in is an adder of LUTs and carries after it.
  double sum(int nb, int w) const { return nb <= 1 ? (t.block_regs ? add(w) : 0) : add(w) + t.sum_step * (nb - 2); }
};

struct StageChain {
  PipeStage stage;
  std::vector<Seg> segs;
};

// The segments of every stage, with cfg.pipeline's slices (and its cuts
// where a cut un-folds a rounding from its product's adder).
std::vector<StageChain> chains(const UnitConfig& cfg, const TargetModel& t) {
  const DatapathShape S = shape(cfg);
  const PipelineConfig& p = cfg.pipeline;
  const Blocks b{t};
  const int B = cfg.input_bits, OW = cfg.mode == AngleMode::chord ? B + 1 : B;
  auto sw = [&](Mul m, int w) { return slice_width(w, p.at(m)); };
  auto taken = [&](Cut c) { return p.at(c) != Reg::none; };
  std::vector<StageChain> out;
  auto mk = [](double ns, Cut c) { return Seg{ns, static_cast<int>(c), -1, false}; };
  auto mm = [](double ns, Cut c, Mul m) { return Seg{ns, static_cast<int>(c), static_cast<int>(m), false}; };
  auto tb = [](double ns, Cut c) { return Seg{ns, static_cast<int>(c), -1, true}; };
  auto end = [](double ns) { return Seg{ns, -1, -1, false}; };
  // The partial products of m summed in its groups (lobefx_mul_group), up to
  // m's sum cut; the groups' sum (gsum) begins the next segment.
  auto grp = [&](Mul m, int w, bool table = false) {
    const int nb = p.at(m), ng = p.groups_of(m);
    // A whole product has no group sum (with block_regs its rounding adder,
    // after the SB_MAC16's register, is in gsum: counted once).
    const double ns = nb <= 1 ? 0.0 : b.sum(group_size(nb, ng), w);
    return Seg{ns, static_cast<int>(sum_cut(m)), -1, table, static_cast<int>(m)};
  };
  auto gsum = [&](Mul m, int w) { return b.sum(p.groups_of(m), w); };

  {  // q
    StageChain c{PipeStage::q, {}};
    const int PW = S.qfull_w;
    c.segs.push_back(mk(b.add(B), Cut::q_operands));  // N - H (dot: the material read)
    // The squares (dot: the products) are signed.
    c.segs.push_back(mm(b.smul(OW, sw(Mul::q_square, OW)), Cut::q_partial, Mul::q_square));
    c.segs.push_back(grp(Mul::q_square, 2 * OW));
    c.segs.push_back(mk(gsum(Mul::q_square, 2 * OW), Cut::q_products));
    c.segs.push_back(mk(b.add(PW) * (cfg.mode == AngleMode::chord ? 1 : 2), Cut::q_full));
    c.segs.push_back(end(b.cmpc(S.q_w) + (taken(Cut::q_full) ? b.add(S.q_w) : 0)));
    out.push_back(c);
  }
  {  // angle
    StageChain c{PipeStage::angle, {}};
    const int RA = cfg.r_addr_bits, RW = S.r_w, RS = S.rs, QB = S.q_bits;
    const int DW = RW + 1 + RS, PR = QB + RW, TR = PR + 1 - S.ts;
    c.segs.push_back(mk(b.rom(RA, RW), Cut::angle_tables));
    c.segs.push_back(mk(b.add(RW + 1), Cut::angle_diff));
    c.segs.push_back(Seg{b.smul(RW + 1, sw(Mul::angle_interp, RS)), static_cast<int>(Cut::angle_ipartial),
                         static_cast<int>(Mul::angle_interp), true});
    c.segs.push_back(grp(Mul::angle_interp, DW, true));
    c.segs.push_back(tb(gsum(Mul::angle_interp, DW) + b.add(RW + 2), Cut::angle_r));
    c.segs.push_back(mm(b.mul(QB, sw(Mul::angle_product, RW)), Cut::angle_partial, Mul::angle_product));
    c.segs.push_back(grp(Mul::angle_product, PR));
    c.segs.push_back(mk(gsum(Mul::angle_product, PR), Cut::angle_product));
    c.segs.push_back(end(b.cmpc(S.t_w) + (taken(Cut::angle_product) ? b.add(TR) : 0)));
    out.push_back(c);
  }
  {  // scale
    StageChain c{PipeStage::scale, {}};
    const int PW = S.s2_w + S.t_w;
    c.segs.push_back(mm(b.mul(S.s2_w, sw(Mul::scale, S.t_w)), Cut::scale_partial, Mul::scale));
    c.segs.push_back(grp(Mul::scale, PW));
    c.segs.push_back(mk(gsum(Mul::scale, PW), Cut::scale_product));
    c.segs.push_back(end(b.cmpc(S.wr_w)));
    out.push_back(c);
  }
  {  // cos (a Blinn unit: the exp stage, the same interpolation)
    StageChain c{PipeStage::cos, {}};
    const int CA = cfg.c_addr_bits, CE = S.ce_w, CS = S.cs, DW = CE + 1 + CS;
    c.segs.push_back(mk(b.rom(CA, CE), Cut::cos_tables));
    c.segs.push_back(mk(b.add(CE + 1), Cut::cos_diff));
    c.segs.push_back(Seg{b.smul(CE + 1, sw(Mul::cos_interp, CS)), static_cast<int>(Cut::cos_ipartial),
                         static_cast<int>(Mul::cos_interp), true});
    c.segs.push_back(grp(Mul::cos_interp, DW, true));
    c.segs.push_back(tb(gsum(Mul::cos_interp, DW) + b.add(CE + 2), Cut::cos_interp));
    // F_mod: the clamp to [0, 1]; Blinn: y = rnd(c, YS + e), the rounding
    // add and the shift by e (lobefx_stage_exp), then y = 0 on the zero flag.
    c.segs.push_back(end(S.exp_stage ? b.shr(S.c_w) : b.cmpc(CE + 2) + b.add(CE + 2)));
    out.push_back(c);
  }
  {  // power (one register stage of the chain; they are alike)
    StageChain c{PipeStage::power, {}};
    if (cfg.k_max >= 2) {
      c.segs.push_back(mm(b.mul(S.c_w, sw(Mul::power, S.c_w)), Cut::power_partial, Mul::power));
      c.segs.push_back(grp(Mul::power, 2 * S.c_w));
      c.segs.push_back(end(gsum(Mul::power, 2 * S.c_w) + t.power_mux));
    } else {
      c.segs.push_back(end(t.power_mux));
    }
    out.push_back(c);
  }
  if (cfg.normalise) {
    StageChain c{PipeStage::norm, {}};
    // y = rnd(p, ys), forced to 0, is formed from the power chain's last
    // register; norm.y registers it before the product.
    c.segs.push_back(mk(b.add(S.y_w), Cut::norm_y));
    c.segs.push_back(mm(b.mul(S.coef_w, sw(Mul::norm, S.y_w)), Cut::norm_partial, Mul::norm));
    c.segs.push_back(grp(Mul::norm, S.coef_w + S.y_w));
    c.segs.push_back(end(gsum(Mul::norm, S.coef_w + S.y_w) + b.cmpc(S.out_w)));
    out.push_back(c);
  }
  if (S.table_lobe) {
    // The lut unit's stage 2: the angle stage's table read and interpolation
    // (the calibrated block of a table of 2^r_addr_bits intervals: the
    // materials' tables side by side add a mux level, which the fit's
    // address term over-counts), then y's rounding and the zero flag's mux
    // (a constant compare's depth); no stages 3 to 5.
    for (auto& c : out)
      if (c.stage == PipeStage::angle) {
        c.segs.resize(5);
        c.segs.push_back(end(b.cmpc(S.y_w)));
      }
    std::erase_if(out, [](const StageChain& c) {
      return c.stage == PipeStage::scale || c.stage == PipeStage::cos || c.stage == PipeStage::power;
    });
  }
  // A table read with its interpolation is one calibrated block: at the
  // natural depth its segments add up to the block's fit. The read and the
  // difference keep their own fits (the default unit's C read and c1 - c0
  // measured 4.16 ns register to register at 250 MHz, their fits 4.06 ns);
  // the interpolation after them is scaled to make up the block.
  // Not on a target with a DSP: the read, the SB_MAC16 and the adders are apart.
  // In a Blinn unit not once a cut parts the read from the product either:
  // synthesis then sees a register of r1 - r0's full width, not the table's
  // few differences, and the product costs its own fit (the Blinn scene's L/q
  // product, 24 x 22 bits after angle.diff: 5.29 ns in STA at 200 and 250 MHz,
  // 5.13 ns unscaled, 3.73 ns scaled). An F_mod unit's plans keep the scaling
  // (their STA meets its clocks).
  for (auto& c : out) {
    if ((c.stage != PipeStage::angle && c.stage != PipeStage::cos) || t.dsp_ns > 0) continue;
    const bool ang = c.stage == PipeStage::angle;
    if (S.exp_stage && (taken(ang ? Cut::angle_tables : Cut::cos_tables) || taken(ang ? Cut::angle_diff : Cut::cos_diff)))
      continue;
    const int a = ang ? cfg.r_addr_bits : cfg.c_addr_bits, d = ang ? S.r_w : S.ce_w, s = ang ? S.rs : S.cs;
    const double read = b.rom(a, d) + b.add(d + 1), interp = b.smul(d + 1, s) + b.add(d + 2);
    const double k = interp > 0 ? std::max(0.0, b.romi(a, d, s) - read) / interp : 1;
    for (auto& g : c.segs)
      if (g.table) g.ns *= k;
  }
  // q * r after the R table's read in the same piece starts before the read
  // ends (the partial products of q's bits and r's early bits): only a part
  // of its delay adds (fitted to the stages' STA at the natural depth).
  for (auto& c : out)
    for (std::size_t i = 1; i < c.segs.size(); ++i)
      if (c.segs[i].mul == static_cast<int>(Mul::angle_product) && c.segs[i - 1].cut >= 0 &&
          !taken(static_cast<Cut>(c.segs[i - 1].cut)))
        c.segs[i].ns *= t.chain_product;
  for (auto& c : out)
    for (auto& g : c.segs) g.ns *= t.delay_scale * t.stage_delay_factor[static_cast<int>(c.stage)];
  return out;
}

const char* cut_or_out(int cut, PipeStage st) {
  static thread_local std::string s;
  if (cut >= 0) return cut_info(static_cast<Cut>(cut)).name;
  s = std::string(stage_info(st).name) + ".out";
  return s.c_str();
}

// The registers in datapath order, for the ready chain: (cut or -1 for a
// stage output, the stage, whether the planner may make it a skid buffer).
struct ChainReg {
  int cut;
  PipeStage stage;
  bool skid_ok;
  Reg kind;
};
std::vector<ChainReg> chain_regs(const UnitConfig& cfg) {
  const PipelineConfig& p = cfg.pipeline;
  const int nst = shape(cfg).power_stages;
  std::vector<ChainReg> r;
  auto cuts_of = [&](PipeStage st) {
    for (int i = 0; i < kCuts; ++i)
      if (cut_info(static_cast<Cut>(i)).stage == st && p.cut[i] != Reg::none)
        r.push_back({i, st, true, p.cut[i]});
  };
  for (PipeStage st : {PipeStage::q, PipeStage::angle, PipeStage::scale, PipeStage::cos}) {
    cuts_of(st);
    r.push_back({-1, st, true, p.at(st)});
  }
  for (int s = 0; s < nst; ++s) {
    for (Cut x : {Cut::power_partial, Cut::power_sum})
      if (cfg.k_max >= 2 && p.at(x) != Reg::none) r.push_back({static_cast<int>(x), PipeStage::power, true, p.at(x)});
    r.push_back({-1, PipeStage::power, s == nst - 1, s == nst - 1 ? p.at(PipeStage::power) : Reg::reg});
  }
  if (cfg.normalise) {
    cuts_of(PipeStage::norm);
    r.push_back({-1, PipeStage::norm, true, p.at(PipeStage::norm)});
  }
  if (cfg.table_lobe())  // no scale or cos stage: their registers are not there
    std::erase_if(r, [](const ChainReg& x) { return x.stage == PipeStage::scale || x.stage == PipeStage::cos; });
  return r;
}

// The longest ready chain: for each register, the registers from it to the
// next skid buffer (its in_ready is a flip-flop) or to the output.
int longest_chain(const std::vector<ChainReg>& r, int* at = nullptr) {
  int best = 0, next = static_cast<int>(r.size());
  for (int i = static_cast<int>(r.size()) - 1; i >= 0; --i) {
    if (next - i > best) {
      best = next - i;
      if (at) *at = i;
    }
    if (r[i].kind == Reg::skid) next = i;
  }
  return best;
}

// The unit's area: its stages' (area_model.hpp), by kind.
double area_of(const UnitConfig& cfg, std::size_t materials, const TargetModel& t, TimingEstimate& e) {
  double total = 0;
  auto k = [](const StageArea& s, AreaKind x) { return s.area[static_cast<int>(x)]; };
  for (const StageArea& s : stage_areas(cfg, materials, t)) {
    for (auto& st : e.stages)
      if (st.name == stage_info(s.stage).name) st.area = s, st.area_um2 = s.total;
    e.multiplier_area_um2 += k(s, AreaKind::mul) + k(s, AreaKind::cmul) + k(s, AreaKind::smul) + k(s, AreaKind::square) +
                            k(s, AreaKind::interp);
    e.table_area_um2 += k(s, AreaKind::table);
    e.adder_area_um2 += k(s, AreaKind::adder) + k(s, AreaKind::compare);
    e.register_area_um2 += k(s, AreaKind::reg);
    total += s.total;
  }
  e.latency_cycles = unit_cost(cfg, materials).latency_cycles;
  return total;
}

}  // namespace

const std::vector<TargetModel>& target_models() {
  static const std::vector<TargetModel> m = {
      osu018(),
      scaled("asic-osu035", "OSU 0.35 um cells", 11.41 / 7.251, 800312.0 / 200070.0),
      scaled("asic-osu050", "OSU 0.5 um cells", 13.53 / 7.251, 1797003.0 / 200070.0),
      ice40(),
  };
  return m;
}

const TargetModel& target_model(const std::string& target) {
  std::string names;
  for (const auto& m : target_models()) {
    if (m.target == target) return m;
    names += (names.empty() ? "" : ", ") + m.target;
  }
  throw std::invalid_argument("no delay model for target '" + target + "' (models: " + names + ")");
}

TimingEstimate estimate_timing(const UnitConfig& cfg, std::size_t materials, const TargetModel& t) {
  TimingEstimate e;
  e.target = t.target;
  const double reg = (t.t_reg + t.t_enable) * t.delay_scale;
  for (const auto& ch : chains(cfg, t)) {
    StageTiming st;
    st.name = stage_info(ch.stage).name;
    std::string from = "in";
    double acc = 0;
    for (const auto& g : ch.segs) {
      acc += g.ns;
      if (g.cut < 0 || cfg.pipeline.cut[g.cut] != Reg::none) {
        const std::string to = cut_or_out(g.cut, ch.stage);
        // A skid buffer's data passes one more mux (its skid register or the input).
        const Reg kind = g.cut >= 0 ? cfg.pipeline.cut[g.cut] : cfg.pipeline.at(ch.stage);
        const double r = reg + (kind == Reg::skid ? t.t_enable * t.delay_scale : 0);
        st.pieces.push_back({from, to, acc + r});
        st.delay_ns = std::max(st.delay_ns, acc + r);
        from = to;
        acc = 0;
      }
    }
    e.stages.push_back(st);
  }
  const auto regs = chain_regs(cfg);
  e.longest_ready_chain = longest_chain(regs);
  e.control_ns = (t.ctrl_c0 + t.ctrl_c1 * e.longest_ready_chain) * t.delay_scale;
  e.critical = "ready chain";
  e.critical_ns = e.control_ns;
  for (const auto& s : e.stages)
    if (s.delay_ns > e.critical_ns) e.critical_ns = s.delay_ns, e.critical = s.name;
  e.fmax_mhz = 1e3 / e.critical_ns;
  e.area_um2 = area_of(cfg, materials, t, e);
  if (t.fpga_resources) e.ice40 = ice40_resources(cfg, materials);
  return e;
}

namespace {

// The cuts for one clock, cut as far as they go where it is out of reach.
PipelinePlan cut_to(const UnitConfig& base, std::size_t materials, const TargetModel& t, double clock_mhz) {
  PipelinePlan plan;
  plan.clock_mhz = clock_mhz;
  const double period = 1e3 / clock_mhz * (1 - t.plan_margin);
  const double reg = (t.t_reg + t.t_enable) * t.delay_scale;
  UnitConfig cfg = base;
  cfg.pipeline = PipelineConfig{};
  std::vector<int> block;  // cuts block_regs takes: plain registers (a skid buffer's mux would not pack)
  if (t.block_regs) {
    block = {static_cast<int>(Cut::angle_tables), static_cast<int>(Cut::cos_tables)};
    if (base.table_lobe()) block.pop_back();  // lut: no cos stage
    for (const auto& c : chains(cfg, t))
      for (const auto& g : c.segs)
        if (g.mul >= 0 && g.cut >= 0) block.push_back(g.cut);
    for (int c : block) cfg.pipeline.cut[c] = Reg::reg;
  }
  // Data: cut the worst piece until every piece fits, one register (or one
  // more slice of a multiplier) at a time.
  std::vector<std::pair<PipeStage, std::size_t>> stuck;  // block_regs: segments no cut or slice shortens
  for (int iter = 0; iter < 200; ++iter) {
    const auto ch = chains(cfg, t);
    double worst = 0;
    const StageChain* ws = nullptr;
    std::size_t w0 = 0, w1 = 0;  // the worst piece: segments [w0, w1]
    for (const auto& c : ch) {
      std::size_t s0 = 0;
      double acc = 0;
      for (std::size_t i = 0; i < c.segs.size(); ++i) {
        acc += c.segs[i].ns;
        const int cut = c.segs[i].cut;
        if (cut < 0 || cfg.pipeline.cut[cut] != Reg::none) {
          const bool skip = std::find(stuck.begin(), stuck.end(), std::pair{c.stage, i}) != stuck.end();
          if (acc + reg > worst && !skip) worst = acc + reg, ws = &c, w0 = s0, w1 = i;
          s0 = i + 1;
          acc = 0;
        }
      }
    }
    if (worst <= period || !ws) break;
    const auto& g = ws->segs;
    if (w1 > w0) {
      // The cut inside the piece that leaves the smaller of the two halves' maxima.
      double total = 0;
      for (std::size_t i = w0; i <= w1; ++i) total += g[i].ns;
      double left = 0, best = 1e300;
      std::size_t at = w0;
      for (std::size_t i = w0; i < w1; ++i) {
        left += g[i].ns;
        const double m = std::max(left, total - left);
        if (m < best) best = m, at = i;
      }
      cfg.pipeline.cut[g[at].cut] = Reg::reg;
      continue;
    }
    // One segment alone misses: slice its multiplier if it is one, or sum
    // its partial products in more groups if it is their sum.
    const Seg& s = g[w0];
    // The worst of segments w0 .. w0 + last with the multiplier's slices and
    // groups set by `set`, the cut after w0 taken.
    auto worse = [&](auto set, std::size_t last) {
      UnitConfig c2 = cfg;
      set(c2.pipeline);
      if (g[w0].cut >= 0) c2.pipeline.cut[g[w0].cut] = Reg::reg;
      double x = 0;
      for (const auto& sc : chains(c2, t))
        if (sc.stage == ws->stage)
          for (std::size_t i = w0; i < sc.segs.size() && i <= w0 + last; ++i) x = std::max(x, sc.segs[i].ns);
      return x;
    };
    if (s.mul >= 0 && t.slices) {
      const Mul m = static_cast<Mul>(s.mul);
      const int w = cfg.sliced_width(m);
      int n = cfg.pipeline.at(m) + 1;
      while (n <= w && !valid_slices(w, n)) ++n;
      // k slices in the groups that make the worst of the partial products,
      // their groups' sums and the groups' sum (the three segments from w0)
      // shortest, fewest groups first.
      auto best_groups = [&](int k) {
        int best = 1;
        double x = 1e300;
        for (int ng = 1; ng <= k; ++ng) {
          if (!valid_groups(k, ng)) continue;
          const double y = worse([&](PipelineConfig& pc) { pc.at(m) = k, pc.groups_of(m) = ng; }, 2);
          if (y < x - 1e-9) x = y, best = ng;
        }
        return std::pair<int, double>{best, x};
      };
      // More slices make each product narrower and their sum longer: take
      // them only while the worst of the three gets shorter.
      const auto now = best_groups(cfg.pipeline.at(m));
      const auto next = n <= w && n <= kMaxSlices ? best_groups(n) : now;
      if (n <= w && n <= kMaxSlices && next.second < now.second - 1e-9) {
        cfg.pipeline.at(m) = n;
        cfg.pipeline.groups_of(m) = next.first;
        if (g[w0].cut >= 0) cfg.pipeline.cut[g[w0].cut] = Reg::reg;  // the sum after the slices
        // A register level in the sum when it is summed in groups.
        if (next.first > 1) cfg.pipeline.at(sum_cut(m)) = Reg::reg;
        continue;
      }
    }
    if (s.sum_of >= 0) {
      // More groups make each group's sum shorter and the groups' sum after
      // the cut longer: take them only while the worse of the two gets shorter.
      const Mul m = static_cast<Mul>(s.sum_of);
      const int nb = cfg.pipeline.at(m);
      int n = cfg.pipeline.groups_of(m) + 1;
      while (n <= nb && !valid_groups(nb, n)) ++n;
      auto groups = [&](int k) { return [m, k](PipelineConfig& pc) { pc.groups_of(m) = k; }; };
      if (n <= nb && worse(groups(n), 1) < worse(groups(cfg.pipeline.groups_of(m)), 1) - 1e-9) {
        cfg.pipeline.groups_of(m) = n;
        cfg.pipeline.cut[g[w0].cut] = Reg::reg;  // the register level in the sum
        continue;
      }
    }
    // Cut as far as it goes: the check against the clock below names the miss.
    // On the iCE40 (whole multipliers) the other pieces are still cut.
    if (!t.block_regs) break;
    stuck.push_back({ws->stage, w0});
  }
  // Control: skid buffers where the ready chain is too long, and never
  // longer than the chains the ready chain's fit holds for (past them it
  // grows faster than the line).
  constexpr int kFittedChain = 16;
  const int max_chain = std::clamp(
      static_cast<int>(std::floor((period / t.delay_scale - t.ctrl_c0) / t.ctrl_c1)), 1, kFittedChain);
  for (int iter = 0; iter < 200; ++iter) {
    auto regs = chain_regs(cfg);
    int at = 0;
    if (longest_chain(regs, &at) <= max_chain) break;
    // The skid-able register furthest from `at` within the allowed length,
    // a stage's output first: it holds the value and its side band, where a
    // cut inside a stage may hold partial products (a skid buffer doubles
    // the register and puts a mux in front of it).
    // On the iCE40 a cut inside a stage first: a skid buffer at a stage's
    // output (before a table read or a product) keeps synth_ice40 from
    // packing the register, its mux one more LUT on the next stage's first
    // path (narrow at 50 MHz with skid buffers at stages 3 and 4's outputs:
    // 47.6 MHz in nextpnr; on cuts inside stages 2, 3 and 4: 54.6;
    // ice40_chain_cal.csv).
    int pick = -1;
    for (int pass = 0; pass < 2 && pick < 0; ++pass) {
      const bool preferred_only = pass == 0;
      for (int j = std::min<int>(at + max_chain, static_cast<int>(regs.size()) - 1); j > at; --j) {
        const bool output = regs[j].cut < 0;
        if (preferred_only && output == t.block_regs) continue;
        if (regs[j].skid_ok && regs[j].kind != Reg::skid &&
            std::find(block.begin(), block.end(), regs[j].cut) == block.end()) {
          pick = j;
          break;
        }
      }
    }
    if (pick < 0) break;  // every register that can be one is a skid buffer: the check below names it
    const ChainReg& r = regs[pick];
    if (r.cut >= 0)
      cfg.pipeline.cut[r.cut] = Reg::skid;
    else
      cfg.pipeline.at(r.stage) = Reg::skid;
  }
  cfg.validate_pipeline();
  plan.pipeline = cfg.pipeline;
  plan.estimate = estimate_timing(cfg, materials, t);
  plan.met = plan.estimate.critical_ns <= 1e3 / clock_mhz + 1e-9;
  return plan;
}

}  // namespace

PipelinePlan plan_pipeline(const UnitConfig& base, std::size_t materials, const TargetModel& t, double clock_mhz) {
  if (!(clock_mhz > 0) || !std::isfinite(clock_mhz))
    throw std::invalid_argument("clock_mhz must be a positive number of MHz");
  PipelinePlan plan = cut_to(base, materials, t, clock_mhz);
  if (plan.met) {
    plan.reachable_mhz = clock_mhz;
    return plan;
  }
  // Out of reach: cut as far as they go, the registers (skid buffers above
  // all) cost more than they save, so the deepest pipeline is not the
  // fastest. The unit is pipelined to the highest clock the cuts meet
  // instead, and the miss names it: a bisection between a clock met and the
  // one asked for, over clocks 0.1 % apart (1.001^i MHz), so that every
  // clock past the reach finds the same one.
  const double step = std::log(1.001);
  auto clock_at = [&](int i) { return std::exp(i * step); };
  int lo = static_cast<int>(std::floor(std::log(plan.estimate.fmax_mhz) / step));
  int hi = static_cast<int>(std::ceil(std::log(clock_mhz) / step));
  PipelinePlan best = cut_to(base, materials, t, clock_at(lo));
  while (!best.met && lo > 0) best = cut_to(base, materials, t, clock_at(lo = std::max(0, lo - 700)));  // halving
  while (hi - lo > 1) {
    const int mid = (lo + hi) / 2;
    PipelinePlan p = cut_to(base, materials, t, clock_at(mid));
    if (p.met)
      lo = mid, best = std::move(p);
    else
      hi = mid;
  }
  if (best.met && best.estimate.fmax_mhz > plan.estimate.fmax_mhz) plan.pipeline = best.pipeline, plan.estimate = best.estimate;
  plan.reachable_mhz = plan.estimate.fmax_mhz;
  char b[320];
  std::snprintf(b, sizeof b,
                "%s needs %.2f ns (cut as far as the pipeline goes), over the %.2f ns period by %.2f ns; "
                "the highest clock the model reaches is %.1f MHz (the unit is pipelined to it)",
                plan.estimate.critical.c_str(), plan.estimate.critical_ns, 1e3 / clock_mhz,
                plan.estimate.critical_ns - 1e3 / clock_mhz, plan.reachable_mhz);
  plan.miss = b;
  return plan;
}

}  // namespace lobefx
