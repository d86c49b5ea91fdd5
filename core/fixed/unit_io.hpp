#pragma once
// What goes into and comes out of the unit model, shared by its paths
// (unit_model.hpp: the spec; unit_batch.cpp, unit_avx2.hpp: the batch).
#include <array>
#include <cstddef>
#include <cstdint>

namespace lobefx {

// One sample's input codes: nx, ny, nz, hx, hy, hz, each in input_fmt().
using InputCodes = std::array<std::int64_t, 6>;

// Structure-of-arrays batch input: codes per component, a material index each.
struct InputBatch {
  const std::int32_t* nx = nullptr;
  const std::int32_t* ny = nullptr;
  const std::int32_t* nz = nullptr;
  const std::int32_t* hx = nullptr;
  const std::int32_t* hy = nullptr;
  const std::int32_t* hz = nullptr;
  const std::uint16_t* material = nullptr;
  std::size_t size = 0;
  const std::uint32_t* n = nullptr;  // per-pixel n codes (per_pixel_n units; null: 0)
};

// One evaluation: its input codes, material index and per-pixel n code
// (n_fmt(); 0 for a unit without per-pixel n).
struct UnitInput {
  InputCodes in{};
  std::uint32_t material = 0;
  std::uint32_t n = 0;
};

struct UnitOutput {
  std::int64_t y = 0;    // y_fmt()
  std::int64_t out = 0;  // out_fmt(); equals 0 when normalise is off
};

}  // namespace lobefx
