#pragma once
// An error bound (core/fixed/error_bound.hpp) as the JSON object "bound" of
// `lobefx quant --exhaustive` and of each plan material: the exhaustive
// maximum over every q code, the terms carried through the lobe's slope,
// what was covered and how. Json: nlohmann::json or ordered_json.
#include "error_bound.hpp"

namespace lobefx::cli {

template <class Json>
Json error_bound_json(const ErrorBound& b) {
  return Json{{"scan", name(b.scan)},
              {"q_codes_max_ulp", b.q_codes_max_ulp},
              {"worst_q", b.worst_q},
              {"worst_n_code", b.worst_n_code},
              {"slope_ulp_per_q_ulp", b.slope_ulp},
              {"stage1_q_ulps", b.stage1_q_ulps},
              {"input_q_ulps", b.input_q_ulps},
              {"datapath_max_ulp_bound", b.datapath_max_ulp_bound},
              {"e2e_max_ulp_bound", b.e2e_max_ulp_bound},
              {"q_codes", b.q_codes},
              {"n_codes", b.n_codes},
              {"evaluated", b.evaluated}};
}

}  // namespace lobefx::cli
