#include "unit_model.hpp"

#include <cmath>
#include <sstream>

#include "domain.hpp"

namespace lobefx {

using fx::i128;

UnitModel::UnitModel(UnitConfig cfg) : cfg_(std::move(cfg)) {
  cfg_.validate();
  r_ = make_r_table(cfg_);
  c_ = make_c_table(cfg_);
  w_cut_ = w_cut_code(cfg_);
  for (const auto& m : cfg_.materials) mats_.push_back(quantize_material(cfg_, m.n, m.k));
}

std::uint32_t UnitModel::add_material(double n, int k) {
  if (mats_.size() >= 65535) throw DomainError("materials", mats_.size(), "at most 65535");
  mats_.push_back(quantize_material(cfg_, n, k));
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

namespace {

inline i128 rnd(i128 v, int s, fx::Rounding r) { return fx::shift_round(v, s, r); }

// e0 + rnd((e1 - e0) * f, s): linear interpolation between two table entries.
inline std::int64_t interp(std::int64_t e0, std::int64_t e1, std::int64_t f, int s, fx::Rounding r) {
  return e0 + static_cast<std::int64_t>(rnd(i128{e1 - e0} * f, s, r));
}

}  // namespace

template <bool kTrace>
UnitOutput UnitModel::run(const std::int64_t* in, const MaterialConsts& m, StageTrace* t) const {
  const UnitConfig& c = cfg_;
  const fx::Rounding rm = c.rounding;
  const int f2 = 2 * (c.input_bits - 1);

  // Stage 1.
  std::int64_t q_full;
  if (c.mode == AngleMode::chord) {
    const std::int64_t d0 = in[0] - in[3], d1 = in[1] - in[4], d2 = in[2] - in[5];
    q_full = d0 * d0 + d1 * d1 + d2 * d2;
    if constexpr (kTrace) t->d = {d0, d1, d2};
  } else {
    const std::int64_t p0 = in[0] * in[3], p1 = in[1] * in[4], p2 = in[2] * in[5];
    const std::int64_t p = p0 + p1 + p2;
    q_full = (std::int64_t{1} << (f2 + 1)) - 2 * p;
    if (q_full < 0) q_full = 0;
    if constexpr (kTrace) t->d = {p0, p1, p2};
  }
  const bool t_le0 = q_full >= (std::int64_t{1} << (f2 + 1));
  std::int64_t q = static_cast<std::int64_t>(rnd(q_full, f2 - c.q_frac, rm));
  const std::int64_t q_max = (std::int64_t{1} << (c.q_frac + 1)) - 1;
  if (q > q_max) q = q_max;

  // Stage 2.
  const int rs = c.q_frac + 1 - c.r_addr_bits;
  const std::int64_t i_r = q >> rs, f_r = q & ((std::int64_t{1} << rs) - 1);
  const std::int64_t r0 = r_.entries[i_r], r1 = r_.entries[i_r + 1];
  const std::int64_t r = interp(r0, r1, f_r, rs, rm);
  const i128 theta2_r = rnd(i128{q} * r, c.q_frac + c.r_frac - c.theta2_frac, rm);
  const std::int64_t theta2 = fx::fit(theta2_r, c.theta2_fmt(), fx::Overflow::saturate);

  // Stage 3.
  const std::int64_t w_r =
      static_cast<std::int64_t>(rnd(i128{m.s2} * theta2, c.s2_frac + c.theta2_frac - c.w_frac, rm));
  const bool cut = w_r >= w_cut_;
  const std::int64_t w = cut ? 0 : w_r;

  // Stage 4.
  const int cs = c.w_frac + 2 - c.c_addr_bits;
  const std::int64_t i_c = w >> cs, f_c = w & ((std::int64_t{1} << cs) - 1);
  const std::int64_t c0 = c_.entries[i_c], c1 = c_.entries[i_c + 1];
  const std::int64_t c_i = interp(c0, c1, f_c, cs, rm);
  const std::int64_t one = std::int64_t{1} << c.c_frac;
  const std::int64_t cc = c_i < 0 ? 0 : (c_i > one ? one : c_i);

  // Stage 5.
  std::int64_t p = cc;
  if constexpr (kTrace) t->p[0] = p;
  for (int j = 2; j <= c.k_max; ++j) {
    if (j <= m.k) p = static_cast<std::int64_t>(rnd(i128{p} * cc, c.c_frac, rm));
    if constexpr (kTrace) t->p[j - 1] = p;
  }
  const std::int64_t y_pre = static_cast<std::int64_t>(rnd(p, c.c_frac - c.y_frac, rm));
  const std::int64_t y = (t_le0 || cut) ? 0 : y_pre;

  // Stage 6.
  std::int64_t out = 0;
  if (c.normalise)
    out = fx::fit(rnd(i128{m.coef} * y, c.coef_frac + c.y_frac - c.out_frac, rm), c.out_fmt(),
                  fx::Overflow::saturate);

  if constexpr (kTrace) {
    t->k = m.k;
    t->k_max = c.k_max;
    t->q_full = q_full;
    t->t_le0 = t_le0;
    t->q = q;
    t->i_r = i_r, t->f_r = f_r, t->r0 = r0, t->r1 = r1, t->r = r, t->theta2 = theta2;
    t->s2 = m.s2, t->w_r = w_r, t->cut = cut, t->w = w;
    t->i_c = i_c, t->f_c = f_c, t->c0 = c0, t->c1 = c1, t->c_i = c_i, t->c = cc;
    t->y_pre = y_pre, t->y = y, t->coef = m.coef, t->out = out;
  }
  return {y, out};
}

std::int64_t UnitModel::r_interp(std::int64_t q) const {
  if (q < 0 || q > cfg_.q_fmt().max_raw()) throw DomainError("q code", static_cast<double>(q), cfg_.q_fmt().str());
  const int rs = cfg_.q_frac + 1 - cfg_.r_addr_bits;
  const std::int64_t i = q >> rs, f = q & ((std::int64_t{1} << rs) - 1);
  return interp(r_.entries[i], r_.entries[i + 1], f, rs, cfg_.rounding);
}

std::int64_t UnitModel::c_interp(std::int64_t w) const {
  if (w < 0 || w >= w_cut_) throw DomainError("w code", static_cast<double>(w), "0 <= w < w_cut");
  const int cs = cfg_.w_frac + 2 - cfg_.c_addr_bits;
  const std::int64_t i = w >> cs, f = w & ((std::int64_t{1} << cs) - 1);
  const std::int64_t c = interp(c_.entries[i], c_.entries[i + 1], f, cs, cfg_.rounding);
  const std::int64_t one = std::int64_t{1} << cfg_.c_frac;
  return c < 0 ? 0 : (c > one ? one : c);
}

UnitOutput UnitModel::eval(const InputCodes& in, std::uint32_t material) const {
  check_codes(in);
  if (material >= mats_.size())
    throw DomainError("material", material, "an index below " + std::to_string(mats_.size()));
  return run<false>(in.data(), mats_[material], nullptr);
}

StageTrace UnitModel::trace(const InputCodes& in, std::uint32_t material) const {
  check_codes(in);
  if (material >= mats_.size())
    throw DomainError("material", material, "an index below " + std::to_string(mats_.size()));
  StageTrace t;
  t.in = in;
  t.material = material;
  run<true>(in.data(), mats_[material], &t);
  return t;
}

void UnitModel::eval_batch(const InputBatch& b, std::int64_t* y, std::int64_t* out) const {
  const fx::Format f = cfg_.input_fmt();
  const std::int64_t lo = f.min_raw(), hi = f.max_raw();
  const std::size_t nm = mats_.size();
  for (std::size_t i = 0; i < b.size; ++i) {
    const std::int64_t in[6] = {b.nx[i], b.ny[i], b.nz[i], b.hx[i], b.hy[i], b.hz[i]};
    const std::uint16_t mi = b.material[i];
    bool ok = mi < nm;
    for (int j = 0; j < 6; ++j) ok &= in[j] >= lo && in[j] <= hi;
    if (!ok) {
      InputCodes c;
      for (int j = 0; j < 6; ++j) c[j] = in[j];
      check_codes(c);
      throw DomainError("material", mi, "an index below " + std::to_string(nm));
    }
    const UnitOutput o = run<false>(in, mats_[mi], nullptr);
    y[i] = o.y;
    if (out) out[i] = o.out;
  }
}

std::string to_string(const StageTrace& t) {
  std::ostringstream o;
  auto line = [&](const char* name, std::int64_t v) {
    o << name << " = " << v << " (0x" << std::hex << v << std::dec << ")\n";
  };
  static const char* in_names[6] = {"nx", "ny", "nz", "hx", "hy", "hz"};
  for (int i = 0; i < 6; ++i) line(in_names[i], t.in[i]);
  o << "material = " << t.material << "\nk = " << t.k << "\n";
  line("d0", t.d[0]);
  line("d1", t.d[1]);
  line("d2", t.d[2]);
  line("q_full", t.q_full);
  o << "t_le0 = " << t.t_le0 << "\n";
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
  for (int j = 0; j < t.k_max && j < 16; ++j) {
    o << "p_" << (j + 1) << " = " << t.p[j] << " (0x" << std::hex << t.p[j] << std::dec << ")\n";
  }
  line("y_pre", t.y_pre);
  line("y", t.y);
  line("coef", t.coef);
  line("out", t.out);
  return o.str();
}

}  // namespace lobefx
