#include "frame_trace.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

namespace lobefx {

struct FrameTracer::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::string error;  // the device's last error message
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
  void check(const char* what) const {
    const RTCError e = rtcGetDeviceError(device);
    if (e != RTC_ERROR_NONE)
      throw std::runtime_error(std::string("Embree: ") + what + ": " + (error.empty() ? "error " + std::to_string(e) : error));
  }
};

namespace {
void on_error(void* user, RTCError, const char* msg) { static_cast<FrameTracer::Impl*>(user)->error = msg ? msg : ""; }
}  // namespace

FrameTracer::FrameTracer(const LoadedAsset& asset) : impl_(std::make_unique<Impl>()) {
  impl_->device = rtcNewDevice("threads=1");
  if (!impl_->device) throw std::runtime_error("Embree: cannot create a device (error " + std::to_string(rtcGetDeviceError(nullptr)) + ")");
  rtcSetDeviceErrorFunction(impl_->device, on_error, impl_.get());
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
  for (std::size_t i = 0; i < asset.meshes.size(); ++i) {
    const AssetMesh& m = asset.meshes[i];
    RTCGeometry g = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vb = static_cast<float*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), m.vertices()));
    auto* ib = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), m.triangles()));
    impl_->check("geometry buffers");
    std::memcpy(vb, m.position.data(), m.position.size() * sizeof(float));
    std::memcpy(ib, m.index.data(), m.index.size() * sizeof(unsigned));
    rtcCommitGeometry(g);
    rtcAttachGeometryByID(impl_->scene, g, static_cast<unsigned>(i));
    rtcReleaseGeometry(g);
    impl_->check("geometry");
  }
  rtcCommitScene(impl_->scene);
  impl_->check("building the BVH");
}

FrameTracer::~FrameTracer() = default;

std::vector<FrameHit> FrameTracer::trace(const FrameView& view, Rays rays) const {
  const int W = view.width, H = view.height;
  std::vector<FrameHit> hits(static_cast<std::size_t>(W) * H);
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  // The screen offsets of each column and row (FrameView::ray's sx and sy,
  // times tan(yfov / 2) or the half height).
  const double aspect = static_cast<double>(W) / H;
  const double scale = view.orthographic ? view.half_height : view.tan_half_y;
  std::vector<float> cx(static_cast<std::size_t>(W)), cy(static_cast<std::size_t>(H));
  for (int x = 0; x < W; ++x) cx[x] = static_cast<float>(scale * (2 * (x + 0.5) / W - 1) * aspect);
  for (int y = 0; y < H; ++y) cy[y] = static_cast<float>(scale * (1 - 2 * (y + 0.5) / H));
  const float F[3] = {float(view.forward.x), float(view.forward.y), float(view.forward.z)};
  const float R[3] = {float(view.right.x), float(view.right.y), float(view.right.z)};
  const float U[3] = {float(view.up.x), float(view.up.y), float(view.up.z)};
  const float E[3] = {float(view.eye.x), float(view.eye.y), float(view.eye.z)};
  if (rays == Rays::single) {
    RTCRayHit r{};
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const float sx = cx[x], sy = cy[y];
        for (int j = 0; j < 3; ++j) {
          const float o = view.orthographic ? E[j] + sx * R[j] + sy * U[j] : E[j];
          const float d = view.orthographic ? F[j] : F[j] + sx * R[j] + sy * U[j];
          (j == 0 ? r.ray.org_x : j == 1 ? r.ray.org_y : r.ray.org_z) = o;
          (j == 0 ? r.ray.dir_x : j == 1 ? r.ray.dir_y : r.ray.dir_z) = d;
        }
        r.ray.tnear = 0, r.ray.tfar = std::numeric_limits<float>::infinity(), r.ray.mask = 0xffffffffu;
        r.ray.flags = 0, r.ray.time = 0;
        r.hit.geomID = RTC_INVALID_GEOMETRY_ID, r.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(impl_->scene, &ctx, &r);
        if (r.hit.geomID != RTC_INVALID_GEOMETRY_ID)
          hits[static_cast<std::size_t>(y) * W + x] = {r.hit.geomID, r.hit.primID, r.hit.u, r.hit.v};
      }
    return hits;
  }
  constexpr int kT = 4, kN = kT * kT;
  alignas(64) RTCRayHit16 rh;
  alignas(64) int valid[kN];
  const float inf = std::numeric_limits<float>::infinity();
  for (int k = 0; k < kN; ++k) {
    rh.ray.tnear[k] = 0, rh.ray.time[k] = 0, rh.ray.mask[k] = 0xffffffffu;
    rh.ray.id[k] = static_cast<unsigned>(k), rh.ray.flags[k] = 0;
  }
  for (int ty = 0; ty < H; ty += kT)
    for (int tx = 0; tx < W; tx += kT) {
      for (int k = 0; k < kN; ++k) {
        const int px = std::min(tx + k % kT, W - 1), py = std::min(ty + k / kT, H - 1);
        valid[k] = tx + k % kT < W && ty + k / kT < H ? -1 : 0;
        const float sx = cx[px], sy = cy[py];
        if (view.orthographic) {
          rh.ray.org_x[k] = E[0] + sx * R[0] + sy * U[0], rh.ray.org_y[k] = E[1] + sx * R[1] + sy * U[1],
          rh.ray.org_z[k] = E[2] + sx * R[2] + sy * U[2];
          rh.ray.dir_x[k] = F[0], rh.ray.dir_y[k] = F[1], rh.ray.dir_z[k] = F[2];
        } else {
          rh.ray.org_x[k] = E[0], rh.ray.org_y[k] = E[1], rh.ray.org_z[k] = E[2];
          rh.ray.dir_x[k] = F[0] + sx * R[0] + sy * U[0], rh.ray.dir_y[k] = F[1] + sx * R[1] + sy * U[1],
          rh.ray.dir_z[k] = F[2] + sx * R[2] + sy * U[2];
        }
        rh.ray.tfar[k] = inf;
        rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
      }
      rtcIntersect16(valid, impl_->scene, &ctx, &rh);
      for (int k = 0; k < kN; ++k) {
        if (!valid[k] || rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) continue;
        hits[static_cast<std::size_t>(ty + k / kT) * W + tx + k % kT] = {rh.hit.geomID[k], rh.hit.primID[k],
                                                                         rh.hit.u[k], rh.hit.v[k]};
      }
    }
  return hits;
}

}  // namespace lobefx
