#include "frame_build.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>
#include <stdexcept>

#include "domain.hpp"
#include "frame_trace.hpp"
#include "material_map.hpp"
#include "texture_image.hpp"

namespace lobefx {
namespace {

Vec3 vertex(const std::vector<float>& a, std::uint32_t i) {
  return {a[3 * std::size_t{i}], a[3 * std::size_t{i} + 1], a[3 * std::size_t{i} + 2]};
}

// The scene's lobes for each asset material, by the names an import gives
// them (imported or left out: a user may put a left-out one back).
struct Binding {
  std::vector<std::vector<std::uint16_t>> lobes;  // by asset material
  std::vector<unsigned> uv;                       // by scene material: its texture's UV set
};

Binding bind(const Scene& scene, const LoadedAsset& asset, Frame& f) {
  const MaterialMapping mapping = map_materials(asset);
  std::map<std::string, std::uint16_t> by_name;
  for (std::size_t i = 0; i < scene.materials.size(); ++i)
    by_name[scene.materials[i].name] = static_cast<std::uint16_t>(i);
  Binding b;
  b.lobes.resize(asset.materials.size());
  b.uv.assign(scene.materials.size(), 0);
  auto add = [&](const std::string& name, std::uint32_t asset_index, unsigned uv) {
    const auto it = by_name.find(name);
    if (it == by_name.end() || asset_index >= b.lobes.size()) return;
    b.lobes[asset_index].push_back(it->second);
    b.uv[it->second] = uv;
    f.materials[it->second].in_asset = true;
  };
  for (const ImportedMaterial& m : mapping.materials) add(m.name, m.asset_index, m.texture ? m.texture->ref.uv : 0);
  for (const LeftOutMaterial& m : mapping.left_out) add(m.name, m.asset_index, 0);
  for (const FrameMaterialUse& u : f.materials)
    if (!u.in_asset)
      f.warnings.push_back("material '" + u.name + "' is no lobe of " + asset.file +
                           " (by the names lobefx import gives them): not in the frame");
  return b;
}

}  // namespace

Frame build_frame(const Scene& scene, const LoadedAsset& asset) {
  if (scene.asset.empty()) throw std::invalid_argument("build_frame: the scene has no [frame] asset");
  const std::size_t pixels = static_cast<std::size_t>(scene.width) * static_cast<std::size_t>(scene.height);
  if (pixels > FrameLimits::kPixelsMax)
    throw std::length_error(scene.file + ": [frame] width x height = " + std::to_string(scene.width) + " x " +
                            std::to_string(scene.height) + " = " + std::to_string(pixels) +
                            " pixels; allowed for an asset's frame: at most " + std::to_string(FrameLimits::kPixelsMax));
  Frame f;
  f.asset = asset.file;
  f.width = scene.width;
  f.height = scene.height;
  const FrameView view = frame_view(asset, f.width, f.height);
  f.view = view.description;
  std::vector<FrameLight> lights = frame_lights(asset, view, scene.lights);
  if (lights.size() > SceneLimits::kLightsMax) {
    f.warnings.push_back("the asset has " + std::to_string(lights.size()) + " lights: the first " +
                         std::to_string(SceneLimits::kLightsMax) + " light the frame");
    lights.resize(SceneLimits::kLightsMax);
  }
  for (const FrameLight& l : lights) f.lights.push_back(l.description);
  for (const SceneMaterial& m : scene.materials) f.materials.push_back({m.name});
  const Binding b = bind(scene, asset, f);

  std::vector<std::optional<TextureImage>> tex(scene.materials.size());
  for (std::size_t i = 0; i < scene.materials.size(); ++i) {
    const SceneMaterial& m = scene.materials[i];
    if (m.texture)
      tex[i] = TextureImage::load(m.texture->path, &asset);
    else if (m.per_pixel && f.materials[i].in_asset)
      f.warnings.push_back("material '" + m.name + "' has a per-pixel n but no texture: its pixels take n = " +
                           format_double(m.n));
  }
  std::vector<std::size_t> no_uv(scene.materials.size(), 0);

  const FrameTracer tracer(asset);
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<FrameHit> hits = tracer.trace(view);
  f.trace_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  f.rays = hits.size();
  f.diffuse.assign(hits.size(), -1.f);

  struct PixelLobe {
    std::uint16_t material;
    double n;
  };
  std::vector<PixelLobe> here;
  for (std::size_t p = 0; p < hits.size(); ++p) {
    const FrameHit& h = hits[p];
    if (h.mesh == kNoHit) continue;
    const AssetMesh& mesh = asset.meshes[h.mesh];
    const std::uint32_t* ix = &mesh.index[3 * std::size_t{h.triangle}];
    const double w[3] = {1.0 - h.u - h.v, h.u, h.v};
    Vec3 P, N;
    for (int j = 0; j < 3; ++j) {
      P = P + w[j] * vertex(mesh.position, ix[j]);
      N = N + w[j] * vertex(mesh.normal, ix[j]);
    }
    Vec3 Ng = cross(vertex(mesh.position, ix[1]) - vertex(mesh.position, ix[0]),
                    vertex(mesh.position, ix[2]) - vertex(mesh.position, ix[0]));
    const double ngl = norm(Ng);
    if (ngl > 0) Ng = (1 / ngl) * Ng;
    const double nl = norm(N);
    N = nl > 0 && std::isfinite(nl) ? (1 / nl) * N : Ng;
    Vec3 V = view.orthographic ? -1 * view.forward : view.eye - P;
    V = (1 / norm(V)) * V;
    // The face's front is the side its vertex normals point to (whatever the
    // winding); seen from behind, it is shaded from the side it is seen.
    if (dot(Ng, N) < 0) Ng = -1 * Ng;
    if (ngl > 0 && dot(Ng, V) < 0) N = -1 * N;
    ++f.pixels_hit;

    here.clear();
    if (mesh.material < b.lobes.size())
      for (const std::uint16_t s : b.lobes[mesh.material]) {
        const SceneMaterial& sm = scene.materials[s];
        double n = sm.n;
        if (tex[s]) {
          const unsigned set = b.uv[s];
          if (set >= mesh.uv.size()) {
            ++no_uv[s];
          } else {
            double u = 0, v = 0;
            for (int j = 0; j < 3; ++j) {
              u += w[j] * mesh.uv[set][2 * std::size_t{ix[j]}];
              v += w[j] * mesh.uv[set][2 * std::size_t{ix[j]} + 1];
            }
            const SceneTexture& st = *sm.texture;
            auto wrap = [](const std::string& s) {
              return s == "clamp" ? TextureWrap::clamp : s == "mirror" ? TextureWrap::mirror : TextureWrap::repeat;
            };
            const double t = tex[s]->sample(u, v, channel_index(st.channel), wrap(st.wrap_u), wrap(st.wrap_v));
            n = n_of_texel(st.texel, st.factor, t);
            if (!(n >= SceneLimits::kNMin)) {
              ++f.materials[s].texel_below_min;
              continue;
            }
            const double c = std::clamp(n, sm.n_lo, sm.n);
            if (std::abs(c - n) > 1e-9 * c) ++f.materials[s].clamped;
            n = c;
          }
        }
        here.push_back({s, n});
        ++f.materials[s].pixels;
      }

    double lit = 0;
    for (std::size_t li = 0; li < lights.size(); ++li) {
      Vec3 L;
      if (!lights[li].at(P, L)) continue;
      const double ndl = dot(N, L);
      if (!(ndl > 0)) continue;
      lit += ndl;
      const Vec3 LV = L + V;
      const double lv = norm(LV);
      if (!(lv > 1e-12)) continue;  // L opposite V: no half-vector
      const Vec3 H = (1 / lv) * LV;
      if (f.evals.size() + here.size() > FrameLimits::kEvaluationsMax)
        throw std::length_error(scene.file + ": the frame of " + asset.file + " has more than " +
                                std::to_string(FrameLimits::kEvaluationsMax) +
                                " evaluations (pixels x lights x lobes); allowed: at most that many (a smaller "
                                "[frame] width x height, or fewer lights)");
      for (const PixelLobe& pl : here) {
        f.evals.push_back({N, H, pl.n, static_cast<float>(ndl), static_cast<std::uint32_t>(p), pl.material,
                           static_cast<std::uint8_t>(li)});
        ++f.materials[pl.material].evaluations;
      }
    }
    f.diffuse[p] = static_cast<float>(lit / static_cast<double>(lights.size()));
  }
  for (std::size_t s = 0; s < scene.materials.size(); ++s) {
    if (no_uv[s])
      f.warnings.push_back("material '" + scene.materials[s].name + "': " + std::to_string(no_uv[s]) +
                           " pixels on meshes without UV set " + std::to_string(b.uv[s]) + ": they take n = " +
                           format_double(scene.materials[s].n));
    if (f.materials[s].texel_below_min)
      f.warnings.push_back("material '" + scene.materials[s].name + "': " +
                           std::to_string(f.materials[s].texel_below_min) + " pixels whose texel gives n below " +
                           format_double(SceneLimits::kNMin) + ": no lobe there");
    if (f.materials[s].clamped)
      f.warnings.push_back("material '" + scene.materials[s].name + "': " + std::to_string(f.materials[s].clamped) +
                           " pixels whose texel gives n outside [" + format_double(scene.materials[s].n_lo) + ", " +
                           format_double(scene.materials[s].n) + "]: clamped into it");
  }
  return f;
}

}  // namespace lobefx
