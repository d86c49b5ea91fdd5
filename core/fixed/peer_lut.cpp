#include "peer_lut.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "domain.hpp"
#include "models.hpp"

namespace lobefx {

namespace {
constexpr int kT = 24;  // fraction bits of t and of the interpolation weight
}

CosPowerLut::CosPowerLut(double n, int entries, int entry_bits, int input_bits)
    : bits_(entry_bits), input_bits_(input_bits) {
  check_n(n);
  if (entries < 2 || entries > (1 << 20)) throw DomainError("entries", entries, "2 .. 2^20");
  if (entry_bits < 2 || entry_bits > 30) throw DomainError("entry_bits", entry_bits, "2..30");
  if (input_bits < 4 || input_bits > 30) throw DomainError("input_bits", input_bits, "4..30");
  const std::int64_t max = (std::int64_t{1} << bits_) - 1;
  for (int i = 0; i < entries; ++i) {
    const double t = static_cast<double>(i) / (entries - 1);
    const double v = blinn(std::acos(t), n);  // cos^n of the angle whose cosine is t
    table_.push_back(std::min(max, static_cast<std::int64_t>(std::floor(std::ldexp(v, bits_) + 0.5))));
  }
}

std::int64_t CosPowerLut::eval(const InputCodes& in) const {
  const int f2 = 2 * (input_bits_ - 1);
  const std::int64_t p = in[0] * in[3] + in[1] * in[4] + in[2] * in[5];
  const int s = f2 - kT;
  std::int64_t t = s > 0 ? (p + (std::int64_t{1} << (s - 1))) >> s : p << -s;
  t = std::clamp<std::int64_t>(t, 0, std::int64_t{1} << kT);
  const std::int64_t a = t * (static_cast<std::int64_t>(table_.size()) - 1);
  const std::int64_t i = a >> kT, frac = a & ((std::int64_t{1} << kT) - 1);
  if (i + 1 >= static_cast<std::int64_t>(table_.size())) return table_.back();
  const std::int64_t d = table_[i + 1] - table_[i];
  return table_[i] + ((d * frac + (std::int64_t{1} << (kT - 1))) >> kT);
}

}  // namespace lobefx
