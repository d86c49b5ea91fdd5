// A user's program on the installed model: the fixed-point unit against the
// double reference F_mod along a sweep of angles. Exit code 1 when an error
// is beyond the bound (a few ulps of y; the reproduction's e2e errors are
// below 2), or the lobe is not 1 at x = 0 and 0 past the cutoff.
#include <cmath>
#include <cstdio>

#include "models.hpp"
#include "unit_config.hpp"
#include "unit_model.hpp"

int main() {
  lobefx::UnitConfig cfg = lobefx::default_config();
  cfg.materials.clear();
  lobefx::UnitModel m(cfg);
  const double n = 50;
  const int k = 3;
  const std::uint32_t mat = m.add_material(n, k);
  const double ulp = std::ldexp(1.0, -cfg.y_frac);
  double worst = 0;
  for (int i = 0; i <= 400; ++i) {
    const double x = 0.002 * i;  // radians, past the cutoff near 0.69
    const lobefx::Vec3 N{0, 0, 1}, H{std::sin(x), 0, std::cos(x)};
    const auto y = m.eval(m.quantize(N, H), mat).y;
    const double err = std::abs(static_cast<double>(y) * ulp - lobefx::f_mod(x, n, k)) / ulp;
    if (err > worst) worst = err;
    if (i == 0 && y < (std::int64_t{1} << cfg.y_frac) - 4) {
      std::printf("consumer: y(0) = %lld, not ~1\n", static_cast<long long>(y));
      return 1;
    }
    if (x > 0.75 && y != 0) {
      std::printf("consumer: y(%g) = %lld past the cutoff\n", x, static_cast<long long>(y));
      return 1;
    }
  }
  std::printf("consumer: lobefx::model against F_mod, n = %g, k = %d: worst %.3f ulp over 401 angles\n", n, k, worst);
  return worst <= 8 ? 0 : 1;
}
