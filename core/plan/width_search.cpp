#include "width_search.hpp"

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <thread>

#include "domain.hpp"
#include "parallel_for.hpp"
#include "quant_error.hpp"
#include "unit_model.hpp"

namespace lobefx {
namespace {

// Widths the model cannot build (DomainError: a table whose steps overflow
// its kernel's words, a material's constants out of their formats), with
// the material where it is one's.
class Unbuildable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Search {
 public:
  Search(const Scene& scene, const std::vector<PlannedMaterial>& materials,
         const std::function<UnitConfig(const Widths&)>& config_for, const PlanOptions& opt)
      : scene_(scene), materials_(materials), config_for_(config_for), opt_(opt),
        target_(scene.accuracy_ulps), free_(!scene.input_bits),
        in_lo_(scene.input_bits.value_or(SceneLimits::kInputBitsMin)),
        in_hi_(scene.input_bits.value_or(SceneLimits::kInputBitsMax)) {
    for (const auto& m : materials_) search_sets_.emplace_back(m.spec(), opt.samples, opt.seed);
    for (std::size_t i = 0; i < materials_.size(); ++i) order_.push_back(i);
  }

  WidthSearch run() {
    Widths w = first_guard();
    if (free_ && !r_.e2e_unmet)
      for (int b = in_lo_; b < in_hi_; ++b)
        if (Widths t{b, w.guard, 0, 0, w.wide}; tried(t)) {
          w = t;
          break;
        }
    const UnitConfig base = config_for_(w);
    w.r_addr = base.r_addr_bits;
    w.c_addr = base.c_addr_bits;
    for (Widths t = w; --t.r_addr >= 2 && tried(t);) w.r_addr = t.r_addr;
    for (Widths t = w; --t.c_addr >= 3 && tried(t);) w.c_addr = t.c_addr;
    confirm(w);
    r_.widths = w;
    return std::move(r_);
  }

 private:
  bool e2e_required() const { return free_ && !r_.e2e_unmet; }

  // The smallest guard at the widest input that meets the target: with the
  // sized tables, then the widest; failing both, the datapath target alone.
  Widths first_guard() {
    for (int pass = 0; pass < 2; ++pass) {
      for (bool wide : {false, true})
        for (int g = 0; g <= kGuardMax; ++g)
          if (Widths w{in_hi_, g, 0, 0, wide}; tried(w)) return w;
      if (!free_ || r_.e2e_unmet) break;
      r_.e2e_unmet = true;
    }
    throw PlanError(scene_.file + ": no internal width meets accuracy_ulps = " + format_double(target_) +
                    " with output_bits = " + std::to_string(scene_.output_bits) + " (tried guard bits 0.." +
                    std::to_string(kGuardMax) + " at input_bits = " + std::to_string(in_hi_) +
                    ", the sized tables and 16-bit ones; " + last_miss() + ")");
  }

  // Confirmed on fresh samples, kConfirmFactor times as many.
  void confirm(Widths& w) {
    const Widths found = w;
    // The materials nearest their limits on the search's samples first:
    // where fresh samples miss, they mostly miss first.
    auto margin = [&](std::size_t i) {
      const QuantStats& st = r_.stats[i];
      return std::max(st.datapath_max_ulp / target_, free_ ? st.e2e_max_ulp / (2 * target_) : 0.0);
    };
    std::stable_sort(order_.begin(), order_.end(), [&](std::size_t a, std::size_t b) { return margin(a) > margin(b); });
    confirming_ = true;
    for (;;) {
      bool buildable = true;
      try {
        if (trial(w)) return;
      } catch (const Unbuildable& e) {
        // A guard bit more can make the shrunk tables too coarse for the
        // model (the steps of finer entries overflow its kernel's words):
        // then the sized ones.
        if (w.r_addr > 0 || w.c_addr > 0) {
          w.r_addr = w.c_addr = 0;
          continue;
        }
        buildable = false;
        refusal_ = e.what();
      }
      if (buildable && r_.trials.back().datapath_max_ulp <= target_) {  // end to end: an input bit
        if (w.in_bits < in_hi_)
          ++w.in_bits;
        else
          r_.e2e_unmet = true;
        continue;
      }
      // A datapath miss on fresh samples after the tables were shrunk on the
      // search's is their interpolation error, which no guard bit mends:
      // grow them back a step first (towards the sized ones).
      if (buildable && grow_tables(w)) continue;
      if (buildable && w.guard < kGuardMax) {
        ++w.guard;
        continue;
      }
      if (!w.wide) {
        w.wide = true;
        w.guard = found.guard;
        w.r_addr = w.c_addr = 0;
        continue;
      }
      throw PlanError(scene_.file + ": the widths found do not hold on fresh samples (guard " +
                      std::to_string(w.guard) + ", input_bits " + std::to_string(w.in_bits) +
                      ", 16-bit tables; " + last_miss() + ")");
    }
  }

