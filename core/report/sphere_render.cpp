#include "sphere_render.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "domain.hpp"
#include "models.hpp"
#include "pixel_font.hpp"
#include "plan.hpp"

namespace lobefx {
namespace {

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// Ticks of a heat-map scale: 0, then 1, r, r^2, ... <= e_max (r = 2^s, the
// smallest step giving at most 6 ticks), and e_max itself.
std::vector<double> ticks(double e_max) {
  for (int s = 1;; ++s) {
    std::vector<double> t{0};
    for (double v = 1; v <= e_max * (1 + 1e-12); v *= std::ldexp(1.0, s)) t.push_back(v);
    if (t.back() < e_max * (1 - 1e-12)) t.push_back(e_max);
    if (t.size() <= 6 || s > 30) return t;
  }
}

void check_options(const SphereRenderOptions& o) {
  if (o.size < 8 || o.size > 4096)
    throw std::invalid_argument("render_spheres: size = " + std::to_string(o.size) +
                                ", allowed 8..4096");
  if (!is_finite(o.light) || !(o.light.z > 0))
    throw std::invalid_argument("render_spheres: light = (" + format_double(o.light.x) + ", " +
                                format_double(o.light.y) + ", " + format_double(o.light.z) +
                                "), allowed: finite with z > 0 (in front of the sphere)");
  for (double e : {o.fixed_ulp_max, o.model_ulp_max})
    if (!(std::isfinite(e) && e > 0))
      throw std::invalid_argument("render_spheres: colour scale top " + format_double(e) +
                                  ", allowed: finite and > 0");
}

}  // namespace

std::vector<SphereMaterial> sphere_materials(const Plan& plan) {
  std::vector<SphereMaterial> out;
  for (std::size_t i = 0; i < plan.materials.size(); ++i)
    out.push_back({plan.materials[i].name, plan.materials[i].n, plan.materials[i].k,
                   static_cast<std::uint32_t>(i), plan.materials[i].scale});
  return out;
}

std::uint8_t lobe_grey(double v) {
  if (!(v > 0)) return 0;  // also NaN
  if (v >= 1) return 255;
  return static_cast<std::uint8_t>(std::lround(255.0 * std::pow(v, 1 / 2.2)));
}

Rgb heat_colour(double e, double e_max) {
  double t = std::log2(1 + std::max(0.0, e)) / std::log2(1 + e_max);
  if (!(t >= 0)) t = 0;
  t = std::min(t, 1.0);
  static constexpr std::array<Rgb, 5> stops{
      {{0, 0, 0}, {0, 0, 255}, {255, 0, 0}, {255, 255, 0}, {255, 255, 255}}};
  const double s = t * 4;
  const int i = std::min(3, static_cast<int>(s));
  const double f = s - i;
  auto mix = [f](std::uint8_t a, std::uint8_t b) {
    return static_cast<std::uint8_t>(std::lround(a + (b - a) * f));
  };
  const Rgb a = stops[static_cast<std::size_t>(i)], b = stops[static_cast<std::size_t>(i + 1)];
  return {mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b)};
}

