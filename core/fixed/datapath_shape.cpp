#include "datapath_shape.hpp"

#include <algorithm>

#include "domain.hpp"
#include "tables.hpp"

namespace lobefx {

DatapathShape shape(const UnitConfig& c) {
  const DatapathShape S = shape_of(c, w_cut_code(c));
  // The model forms each product in 128 bits and shifts it by less than 64.
  if (S.ts > 63 || S.ws > 63 || S.os > 63)
    throw DomainError("theta2_frac/w_frac/out_frac", std::max({S.ts, S.ws, S.os}),
                      "every product's rounding shift < 64");
  return S;
}

}  // namespace lobefx
