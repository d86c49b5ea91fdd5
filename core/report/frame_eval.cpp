#include "frame_eval.hpp"

#include <algorithm>
#include <cmath>

#include "models.hpp"

namespace lobefx {
namespace {

double lobe_value(const Plan& plan, const PlannedMaterial& m, double x, double n) {
  return plan.cfg.cos_power() ? blinn(x, n) : angle_based(x, n, m.k, m.scale);
}

}  // namespace

std::int64_t frame_n_code(const UnitModel& unit, const Frame& frame, std::size_t e) {
  const FrameEval& ev = frame.evals[e];
  return unit.materials().at(ev.material).per_pixel ? unit.quantize_n(ev.n) : 0;
}

FrameValues evaluate_frame(const Plan& plan, const UnitModel& unit, const Frame& frame) {
  const std::size_t total = frame.evals.size();
  FrameValues v;
  v.y.resize(total);
  v.blinn.resize(total);
  v.lobe.resize(total);
  constexpr std::size_t kChunk = 1 << 14;
  std::vector<std::int32_t> c[6];
  for (auto& a : c) a.resize(kChunk);
  std::vector<std::uint16_t> mat(kChunk);
  std::vector<std::uint32_t> nc(kChunk);
  for (std::size_t at = 0; at < total; at += kChunk) {
    const std::size_t len = std::min(kChunk, total - at);
    for (std::size_t i = 0; i < len; ++i) {
      const FrameEval& e = frame.evals[at + i];
      const InputCodes q = unit.quantize(e.N, e.H);
      for (int j = 0; j < 6; ++j) c[j][i] = static_cast<std::int32_t>(q[j]);
      mat[i] = e.material;
      nc[i] = static_cast<std::uint32_t>(frame_n_code(unit, frame, at + i));
      const double x = angle_between(e.N, e.H);
      v.blinn[at + i] = blinn(x, e.n);
      v.lobe[at + i] = lobe_value(plan, plan.materials.at(e.material), x, e.n);
    }
    const InputBatch b{c[0].data(), c[1].data(), c[2].data(), c[3].data(), c[4].data(), c[5].data(),
                       mat.data(),  len,         nc.data()};
    unit.eval_batch(b, v.y.data() + at);
  }
  return v;
}

std::vector<FrameQuant> frame_quant(const Plan& plan, const Frame& frame, const FrameValues& v) {
  const double ulp = std::ldexp(1.0, -plan.cfg.y_frac);
  std::vector<std::vector<double>> err(plan.materials.size() + 1);
  for (std::size_t e = 0; e < frame.evals.size(); ++e) {
    const double d = std::abs(std::ldexp(static_cast<double>(v.y[e]), -plan.cfg.y_frac) - v.lobe[e]) / ulp;
    err[frame.evals[e].material].push_back(d);
    err.back().push_back(d);
  }
  std::vector<FrameQuant> out;
  for (std::size_t i = 0; i < err.size(); ++i) {
    FrameQuant q;
    q.material = i < plan.materials.size() ? plan.materials[i].name : "(all)";
    std::vector<double>& x = err[i];
    q.evaluations = x.size();
    if (!x.empty()) {
      double sum = 0;
      for (double d : x) sum += d, q.max_ulp = std::max(q.max_ulp, d);
      q.mean_ulp = sum / static_cast<double>(x.size());
      // The 99.9th percentile: the smallest value at or above 99.9 % of them.
      const std::size_t k = std::min(x.size() - 1, static_cast<std::size_t>(std::ceil(0.999 * x.size())) - 1);
      std::nth_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(k), x.end());
      q.p999_ulp = x[k];
    }
    out.push_back(q);
  }
  return out;
}

std::vector<std::vector<VectorPair>> frame_samples(const Plan& plan, const Frame& frame, std::size_t count,
                                                   std::vector<std::size_t>* in_lobe_count) {
  std::vector<std::vector<std::pair<double, std::size_t>>> in_lobe(plan.materials.size());
  std::vector<double> cut(plan.materials.size());
  for (std::size_t i = 0; i < plan.materials.size(); ++i) {
    const PlannedMaterial& m = plan.materials[i];
    cut[i] = 1.05 * (plan.cfg.cos_power() ? blinn_zero_angle(m.n, plan.cfg.y_frac) : gran(m.n, m.k, m.scale));
  }
  for (std::size_t e = 0; e < frame.evals.size(); ++e) {
    const FrameEval& ev = frame.evals[e];
    const double x = angle_between(ev.N, ev.H);
    if (x < cut[ev.material]) in_lobe[ev.material].push_back({x, e});
  }
  std::vector<std::vector<VectorPair>> out(plan.materials.size());
  if (in_lobe_count) {
    in_lobe_count->clear();
    for (const auto& v : in_lobe) in_lobe_count->push_back(v.size());
  }
  for (std::size_t i = 0; i < plan.materials.size(); ++i) {
    auto& from = in_lobe[i];
    std::sort(from.begin(), from.end());
    const std::size_t take = std::min(count, from.size());
    for (std::size_t j = 0; j < take; ++j) {
      const std::size_t at = take == 1 ? 0 : j * (from.size() - 1) / (take - 1);
      const FrameEval& ev = frame.evals[from[at].second];
      out[i].push_back({ev.N, ev.H});
    }
  }
  return out;
}

}  // namespace lobefx
