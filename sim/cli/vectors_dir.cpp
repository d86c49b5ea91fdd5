#include "vectors_dir.hpp"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "rtl_emit.hpp"
#include "runtime_verilate.hpp"

namespace lobefx::cli {

namespace fs = std::filesystem;

std::vector<UnitInput> read_vectors_dir(const std::string& dir, const UnitModel& model) {
  const fs::path manifest = fs::path(dir) / "vectors.json", csv = fs::path(dir) / "vectors.csv";
  std::ifstream mf(manifest);
  if (!mf) throw std::runtime_error(manifest.string() + ": cannot read it (a folder `lobefx vectors --out DIR` wrote)");
  nlohmann::json j;
  try {
    mf >> j;
  } catch (const std::exception& e) {
    throw std::runtime_error(manifest.string() + ": not JSON: " + e.what());
  }
  if (!j.is_object() || !j.contains("unit_hash") || !j["unit_hash"].is_string() || !j.contains("count") ||
      !j["count"].is_number_unsigned())
    throw std::runtime_error(manifest.string() + ": field unit_hash (a string) or count (a whole number) missing");
  const std::string want = cosim::unit_hash(model), got = j["unit_hash"].get<std::string>();
  if (got != want)
    throw std::runtime_error(manifest.string() + ": unit_hash = " + got + " is not this unit's (" + want +
                             "): vectors of another unit (allowed: " + want + ")");
  const auto count = j["count"].get<std::uint64_t>();

  std::ifstream f(csv);
  if (!f) throw std::runtime_error(csv.string() + ": cannot read it");
  const std::vector<std::string> cols = {"index", "nx", "ny", "nz", "hx", "hy", "hz", "mat", "n"};
  std::string line;
  std::getline(f, line);
  {
    std::istringstream h(line);
    std::string c;
    for (const auto& want_col : cols)
      if (!std::getline(h, c, ',') || c != want_col)
        throw std::runtime_error(csv.string() + ":1: header: column " + want_col + " expected, got '" + c + "'");
  }
  const UnitConfig& cfg = model.config();
  const std::int64_t lo = -(std::int64_t{1} << (cfg.input_bits - 1)), hi = (std::int64_t{1} << (cfg.input_bits - 1)) - 1;
  const std::int64_t mats = static_cast<std::int64_t>(model.materials().size());
  const std::int64_t n_hi = cfg.per_pixel_n ? (std::int64_t{1} << cfg.n_fmt().width) - 1 : 0;
  std::vector<UnitInput> out;
  out.reserve(count);
  for (int ln = 2; std::getline(f, line); ++ln) {
    if (line.empty()) continue;
    std::istringstream r(line);
    std::int64_t v[9];
    for (std::size_t k = 0; k < cols.size(); ++k) {
      std::string field;
      std::getline(r, field, ',');
      std::size_t used = 0;
      bool ok = !field.empty();
      try {
        v[k] = ok ? std::stoll(field, &used) : 0;
      } catch (const std::exception&) {
        ok = false;
      }
      const std::int64_t a = k == 0 ? 0 : k <= 6 ? lo : 0;
      const std::int64_t b = k == 0 ? static_cast<std::int64_t>(count) - 1 : k <= 6 ? hi : k == 7 ? mats - 1 : n_hi;
      if (!ok || used != field.size() || v[k] < a || v[k] > b)
        throw std::runtime_error(csv.string() + ":" + std::to_string(ln) + ": field " + cols[k] + " = '" + field +
                                 "': allowed a whole number in [" + std::to_string(a) + ", " + std::to_string(b) + "]");
    }
    UnitInput x;
    for (int k = 0; k < 6; ++k) x.in[static_cast<std::size_t>(k)] = v[k + 1];
    x.material = static_cast<std::uint32_t>(v[7]);
    x.n = static_cast<std::uint32_t>(v[8]);
    out.push_back(x);
  }
  if (out.size() != count)
    throw std::runtime_error(csv.string() + ": " + std::to_string(out.size()) + " rows, the manifest's count is " +
                             std::to_string(count));
  if (out.empty()) throw std::runtime_error(csv.string() + ": no vectors (allowed: count >= 1)");
  return out;
}

}  // namespace lobefx::cli
