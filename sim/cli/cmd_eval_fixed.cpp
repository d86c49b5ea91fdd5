// lobefx eval --fixed: the bit-accurate unit model (core/unit_model.hpp, default
// configuration) on CSV rows nx,ny,nz,hx,hy,hz,n,k from standard input.
//
// Each vector is any finite non-zero real 3-vector; as the unit's upstream
// would, it is normalised (in double) and each component rounded half-up to
// the input format sB.(B-1), saturating at 1 - 2^-(B-1). x and fmod_exact are
// from the exact (unquantized) vectors; fixed is the unit's y as a real,
// fixed_raw its integer (u17.16 in the default configuration).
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

Vec3 read_vector(const CsvInput& csv, std::size_t col, const char* names[3], const char* vname) {
  const Vec3 v{csv.number(col), csv.number(col + 1), csv.number(col + 2)};
  const double c[3] = {v.x, v.y, v.z};
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(c[i])) throw DomainError(names[i], c[i], "a finite real");
  const double len = norm(v);
  if (len == 0) throw DomainError(std::string("|") + vname + "|", 0.0, "a non-zero vector");
  if (!std::isfinite(len)) throw DomainError(std::string("|") + vname + "|", len, "a finite length");
  return v;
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
      const Vec3 N = read_vector(csv, 0, nnames, "N");
      const Vec3 H = read_vector(csv, 3, hnames, "H");
      const double n = csv.number(6), kd = csv.number(7);
      check_n(n);
      check_k(kd, n);
      const int k = static_cast<int>(kd);
      check_material(model.config(), n, k);
      auto it = mats.find({n, k});
      if (it == mats.end()) it = mats.emplace(std::pair{n, k}, model.add_material(n, k)).first;
      const double x = angle_between(N, H);
      const double fm = f_mod(x, n, k);
      const double ln = norm(N), lh = norm(H);  // divide, not multiply by 1/len: tiny vectors
      const InputCodes codes =
          model.quantize({N.x / ln, N.y / ln, N.z / ln}, {H.x / lh, H.y / lh, H.z / lh});
      const UnitOutput o = model.eval(codes, it->second);
      ctx.out << format_double(N.x) << ',' << format_double(N.y) << ',' << format_double(N.z)
              << ',' << format_double(H.x) << ',' << format_double(H.y) << ','
              << format_double(H.z) << ',' << format_double(n) << ',' << k << ','
              << format_double(x) << ',' << format_double(fm) << ','
              << format_double(model.y_value(o.y)) << ',' << o.y << '\n';
    });
  } catch (const RowError& e) {
    ctx.out.flush();
    ctx.err << "lobefx eval --fixed: " << e.what() << "\n";
    ctx.exit_code = 1;
  }
}

}  // namespace lobefx::cli
