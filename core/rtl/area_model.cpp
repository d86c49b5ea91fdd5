#include "area_model.hpp"

#include <algorithm>
#include <cmath>

#include "cost_model.hpp"
#include "datapath_shape.hpp"
#include "tables.hpp"
#include "timing_model.hpp"

namespace lobefx {

const char* name(AreaKind k) {
  static const char* const n[kAreaKinds] = {"mul", "cmul", "smul", "interp", "table", "adder", "compare", "reg", "square"};
  return n[static_cast<int>(k)];
}

namespace {

PipeStage stage_of(Mul m) {
  switch (m) {
    case Mul::q_square:
    case Mul::q_per_pixel: return PipeStage::q;
    case Mul::angle_interp:
    case Mul::angle_product: return PipeStage::angle;
    case Mul::scale: return PipeStage::scale;
    case Mul::cos_interp: return PipeStage::cos;
    case Mul::power: return PipeStage::power;
    case Mul::norm: return PipeStage::norm;
  }
  return PipeStage::q;
}

AreaKind kind_of(Mul m) {
  switch (m) {
    case Mul::q_square: return AreaKind::smul;
    case Mul::angle_interp:
    case Mul::cos_interp: return AreaKind::interp;
    case Mul::angle_product:
    case Mul::power: return AreaKind::mul;
    case Mul::q_per_pixel:
    case Mul::scale:
    case Mul::norm: return AreaKind::cmul;
  }
  return AreaKind::mul;
}

}  // namespace

std::vector<StageArea> stage_areas(const UnitConfig& cfg, std::size_t materials, const TargetModel& t) {
  const UnitCost c = unit_cost(cfg, materials);
  const DatapathShape S = shape(cfg);
  std::vector<StageArea> out;
  for (int i = 0; i < kPipeStages; ++i) {
    const auto st = static_cast<PipeStage>(i);
    if (st == PipeStage::norm && !cfg.normalise) continue;
    out.push_back(StageArea{});
    out.back().stage = st;
  }
  auto at = [&](PipeStage st) -> StageArea& {
    for (auto& s : out)
      if (s.stage == st) return s;
    return out.back();  // norm without normalise: not reached (nothing is put there)
  };
  auto put = [&](PipeStage st, AreaKind k, double um2) { at(st).block[static_cast<int>(k)] += um2; };

  // Multipliers: one entry per slice when the pipeline cuts one; their sum
  // adds no area the flow can see (pipelined default on osu018: the
  // combinational area 2.36 mm2 against 2.43 unpipelined).
  // A table read with its interpolation is one calibrated block (romi: its
  // multiplier by (r1 - r0) shrinks with the table, whose differences take
  // few values): the R and C tables' interpolations are priced as that block
  // less its two reads.
  const Table r = make_r_table(cfg), ct = make_c_table(cfg);
  auto rom = [&](int a, long long stored, std::size_t entries) {
    const double d = entries ? static_cast<double>(stored) / static_cast<double>(entries) : 0;
    return d <= 0 ? 0.0 : 2 * t.rom_a0 * std::pow(std::ldexp(1.0, a), t.rom_ae) * std::pow(d, t.rom_ad);
  };
  // lut: the block fits of a table of 2^r_addr_bits intervals (its entries
  // over all materials count through the stored bits per entry).
  const int ra = cfg.r_addr_bits;
  const double rom_r = rom(ra, c.r_table_stored_bits, r.entries.size());
  const double rom_c = rom(cfg.c_addr_bits, c.c_table_stored_bits, ct.entries.size());
  auto romi = [&](int a, int d, int s) {
    return t.romi_a0 * std::pow(std::ldexp(1.0, a), t.romi_aa) * std::pow(d, t.romi_ad) * std::pow(s, t.romi_as);
  };
  put(PipeStage::angle, AreaKind::interp, std::max(0.0, romi(ra, S.r_w, S.rs) - rom_r));
  put(PipeStage::cos, AreaKind::interp, std::max(0.0, romi(cfg.c_addr_bits, S.ce_w, S.cs) - rom_c));
  for (const auto& m : c.multipliers) {
    if (kind_of(m.mul) == AreaKind::interp) continue;  // in the romi block above
    // A material constant operand reaches the stage through a port: the
    // per-stage mapping cannot see which of its columns are 0 (nor the top
    // bits of theta2 that are), so it multiplies the whole width.
    const bool port = kind_of(m.mul) == AreaKind::cmul && m.mul != Mul::q_per_pixel;
    const double a = port ? m.a_bits : m.synth_a_bits, b = port ? m.b_bits : m.synth_b_bits;
    const double x = m.signed_mul ? t.smul_a2 * a * b + t.smul_a1 * (a + b) : t.mul_a2 * a * b + t.mul_a1 * (a + b);
    const AreaKind k = m.mul == Mul::q_square && cfg.mode == AngleMode::chord ? AreaKind::square : kind_of(m.mul);
    put(stage_of(m.mul), k, std::max(x, 0.0));
  }
  // Tables: two reads (T[i], T[i + 1]) of the stored (varying) columns.
  put(PipeStage::angle, AreaKind::table, rom_r);
  put(PipeStage::cos, AreaKind::table, rom_c);
  // The material table: a few words, muxes.
  put(PipeStage::q, AreaKind::table, t.cmpc_a1 * static_cast<double>(c.material_stored_bits));
  // Adders and comparisons with a constant on the datapath, by width.
  const int B = cfg.input_bits;
  auto add = [&](PipeStage st, AreaKind k, double bits) { put(st, k, t.add_a1 * bits); };
  auto cmp = [&](PipeStage st, double bits) { put(st, AreaKind::compare, t.cmpc_a1 * bits); };
  add(PipeStage::q, AreaKind::adder, (cfg.mode == AngleMode::chord ? 3 * (B + 1) : 0) + 2 * S.qfull_w + S.q_w);
  cmp(PipeStage::q, S.q_w + S.qfull_w);
  add(PipeStage::angle, AreaKind::adder, S.t_w);
  cmp(PipeStage::angle, S.t_w);
  add(PipeStage::scale, AreaKind::adder, S.w_w);
  cmp(PipeStage::scale, S.wr_w);
  add(PipeStage::cos, AreaKind::adder, S.ce_w + 2);
  cmp(PipeStage::cos, S.ce_w + 2);
  add(PipeStage::power, AreaKind::adder, (cfg.k_max - 1) * S.c_w);
  cmp(PipeStage::power, (cfg.k_max - 1) * S.c_w);  // the power stages' select
  // y = rnd(p, ys) is formed in the normalise stage (the output without it).
  add(cfg.normalise ? PipeStage::norm : PipeStage::power, AreaKind::adder, S.y_w);
  if (cfg.normalise) {
    add(PipeStage::norm, AreaKind::adder, S.out_w);
    cmp(PipeStage::norm, S.out_w);
  }
  // Registers: each group sits in its stage's module. Past stage 1 the
  // fields that travel with the value come in through the stage's ports:
  // the per-stage mapping keeps every declared bit of them (it cannot see
  // that a material's column is constant), all but the last power stage's
  // c and k, which nothing reads. Stage 1 reads the material table itself:
  // its constant columns go.
  for (const auto& g : c.registers) {
    if (g.stage == PipeStage::norm && !cfg.normalise) continue;
    long long kept = g.flops();
    if (g.stage != PipeStage::q) {
      kept = g.flops_declared();
      if (g.where == "power.out") kept -= static_cast<long long>(S.c_w + cfg.k_bits()) * (g.kind == Reg::skid ? 2 : 1);
    }
    at(g.stage).register_bits += kept;
    at(g.stage).register_bits_declared += g.flops_declared();
    put(g.stage, AreaKind::reg, t.flop_area * static_cast<double>(kept));
  }
  if (S.table_lobe) {
    // The lut unit: stage 2 is the table read, its interpolation and y's
    // rounding (an adder of y's width); no stages 3 to 5.
    std::erase_if(out, [](const StageArea& a) {
      return a.stage == PipeStage::scale || a.stage == PipeStage::cos || a.stage == PipeStage::power;
    });
    StageArea& a = at(PipeStage::angle);
    a.block[static_cast<int>(AreaKind::adder)] = t.add_a1 * S.y_w;
    a.block[static_cast<int>(AreaKind::compare)] = 0;
  }
  for (auto& s : out) {
    s.total = 0;
    for (int k = 0; k < kAreaKinds; ++k) {
      s.area[k] = s.block[k] * t.area_factor[k] * t.area_scale;
      s.total += s.area[k];
    }
  }
  return out;
}

namespace {

// SB_MAC16 of an a x b product with y bits, as mul2dsp.v cuts it: the wider
// operand first, cut in 16-bit pieces from the bottom (the top piece the
// rest); a piece with an operand under 2 bits or under 11 product bits
// stays in logic.
long long mac16_of(int a, int b, int y, Ice40Logic& l) {
  if (a < 2 || b < 2 || y < 11) {
    l.soft_bits += static_cast<double>(a) * b;
    return 0;
  }
  if (a < b) std::swap(a, b);
  if (a <= 16) return 1;
  const int n = (a - 1) / 16, last = a - 16 * n;
  l.sum_bits += static_cast<double>(n) * y;
  return n * mac16_of(16, b, std::min(y, b + 16), l) + mac16_of(last, b, b + last, l);
}

// A target whose fits count bits: adders and comparisons a bit each, no
// multipliers (they are counted apart), no registers, and tables as LUT4
// reads of their stored bits.
TargetModel bit_counts() {
  TargetModel t{};
  t.add_a1 = 1, t.cmpc_a1 = 1;
  t.rom_a0 = 1.0 / 16, t.rom_ae = 1, t.rom_ad = 1;  // 2^A entries x D bits a read, 16 bits a LUT4
  t.romi_a0 = 0;
  t.flop_area = 0;
  t.area_scale = 1;
  return t;
}

// LUT4 per counted unit: an adder's or comparison's bit and a partial
// product bit in logic one each; the pieces' sums and the tables' reads
// fitted (least squares) to synth_ice40 -dsp of the units in
// sim/synth/calibration/ice40_units.csv (within 16 % of each).
constexpr double kLutPerAdderBit = 1.0, kLutPerSoftBit = 1.0, kLutPerSumBit = 0.33, kLutPerTableLut = 1.0;

}  // namespace

double Ice40Logic::lut4() const {
  return kLutPerAdderBit * adder_bits + kLutPerSoftBit * soft_bits + kLutPerSumBit * sum_bits +
         kLutPerTableLut * table_luts;
}

long long ice40_mac16(int a, int b, Ice40Logic& logic) { return mac16_of(a, b, a + b, logic); }

Ice40Resources ice40_resources(const UnitConfig& cfg, std::size_t materials) {
  Ice40Resources r;
  Ice40Logic l;
  for (const auto& m : unit_cost(cfg, materials).multipliers) r.mac16 += ice40_mac16(m.synth_a_bits, m.synth_b_bits, l);
  for (const StageArea& s : stage_areas(cfg, materials, bit_counts())) {
    l.adder_bits += s.block[static_cast<int>(AreaKind::adder)] + s.block[static_cast<int>(AreaKind::compare)];
    l.table_luts += s.block[static_cast<int>(AreaKind::table)];
    r.dff += s.register_bits;
  }
  r.lut4 = l.lut4();
  return r;
}

double up5k_share(const Ice40Resources& r) {
  return std::max(r.lut4 / kUp5kLuts, static_cast<double>(r.mac16) / kUp5kDsps);
}

}  // namespace lobefx
