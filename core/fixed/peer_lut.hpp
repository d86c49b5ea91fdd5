#pragma once
// The hardware peer a user would pick instead of the unit: a table of cos^n
// indexed by t = N.H with linear interpolation, as shipped fixed-function GPU
// lighting did (256 entries of 12 bits). One table per material n. Integer
// datapath on the same quantized inputs as the unit:
//   p     = Nx Hx + Ny Hy + Nz Hz            s(2B+2).2F, exact (F = B - 1)
//   t     = clamp(rnd_half_up(p, 2F - 24), 0, 2^24)    u25.24, t in [0, 1]
//   a     = t * (E - 1)                      index i = a >> 24, f = a & (2^24 - 1)
//   y     = T[i] + rnd_half_up((T[i+1] - T[i]) * f, 24)   entries u(W).W, 1.0 saturated
#include <cstdint>
#include <vector>

#include "unit_model.hpp"

namespace lobefx {

class CosPowerLut {
 public:
  // entries >= 2, entry_bits 2..30, input_bits as the unit's input format.
  CosPowerLut(double n, int entries, int entry_bits, int input_bits);
  std::int64_t eval(const InputCodes& in) const;  // y with entry_bits fraction bits
  double value(std::int64_t y) const { return static_cast<double>(y) / (1 << bits_); }
  long long table_bits() const { return static_cast<long long>(table_.size()) * bits_; }
  int entries() const { return static_cast<int>(table_.size()); }
  int entry_bits() const { return bits_; }

 private:
  std::vector<std::int64_t> table_;
  int bits_, input_bits_;
};

}  // namespace lobefx
