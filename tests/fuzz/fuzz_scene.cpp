// libFuzzer target for the scene parser: any input either parses or raises a
// SceneError; anything else (another exception, a crash, a sanitizer report)
// is a bug. CI runs it for a bounded time (bootstrap.sh fuzz).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const lobefx::Scene s = lobefx::parse_scene(text, "fuzz.toml");
    // A parsed scene must hold what the parser promises.
    if (s.materials.empty()) __builtin_trap();
    for (const auto& m : s.materials)
      if (m.name.empty() || !(m.n_lo <= m.n) || (m.k == 0 && !(m.max_delta > 0))) __builtin_trap();
  } catch (const lobefx::SceneError&) {
  }
  return 0;
}