  bool grow_tables(Widths& w) const {
    const UnitConfig sized = config_for_(Widths{w.in_bits, w.guard, 0, 0, w.wide});
    bool grown = false;
    if (w.r_addr > 0 && w.r_addr < sized.r_addr_bits) ++w.r_addr, grown = true;
    if (w.c_addr > 0 && w.c_addr < sized.c_addr_bits) ++w.c_addr, grown = true;
    return grown;
  }

  // A trial; widths the model cannot build (a table whose steps overflow
  // its kernel's words, say) are a miss.
  bool tried(const Widths& w) {
    try {
      return trial(w);
    } catch (const Unbuildable& e) {
      refusal_ = e.what();
      return false;
    }
  }

  // Every material on the unit at w. The materials are analysed in order_,
  // the last one that missed first, and a trial stops at the first that
  // misses (a confirmation's: at the first datapath miss, whose figure
  // decides what grows): a trial that misses is mostly one material's work.
  // Its figures are over the materials analysed.
  bool trial(const Widths& w) {
    if (opt_.cancelled && opt_.cancelled()) throw Cancelled();
    const UnitConfig c = config_for_(w);
    std::optional<UnitModel> built;
    try {
      built.emplace(c);
    } catch (const DomainError& e) {
      throw Unbuildable(e.what());
    }
    const UnitModel& model = *built;
    WidthTrial t{w.in_bits, w.guard, c.r_addr_bits, c.c_addr_bits, 0, 0, 0, true};
    std::vector<QuantStats> stats(materials_.size());
    auto analyse_one = [&](std::size_t i) {
      try {
        if (!confirming_) {
          stats[i] = analyse(model, search_sets_[i]);
          return;
        }
        SampleSet fresh(materials_[i].spec(), kConfirmFactor * opt_.samples, opt_.seed + 1);
        stats[i] = analyse(model, fresh);
      } catch (const DomainError& e) {
        throw Unbuildable("material '" + materials_[i].name + "': " + e.what());
      } catch (const std::exception& e) {
        throw PlanError(scene_.file + ": material '" + materials_[i].name + "': " + e.what());
      }
    };
    // In batches that double, as many at once as there are cores; the
    // figures are those up to the first miss in order, whatever the batch.
    const std::size_t threads = std::max(1u, std::thread::hardware_concurrency());
    std::optional<std::size_t> stop;
    for (std::size_t done = 0, batch = threads; done < order_.size() && !stop; batch *= 2) {
      const std::size_t count = std::min(batch, order_.size() - done);
      parallel_for(count, [&](std::size_t j) { analyse_one(order_[done + j]); });
      for (std::size_t j = done; j < done + count && !stop; ++j) {
        const QuantStats& st = stats[order_[j]];
        t.datapath_max_ulp = std::max(t.datapath_max_ulp, st.datapath_max_ulp);
        t.arith_max_ulp = std::max(t.arith_max_ulp, st.arith_max_ulp);
        t.e2e_max_ulp = std::max(t.e2e_max_ulp, st.e2e_max_ulp);
        const bool dp_miss = st.datapath_max_ulp > target_;
        const bool e2e_miss = e2e_required() && st.e2e_max_ulp > 2 * target_;
        if (dp_miss || e2e_miss) {
          t.meets = false;
          if (!missed_) missed_ = order_[j];
        }
        if (dp_miss || (e2e_miss && !confirming_)) stop = j;
      }
      done += count;
    }
    r_.trials.push_back(t);
    refusal_.clear();
    if (t.meets) {
      r_.stats = std::move(stats);
      return true;
    }
    // The first material that missed is analysed first next time.
    const auto at = std::find(order_.begin(), order_.end(), *missed_);
    last_missed_ = *missed_;
    missed_.reset();
    std::rotate(order_.begin(), at, at + 1);
    return false;
  }

  std::string last_miss() const {
    if (!refusal_.empty()) return "the model refuses the last widths tried: " + refusal_;
    const WidthTrial& t = r_.trials.back();
    std::string s = "last trial: datapath " + format_double(t.datapath_max_ulp) + " ulp, end to end " +
                    format_double(t.e2e_max_ulp) + " ulp against accuracy_ulps = " + format_double(target_) +
                    (e2e_required() ? " (end to end: 2x)" : "");
    if (last_missed_) s += ", material '" + materials_[*last_missed_].name + "'";
    return s;
  }

  const Scene& scene_;
  const std::vector<PlannedMaterial>& materials_;
  const std::function<UnitConfig(const Widths&)>& config_for_;
  const PlanOptions& opt_;
  const double target_;
  const bool free_;
  const int in_lo_, in_hi_;
  std::vector<SampleSet> search_sets_;  // drawn once for every search trial
  std::vector<std::size_t> order_;
  bool confirming_ = false;
  std::optional<std::size_t> missed_, last_missed_;
  std::string refusal_;  // the model's refusal of the last widths tried ("" none)
  WidthSearch r_;
};

}  // namespace

WidthSearch search_widths(const Scene& scene, const std::vector<PlannedMaterial>& materials,
                          const std::function<UnitConfig(const Widths&)>& config_for, const PlanOptions& opt) {
  return Search(scene, materials, config_for, opt).run();
}

}  // namespace lobefx
