#pragma once
// The batch-against-eval check the three batch tests share: eval_batch on
// slices of a BatchInputs against eval of each sample.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include "batch_inputs.hpp"
#include "unit_model.hpp"

namespace lobefx::testing_batch {

// Every length 1 .. `short_upto`, then `longer`, then all but 3 samples.
inline std::vector<std::size_t> batch_lengths(std::size_t short_upto, std::initializer_list<std::size_t> longer,
                                              std::size_t total) {
  std::vector<std::size_t> lens;
  for (std::size_t l = 1; l <= short_upto; ++l) lens.push_back(l);
  lens.insert(lens.end(), longer);
  lens.push_back(total - 3);
  return lens;
}

// For each length, from starts 1 and 3 (no alignment assumed): y alone and
// with out equal eval's (`want`, one per sample), nothing written past the
// end. with_n = false: the batch carries no n codes (`want` is eval at n = 0).
inline void expect_batch_slices_equal(const UnitModel& u, const BatchInputs& in, const std::vector<UnitOutput>& want,
                                      const std::vector<std::size_t>& lens, bool with_n, const std::string& label) {
  const std::size_t total = in.codes.size();
  for (const std::size_t at : {std::size_t{1}, std::size_t{3}})
    for (const std::size_t len : lens) {
      const std::size_t n = std::min(len, total - at);
      std::vector<std::int64_t> y(n + 4, -7), out(n + 4, -7), y_only(n + 4, -7);
      u.eval_batch(in.at(at, n, with_n), y.data(), out.data());
      u.eval_batch(in.at(at, n, with_n), y_only.data());
      for (std::size_t i = 0; i < n; ++i) {
        const std::size_t s = at + i;
        ASSERT_EQ(y[i], want[s].y) << label << " length " << n << " sample " << s << "\n"
                                   << to_string(u.trace(in.codes[s], in.mats[s], with_n ? in.n[s] : 0));
        ASSERT_EQ(out[i], want[s].out) << label << " length " << n << " sample " << s;
        ASSERT_EQ(y_only[i], want[s].y) << label << " length " << n << " sample " << s;
      }
      for (std::size_t i = n; i < n + 4; ++i) {  // nothing written past the end
        ASSERT_EQ(y[i], -7) << label << " length " << n;
        ASSERT_EQ(out[i], -7) << label << " length " << n;
        ASSERT_EQ(y_only[i], -7) << label << " length " << n;
      }
    }
}

// The whole batch in one call against eval, y and out (with_n as above).
inline void expect_whole_batch_equal(const UnitModel& u, const BatchInputs& in, bool with_n, const std::string& label) {
  const std::size_t total = in.codes.size();
  std::vector<std::int64_t> y(total), out(total);
  u.eval_batch(in.at(0, total, with_n), y.data(), out.data());
  for (std::size_t i = 0; i < total; ++i) {
    const std::int64_t nc = with_n ? in.n[i] : 0;
    const UnitOutput o = u.eval(in.codes[i], in.mats[i], nc);
    ASSERT_EQ(y[i], o.y) << label << "sample " << i << "\n" << to_string(u.trace(in.codes[i], in.mats[i], nc));
    ASSERT_EQ(out[i], o.out) << label << "sample " << i;
  }
}

// One batch of all samples but the first without n codes against eval at n = 0.
inline void expect_batch_without_n_equals(const UnitModel& u, const BatchInputs& in, const std::string& label) {
  const std::size_t n = in.codes.size() - 1;
  std::vector<std::int64_t> y(n), out(n);
  u.eval_batch(in.at(1, n, false), y.data(), out.data());
  for (std::size_t i = 0; i < n; ++i) {
    const UnitOutput want = u.eval(in.codes[1 + i], in.mats[1 + i], 0);
    ASSERT_EQ(y[i], want.y) << label << " without n codes, sample " << 1 + i;
    ASSERT_EQ(out[i], want.out) << label << " without n codes, sample " << 1 + i;
  }
}

}  // namespace lobefx::testing_batch
