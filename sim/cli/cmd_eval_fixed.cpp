// lobefx eval --fixed: the bit-accurate unit model (core/fixed/unit_model.hpp, default
// configuration) on CSV rows nx,ny,nz,hx,hy,hz,n,k from standard input.
//
// Each vector is any finite non-zero real 3-vector; as the unit's upstream
// would, it is scaled to unit length (in double) and each component rounded
// half-up to the input format sB.(B-1), saturating at 1 - 2^-(B-1). x and
// fmod_exact are the angle between the unit-length vectors and F_mod of it;
// fixed is the unit's y as a real, fixed_raw its integer (u17.16 in the
// default configuration). A non-zero component below the smallest normal
// double (2.2e-308) is refused: it has lost digits, so its vector's direction
// is not the one typed.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <ostream>
#include <utility>

#include "context.hpp"
#include "csv_input.hpp"
#include "domain.hpp"
#include "models.hpp"
#include "unit_model.hpp"

namespace lobefx::cli {
namespace {

// The vector of columns col..col+2 scaled to unit length. It is first scaled
// by a power of two (exact) to a largest component in [1, 2), so that its
// length neither overflows nor underflows, nor does its cross product with
// another (angle_between) underflow to 0, as it would at 1e-200.
Vec3 read_unit_vector(const CsvInput& csv, std::size_t col, const char* names[3], const char* vname) {
  double c[3] = {csv.number(col), csv.number(col + 1), csv.number(col + 2)};
  double big = 0;
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(c[i])) throw DomainError(names[i], c[i], "a finite real");
    if (c[i] != 0 && std::abs(c[i]) < std::numeric_limits<double>::min())
      throw DomainError(names[i], c[i],
                        "0 or a magnitude of at least 2.2250738585072014e-308 (a smaller one has "
                        "lost digits)");
    big = std::max(big, std::abs(c[i]));
  }
  if (big == 0) throw DomainError(std::string("|") + vname + "|", 0.0, "a non-zero vector");
  const int e = std::ilogb(big);
  const Vec3 v{std::scalbn(c[0], -e), std::scalbn(c[1], -e), std::scalbn(c[2], -e)};
  const double len = norm(v);  // in [1, 2 sqrt 3)
  return {v.x / len, v.y / len, v.z / len};  // divide, not multiply by 1/len
}

}  // namespace

void eval_fixed(Context& ctx) {
  try {
    CsvInput csv(ctx.in, {"nx", "ny", "nz", "hx", "hy", "hz", "n", "k"});
    UnitConfig cfg = default_config();
    cfg.materials.clear();
    cfg.normalise = false;  // y only: the normalise stage does not change y
    UnitModel model(cfg);
    std::map<std::pair<double, int>, std::uint32_t> mats;
    static const char* nnames[3] = {"nx", "ny", "nz"};
    static const char* hnames[3] = {"hx", "hy", "hz"};
    ctx.out << "nx,ny,nz,hx,hy,hz,n,k,x,fmod_exact,fixed,fixed_raw\n";
    for_each_row(csv, [&] {
      const Vec3 N = read_unit_vector(csv, 0, nnames, "N");
      const Vec3 H = read_unit_vector(csv, 3, hnames, "H");
      const double n = csv.number(6), kd = csv.number(7);
      check_n(n);
      check_k(kd, n);
      const int k = static_cast<int>(kd);
      check_material(model.config(), n, k);
      auto it = mats.find({n, k});
      if (it == mats.end()) it = mats.emplace(std::pair{n, k}, model.add_material(n, k)).first;
      const double x = angle_between(N, H);
      const double fm = f_mod(x, n, k);
      const UnitOutput o = model.eval(model.quantize(N, H), it->second);
      // The vectors as given (their parsed values), then the results.
      for (std::size_t c = 0; c < 6; ++c) ctx.out << format_double(csv.number(c)) << ',';
      ctx.out << format_double(n) << ',' << k << ',' << format_double(x) << ','
              << format_double(fm) << ',' << format_double(model.y_value(o.y)) << ',' << o.y
              << '\n';
    });
  } catch (const RowError& e) {
    ctx.out.flush();
    ctx.err << "lobefx eval --fixed: " << e.what() << "\n";
    ctx.exit_code = 1;
  }
}

}  // namespace lobefx::cli
