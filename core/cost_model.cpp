#include "cost_model.hpp"

#include "rtl_emit.hpp"
#include "tables.hpp"

namespace lobefx {

UnitCost unit_cost(const UnitConfig& cfg, std::size_t materials) {
  UnitCost c;
  const int b = cfg.input_bits;
  auto add = [&](std::string stage, int a, int bb) { c.multipliers.push_back({stage, a, bb}); };
  for (const char* axis : {"x", "y", "z"}) {
    if (cfg.mode == AngleMode::chord)
      add(std::string("chord square ") + axis, b + 1, b + 1);
    else
      add(std::string("dot product ") + axis, b, b);
  }
  if (cfg.per_pixel_n) {  // stage 1, beside the chord: s2 and coef from the pixel's n
    const int nb = cfg.n_fmt().width;
    add("per-pixel s2 = n * s2_slope", nb, cfg.s2_slope_fmt().width);
    if (cfg.normalise) add("per-pixel coef = n * coef_slope", nb, cfg.coef_slope_fmt().width);
  }
  // With the R table's range cut, q's top r_range_bits are 0 past stage 1.
  const int q_bits = cfg.q_frac + 1 - cfg.r_range_bits;
  const int rs = q_bits - cfg.r_addr_bits;
  add("R interpolation", cfg.r_frac + 2, rs);  // (r1 - r0) signed by f_r
  add("theta2 = q * R", q_bits, cfg.r_frac + 1);
  add("w = s2 * theta2", cfg.s2_int + cfg.s2_frac, cfg.theta2_frac + 2);
  const int cs = cfg.w_frac + 2 - cfg.c_addr_bits;
  add("C interpolation", cfg.c_frac + 3, cs);  // (c1 - c0) signed by f_c
  for (int j = 2; j <= cfg.k_max; ++j)
    add("power p" + std::to_string(j), cfg.c_frac + 1, cfg.c_frac + 1);
  if (cfg.normalise) add("normalise coef * y", cfg.coef_int + cfg.coef_frac, cfg.y_frac + 1);

  const Table r = make_r_table(cfg), ct = make_c_table(cfg);
  c.r_table_bits = static_cast<long long>(r.entries.size()) * r.fmt.width;
  c.c_table_bits = static_cast<long long>(ct.entries.size()) * ct.fmt.width;
  int word = cfg.k_bits() + cfg.s2_fmt().width + (cfg.normalise ? cfg.coef_fmt().width : 0);
  if (cfg.per_pixel_n)
    word += 1 + cfg.s2_slope_fmt().width +
            (cfg.normalise ? cfg.coef_slope_fmt().width + cfg.coef_offset_fmt().width : 0);
  c.material_bits = static_cast<long long>(materials) * word;
  c.latency_cycles = rtl_latency(cfg);
  return c;
}

}  // namespace lobefx
