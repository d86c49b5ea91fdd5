#pragma once
// A batch's inputs for the batch-against-eval tests: codes, material indices
// and per-pixel n codes, also as the structure of arrays eval_batch reads.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "unit_model.hpp"

namespace lobefx::testing_batch {

struct BatchInputs {
  std::vector<InputCodes> codes;
  std::vector<std::uint16_t> mats;
  std::vector<std::uint32_t> n;
  std::vector<std::int32_t> a[6];
  void push(const InputCodes& c, std::uint16_t m, std::uint32_t nc = 0) {
    codes.push_back(c);
    mats.push_back(m);
    n.push_back(nc);
    for (int j = 0; j < 6; ++j) a[j].push_back(static_cast<std::int32_t>(c[j]));
  }
  // with_n = false: no n input (units without per-pixel n).
  InputBatch at(std::size_t from, std::size_t len, bool with_n = true) const {
    return {a[0].data() + from, a[1].data() + from, a[2].data() + from, a[3].data() + from,
            a[4].data() + from, a[5].data() + from, mats.data() + from, len, with_n ? n.data() + from : nullptr};
  }
};

}  // namespace lobefx::testing_batch