RenderedSpheres render_spheres(const UnitModel& model, const std::vector<SphereMaterial>& mats,
                               const SphereRenderOptions& opt) {
  check_options(opt);
  if (mats.empty()) throw std::invalid_argument("render_spheres: no materials");
  for (const SphereMaterial& m : mats) {
    if (m.index >= model.materials().size())
      throw std::invalid_argument("render_spheres: material \"" + m.name + "\": index " +
                                  std::to_string(m.index) + " not in the model (" +
                                  std::to_string(model.materials().size()) + " materials)");
    const MaterialConsts& c = model.materials()[m.index];
    if (c.n != m.n || c.k != m.k)
      throw std::invalid_argument("render_spheres: material \"" + m.name + "\" (n = " +
                                  format_double(m.n) + ", k = " + std::to_string(m.k) +
                                  ") differs from the model's material " +
                                  std::to_string(m.index) + " (n = " + format_double(c.n) +
                                  ", k = " + std::to_string(c.k) + ")");
  }

  const int S = opt.size;
  const int M = static_cast<int>(mats.size());
  RenderedSpheres R;
  R.size = S;
  R.ulp = std::ldexp(1.0, -model.config().y_frac);

  // Layout.
  const Glyphs g{S >= 192 ? 2 : 1};
  const int pad = std::max(6, S / 24);
  const int bar_h = std::max(8, S / 16);
  R.gap_ = pad;
  R.x0_ = pad;
  const int header = opt.labels ? g.line() + pad / 2 : 0;
  const int row_label = opt.labels ? g.line() : 0;
  R.y0_ = pad + header + row_label;
  R.row_pitch_ = row_label + S + pad;
  const int legend = opt.labels ? bar_h + 3 * g.fs + 2 * g.line() + pad : 0;
  const int W = 2 * pad + kSpherePanels * S + (kSpherePanels - 1) * R.gap_;
  const int Ht = R.y0_ - row_label + M * R.row_pitch_ + legend;
  R.image = RgbImage(W, Ht, kCanvas);
  for (int row = 0; row < M; ++row)
    for (int p = 0; p < kSpherePanels; ++p)
      R.image.fill_rect(R.panel_x(p), R.panel_y(row), S, S, kPanelBackground);

  // Geometry: pixel centres, normals, and H snapped to the nearest pixel normal.
  auto centre = [S](int i, int j, double& u, double& v) {
    u = (2.0 * i + 1 - S) / S;
    v = (S - 2.0 * j - 1) / S;
  };
  const Vec3 V{0, 0, 1};
  const double ln = norm(opt.light);
  const Vec3 L0{opt.light.x / ln, opt.light.y / ln, opt.light.z / ln};
  const Vec3 LV = L0 + V;
  const double hn = norm(LV);
  const Vec3 H0{LV.x / hn, LV.y / hn, LV.z / hn};
  R.highlight_i = std::clamp(static_cast<int>(std::floor((H0.x + 1) * S / 2)), 0, S - 1);
  R.highlight_j = std::clamp(static_cast<int>(std::floor((1 - H0.y) * S / 2)), 0, S - 1);
  {
    double u, v;
    centre(R.highlight_i, R.highlight_j, u, v);
    const double r2 = u * u + v * v;
    if (!(r2 < 1)) throw std::logic_error("render_spheres: highlight pixel off the sphere");
    R.half = {u, v, std::sqrt(1 - r2)};
  }
  const Vec3 H = R.half;
  {
    const Vec3 L = 2 * dot(H, V) * H - V;
    R.light = (1 / norm(L)) * L;
  }

  for (int row = 0; row < M; ++row) {
    const SphereMaterial& m = mats[static_cast<std::size_t>(row)];
    SphereStats st;
    st.name = m.name;
    st.n = m.n;
    st.k = m.k;
    // A per-pixel material is rendered at the n it is drawn with (its n input).
    const std::int64_t n_code = model.materials().at(m.index).per_pixel ? model.quantize_n(m.n) : 0;
    double sum = 0;
    for (int j = 0; j < S; ++j)
      for (int i = 0; i < S; ++i) {
        double u, v;
        centre(i, j, u, v);
        const double r2 = u * u + v * v;
        if (!(r2 < 1)) continue;
        const Vec3 N{u, v, std::sqrt(1 - r2)};
        const double x = angle_between(N, H);
        const double fb = blinn(x, m.n);
        const double fm = angle_based(x, m.n, m.k, m.scale);
        const double y = model.y_value(model.eval(model.quantize(N, H), m.index, n_code).y);
        const double e = std::abs(y - fm) / R.ulp;
        const double me = std::abs(fm - fb) / R.ulp;
        ++st.sphere_pixels;
        if (fm > 0 || y > 0) {
          ++st.lobe_pixels;
          sum += e;
        }
        if (e > st.fixed_max_ulp) st.fixed_max_ulp = e, st.fixed_max_x = x;
        if (me > st.model_max_ulp) st.model_max_ulp = me, st.model_max_x = x;
        const int px = i, py = j;
        auto put = [&](int p, Rgb c) { R.image.set(R.panel_x(p) + px, R.panel_y(row) + py, c); };
        const std::uint8_t gb = lobe_grey(fb), gm = lobe_grey(fm), gy = lobe_grey(y);
        put(kPanelBlinn, {gb, gb, gb});
        put(kPanelFMod, {gm, gm, gm});
        put(kPanelFixed, {gy, gy, gy});
        put(kPanelFixedErr, heat_colour(e, opt.fixed_ulp_max));
        put(kPanelModelErr, heat_colour(me, opt.model_ulp_max));
      }
    st.fixed_mean_ulp = st.lobe_pixels ? sum / static_cast<double>(st.lobe_pixels) : 0;
    R.stats.push_back(st);
  }

  if (!opt.labels) return R;

  // Column titles.
  static const std::array<std::string, kSpherePanels> titles{
      "Blinn cos^n", "F_mod (double)", "fixed-point unit", "|unit - F_mod| ulp",
      "|F_mod - Blinn| ulp"};
  for (int p = 0; p < kSpherePanels; ++p) {
    const std::string& t = titles[static_cast<std::size_t>(p)];
    const int x = R.panel_x(p) + std::max(0, (S - text_width(t, g)) / 2);
    draw_text(R.image, x, pad, t, kTitle, g, R.panel_x(p), R.panel_x(p) + S);
  }
  // A line per material.
  for (int row = 0; row < M; ++row) {
    const SphereStats& st = R.stats[static_cast<std::size_t>(row)];
    const std::string s = st.name + "  n = " + format_double(st.n) + ", k = " +
                          std::to_string(st.k) + "    unit vs F_mod: max " +
                          fmt("%.3g", st.fixed_max_ulp) + ", mean " +
                          fmt("%.3g", st.fixed_mean_ulp) + " ulp    F_mod vs Blinn: max " +
                          fmt("%.0f", st.model_max_ulp) + " ulp";
    draw_text(R.image, R.panel_x(0), R.panel_y(row) - row_label + g.fs, s, kText, g, 0, W - pad);
  }
  // Colour bars under the two heat-map columns.
  const int yb = R.panel_y(M - 1) + S + pad;
  for (int p : {static_cast<int>(kPanelFixedErr), static_cast<int>(kPanelModelErr)}) {
    const double e_max = p == kPanelFixedErr ? opt.fixed_ulp_max : opt.model_ulp_max;
    const int x0 = R.panel_x(p);
    const double top = std::log2(1 + e_max);
    for (int i = 0; i < S; ++i) {
      const double t = (i + 0.5) / S;
      const double e = std::exp2(t * top) - 1;
      R.image.fill_rect(x0 + i, yb, 1, bar_h, heat_colour(e, e_max));
    }
    // Tick marks at every tick; labels where they fit: first 0 and e_max, then
    // the others left to right, each at least one character clear of the rest.
    const std::vector<double> tv = ticks(e_max);
    std::vector<int> xt(tv.size());
    std::vector<std::pair<int, int>> used;  // drawn label extents [a, b)
    auto label = [&](std::size_t idx) {
      const std::string lab = fmt("%g", tv[idx]);
      const int w = text_width(lab, g);
      const int xl = std::clamp(xt[idx] - w / 2, x0, x0 + S - w);
      for (const auto& [a, b] : used)
        if (xl < b + g.advance() && a < xl + w + g.advance()) return;
      used.emplace_back(xl, xl + w);
      draw_text(R.image, xl, yb + bar_h + 4 * g.fs, lab, kText, g, x0, x0 + S);
    };
    for (std::size_t idx = 0; idx < tv.size(); ++idx) {
      xt[idx] = x0 + std::min(S - 1, static_cast<int>(std::lround(std::log2(1 + tv[idx]) / top *
                                                                   (S - 1))));
      R.image.fill_rect(xt[idx], yb + bar_h, g.fs, 3 * g.fs, kTitle);
    }
    label(0);
    label(tv.size() - 1);
    for (std::size_t idx = 1; idx + 1 < tv.size(); ++idx) label(idx);
    const std::string cap = "ulps of y, log scale";
    draw_text(R.image, x0 + std::max(0, (S - text_width(cap, g)) / 2),
              yb + bar_h + 4 * g.fs + g.line(), cap, kText, g, x0, x0 + S);
  }
  // What the lobe panels show, under the first three columns.
  const std::string geo = "view V = (0, 0, 1), light L = (" + fmt("%.3f", R.light.x) + ", " +
                          fmt("%.3f", R.light.y) + ", " + fmt("%.3f", R.light.z) + ")";
  const std::string tone = "lobes un-normalised in [0, 1], grey = y^(1/2.2)";
  draw_text(R.image, R.panel_x(0), yb, geo, kText, g, 0, R.panel_x(kPanelFixedErr) - pad);
  draw_text(R.image, R.panel_x(0), yb + g.line(), tone, kText, g, 0,
            R.panel_x(kPanelFixedErr) - pad);
  return R;
}

}  // namespace lobefx
