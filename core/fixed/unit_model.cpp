#include "unit_model.hpp"

#include <algorithm>
#include <cstring>
#include <limits>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <utility>

#include "domain.hpp"
#include "unit_stages.hpp"

namespace lobefx {

using fx::i128;

namespace {

std::int64_t max_step_of(const std::vector<std::int64_t>& e) {
  std::int64_t m = 0;
  for (std::size_t i = 1; i < e.size(); ++i) m = std::max(m, std::abs(e[i] - e[i - 1]));
  return m;
}
std::int64_t max_step(const Table& t) { return max_step_of(t.entries); }

}  // namespace

void UnitModel::push_material(MaterialConsts m) {
  if (cfg_.table_lobe()) {
    // The material's table goes after the others'; its word carries the base.
    const std::int64_t base = static_cast<std::int64_t>(r_.entries.size());
    const std::vector<std::int64_t> e = make_lut_entries(cfg_, m.n);
    if (base + static_cast<std::int64_t>(e.size()) - 1 > cfg_.s2_fmt().max_raw())
      throw DomainError("materials", static_cast<double>(mats_.size() + 1),
                        "a lut table base m (2^r_addr_bits + 1) that fits s2's field " + cfg_.s2_fmt().str());
    if (max_step_of(e) >= (std::int64_t{1} << (62 - shape_.rs)))
      throw DomainError("r_addr_bits", cfg_.r_addr_bits, "a lut table whose steps times 2^rs fit 62 bits");
    m.s2 = base;
    r_.entries.insert(r_.entries.end(), e.begin(), e.end());
    // The AVX2 path owns a copy of the tables: made anew with this one.
    avx2_ = detail::Avx2Batch::make(shape_, cfg_, r_, c_);
    if (avx2_)
      for (const MaterialConsts& old : mats_) avx2_->add_material(old);
  }
  mats_.push_back(std::move(m));
  if (avx2_) avx2_->add_material(mats_.back());
}

UnitModel::UnitModel(UnitConfig cfg) : cfg_(std::move(cfg)) {
  cfg_.validate();
  if (cfg_.table_lobe()) {
    // The tables arrive with the materials (push_material).
    UnitConfig none = cfg_;
    none.materials.clear();
    r_ = make_r_table(none);
  } else {
    r_ = make_r_table(cfg_);
  }
  c_ = make_c_table(cfg_);
  shape_ = lobefx::shape(cfg_);
  // The interpolation products are formed in 64 bits: check they fit.
  if (max_step(r_) >= (std::int64_t{1} << (62 - shape_.rs)))
    throw DomainError("r_addr_bits", cfg_.r_addr_bits, "an R table whose steps times 2^rs fit 62 bits");
  if (max_step(c_) >= (std::int64_t{1} << (62 - shape_.cs)))
    throw DomainError("c_addr_bits", cfg_.c_addr_bits, "a C table whose steps times 2^cs fit 62 bits");
  if (!cfg_.table_lobe()) avx2_ = detail::Avx2Batch::make(shape_, cfg_, r_, c_);
  for (const auto& m : cfg_.materials) push_material(quantize_material(cfg_, m));
}

std::uint32_t UnitModel::add_material(double n, int k, bool normalise) {
  if (mats_.size() >= 65535) throw DomainError("materials", mats_.size(), "at most 65535");
  push_material(quantize_material(cfg_, n, k, normalise));
  return static_cast<std::uint32_t>(mats_.size() - 1);
}

std::int64_t UnitModel::quantize_component(double v) const {
  if (!std::isfinite(v)) throw DomainError("component", v, "a finite real");
  return fx::from_double(v, cfg_.input_fmt(), fx::Rounding::half_up, fx::Overflow::saturate);
}

InputCodes UnitModel::quantize(const Vec3& N, const Vec3& H) const {
  return {quantize_component(N.x), quantize_component(N.y), quantize_component(N.z),
          quantize_component(H.x), quantize_component(H.y), quantize_component(H.z)};
}

Vec3 UnitModel::component_values(const InputCodes& c, bool h) const {
  const int o = h ? 3 : 0, f = cfg_.input_bits - 1;
  return {fx::to_double(c[o], f), fx::to_double(c[o + 1], f), fx::to_double(c[o + 2], f)};
}

void UnitModel::check_codes(const InputCodes& in) const {
  const fx::Format f = cfg_.input_fmt();
  static const char* names[6] = {"nx code", "ny code", "nz code", "hx code", "hy code", "hz code"};
  for (int i = 0; i < 6; ++i)
    if (in[i] < f.min_raw() || in[i] > f.max_raw())
      throw DomainError(names[i], static_cast<double>(in[i]),
                        "a code of " + f.str() + ": " + std::to_string(f.min_raw()) + ".." +
                            std::to_string(f.max_raw()));
}

double UnitModel::q_exact(const InputCodes& in) const {
  const int f2 = 2 * (cfg_.input_bits - 1);
  i128 q;
  if (cfg_.mode == AngleMode::chord) {
    q = 0;
    for (int i = 0; i < 3; ++i) {
      const i128 d = in[i] - in[i + 3];
      q += d * d;
    }
  } else {
    i128 p = 0;
    for (int i = 0; i < 3; ++i) p += i128{in[i]} * in[i + 3];
    q = (i128{1} << (f2 + 1)) - 2 * p;
  }
  return std::ldexp(static_cast<double>(q), -f2);  // exact: |q| < 2^(2B+3) <= 2^53 for B <= 25
}

double UnitModel::implied_angle(const InputCodes& in) const {
  double q = q_exact(in);
  if (q < 0) q = 0;
  if (q > 4) q = 4;
  return 2 * std::asin(std::sqrt(q) / 2);
}

using namespace detail;

template <bool kTrace>
UnitOutput UnitModel::run(const std::int64_t* in, const MaterialConsts& m, StageTrace* t) const {
  const DatapathShape& K = shape_;
  const std::int64_t q_full = stage1(K, in[0], in[1], in[2], in[3], in[4], in[5]);
  const bool t_le0 = q_full >= K.two;
  if constexpr (kTrace) {
    if (K.chord) {
      for (int i = 0; i < 3; ++i) t->d[i] = in[i] - in[i + 3];
    } else {
      for (int i = 0; i < 3; ++i) t->d[i] = in[i] * in[i + 3];
    }
    t->q_full = q_full;
  }
  return run_from_q<kTrace>(stage_q(K, q_full), t_le0, m, t);
}

template <bool kTrace>
UnitOutput UnitModel::run_from_q(std::int64_t q, bool t_le0, const MaterialConsts& m, StageTrace* t) const {
  const DatapathShape& K = shape_;
  const std::int64_t* R = r_.entries.data();
  const std::int64_t* C = c_.entries.data();
  const bool q_hi = clamp_q_range(K, q);  // output 0
  if (K.table_lobe) {
    const std::int64_t i = q >> K.rs;
    const std::int64_t y_full = stage_lut(K, R, m.s2, q);
    const std::int64_t y_pre = stage_lut_y(K, y_full);
    const std::int64_t y = (t_le0 || q_hi) ? 0 : y_pre;
    const std::int64_t out = K.normalise ? stage_out(K, m.coef, y) : 0;
    if constexpr (kTrace) {
      t->k = m.k;
      t->k_max = cfg_.k_max;
      t->t_le0 = t_le0, t->q_hi = q_hi, t->q = q;
      t->i_r = i, t->f_r = q & K.r_mask, t->r0 = R[m.s2 + i], t->r1 = R[m.s2 + i + 1], t->r = y_full;
      t->s2 = m.s2, t->lut = true;
      t->y_pre = y_pre, t->y = y, t->coef = m.coef, t->out = out;
    }
    return {y, out};
  }
  const std::int64_t r = stage_r(K, R, q);
  const std::int64_t theta2 = stage_theta2(K, q, r);
  const std::int64_t w_r = stage_w(K, m.s2, theta2);
  const bool cut = w_r >= K.w_cut;
  const std::int64_t w = cut ? 0 : w_r;
  std::int64_t c_i, c, y_pre;
  if (K.exp_stage) {
    c_i = c = stage_exp_c(K, C, w);
    y_pre = stage_exp_y(K, c, w);
  } else {
    c_i = stage_c_interp(K, C, w);
    c = clamp_c(K, c_i);
    std::int64_t p = c;
    if constexpr (kTrace) t->p[0] = p;
    for (int j = 2; j <= K.k_max; ++j) {
      if (j <= m.k) p = power_step(K, p, c);
      if constexpr (kTrace) t->p[j - 1] = p;
    }
    y_pre = stage_y(K, p);
  }
  const std::int64_t y = (t_le0 || q_hi || cut) ? 0 : y_pre;
  const std::int64_t out = K.normalise ? stage_out(K, m.coef, y) : 0;

  if constexpr (kTrace) {
    t->k = m.k;
    t->k_max = cfg_.k_max;
    t->t_le0 = t_le0;
    t->q_hi = q_hi;
    t->q = q;
    t->i_r = q >> K.rs, t->f_r = q & K.r_mask;
    t->r0 = R[t->i_r], t->r1 = R[t->i_r + 1], t->r = r, t->theta2 = theta2;
    t->s2 = m.s2, t->w_r = w_r, t->cut = cut, t->w = w;
    t->blinn = K.exp_stage;
    const std::int64_t f = K.exp_stage ? (w & K.f_mask) : w;
    t->e = K.exp_stage ? w >> K.wf : 0;
    t->i_c = f >> K.cs, t->f_c = f & K.c_mask;
    t->c0 = C[t->i_c], t->c1 = C[t->i_c + 1], t->c_i = c_i, t->c = c;
    t->y_pre = y_pre, t->y = y, t->coef = m.coef, t->out = out;
  }
  return {y, out};
}

std::int64_t UnitModel::r_interp(std::int64_t q) const {
  if (q < 0 || q > shape_.q_lim)
    throw DomainError("q code", static_cast<double>(q), "0.." + std::to_string(shape_.q_lim) + " (the R table's range)");
  if (shape_.table_lobe && mats_.empty()) throw DomainError("materials", 0, "at least one for a lut unit's table");
  return stage_r(shape_, r_.entries.data(), q);
}

std::int64_t UnitModel::c_interp(std::int64_t w) const {
  if (shape_.table_lobe) {
    std::string with_table;  // the kinds whose unit has a stage 4 table
    for (const Lobe l : all_kinds())
      if (!datapath_of(l).table_lobe) with_table += std::string(with_table.empty() ? "" : " or ") + name(l);
    throw DomainError("lobe", std::string_view(name(cfg_.lobe)), with_table + " (a unit with a stage 4 table)");
  }
  if (w < 0 || w >= shape_.w_cut) throw DomainError("w code", static_cast<double>(w), "0 <= w < w_cut");
  if (shape_.exp_stage) return stage_exp_c(shape_, c_.entries.data(), w);
  return clamp_c(shape_, stage_c_interp(shape_, c_.entries.data(), w));
}

std::uint32_t UnitModel::add_material(const MaterialSpec& m) {
  if (mats_.size() >= 65535) throw DomainError("materials", mats_.size(), "at most 65535");
  push_material(quantize_material(cfg_, m));
  return static_cast<std::uint32_t>(mats_.size() - 1);
}

std::int64_t UnitModel::quantize_n(double n) const {
  if (!std::isfinite(n)) throw DomainError("n", n, "a finite n");
  return fx::from_double(n, cfg_.n_fmt(), fx::Rounding::half_up, fx::Overflow::saturate);
}

MaterialConsts UnitModel::pixel_consts(const MaterialConsts& m, std::int64_t n_code) const {
  if (!m.per_pixel) return m;
  const fx::Format nf = cfg_.n_fmt();
  if (n_code < 0 || n_code > nf.max_raw())
    throw DomainError("n code", static_cast<double>(n_code), "0.." + std::to_string(nf.max_raw()) + " (" + nf.str() + ")");
  // Both products are exact (at most 24 + 62 bits) before their one rounding.
  const int sh = cfg_.n_frac_bits + cfg_.n_int_bits;  // both slopes carry n_int_bits more
  MaterialConsts p = m;
  const fx::i128 s2 = fx::shift_round(fx::i128{n_code} * m.s2_slope, sh, cfg_.rounding);
  p.s2 = static_cast<std::int64_t>(std::min<fx::i128>(s2, cfg_.s2_fmt().max_raw()));
  if (cfg_.normalise) {
    const fx::i128 c = fx::shift_round(fx::i128{n_code} * m.coef_slope, sh, cfg_.rounding) + m.coef_offset;
    p.coef = static_cast<std::int64_t>(std::clamp<fx::i128>(c, 0, cfg_.coef_fmt().max_raw()));
  }
  return p;
}

UnitOutput UnitModel::eval(const InputCodes& in, std::uint32_t material, std::int64_t n_code) const {
  check_codes(in);
  if (material >= mats_.size())
    throw DomainError("material", material, "an index below " + std::to_string(mats_.size()));
  const MaterialConsts& m = mats_[material];
  if (m.per_pixel) return run<false>(in.data(), pixel_consts(m, n_code), nullptr);
  return run<false>(in.data(), m, nullptr);
}

void UnitModel::check_q(std::int64_t q) const {
  if (q < 0 || q > shape_.q_max)
    throw DomainError("q code", static_cast<double>(q), "0.." + std::to_string(shape_.q_max) + " (" + cfg_.q_fmt().str() + ")");
}

const MaterialConsts& UnitModel::material_at(std::uint32_t material) const {
  if (material >= mats_.size())
    throw DomainError("material", material, "an index below " + std::to_string(mats_.size()));
  return mats_[material];
}

UnitOutput UnitModel::eval_q(std::int64_t q, std::uint32_t material, std::int64_t n_code) const {
  check_q(q);
  return run_from_q<false>(q, false, pixel_consts(material_at(material), n_code), nullptr);
}

StageTrace UnitModel::trace(const InputCodes& in, std::uint32_t material, std::int64_t n_code) const {
  check_codes(in);
  if (material >= mats_.size())
    throw DomainError("material", material, "an index below " + std::to_string(mats_.size()));
  StageTrace t;
  t.in = in;
  t.material = material;
  t.per_pixel = mats_[material].per_pixel;
  t.n_code = t.per_pixel ? n_code : 0;
  run<true>(in.data(), pixel_consts(mats_[material], n_code), &t);
  return t;
}


std::string to_string(const StageTrace& t) {
  std::ostringstream o;
  auto line = [&](const char* name, std::int64_t v) {
    o << name << " = " << v << " (0x" << std::hex << v << std::dec << ")\n";
  };
  static const char* in_names[6] = {"nx", "ny", "nz", "hx", "hy", "hz"};
  for (int i = 0; i < 6; ++i) line(in_names[i], t.in[i]);
  o << "material = " << t.material << "\nk = " << t.k << "\n";
  if (t.per_pixel) line("n (per pixel)", t.n_code);
  line("d0", t.d[0]);
  line("d1", t.d[1]);
  line("d2", t.d[2]);
  line("q_full", t.q_full);
  o << "t_le0 = " << t.t_le0 << "\n";
  o << "q_hi = " << t.q_hi << "\n";
  line("q", t.q);
  line("i_r", t.i_r);
  line("f_r", t.f_r);
  line("r0", t.r0);
  line("r1", t.r1);
  line("r", t.r);
  line("theta2", t.theta2);
  line("s2", t.s2);
  line("w_r", t.w_r);
  o << "cut = " << t.cut << "\n";
  line("w", t.w);
  line("i_c", t.i_c);
  line("f_c", t.f_c);
  line("c0", t.c0);
  line("c1", t.c1);
  line("c_i", t.c_i);
  line("c", t.c);
  if (t.blinn) line("e", t.e);
  for (int j = 0; j < (t.blinn || t.lut ? 0 : t.k_max) && j < 16; ++j) {
    o << "p_" << (j + 1) << " = " << t.p[j] << " (0x" << std::hex << t.p[j] << std::dec << ")\n";
  }
  line("y_pre", t.y_pre);
  line("y", t.y);
  line("coef", t.coef);
  line("out", t.out);
  return o.str();
}

}  // namespace lobefx
