// The C ABI of lobefx_dpi.h over UnitModel: no exception crosses it (each
// becomes -1 or NULL and a message for lobefx_dpi_error()). A handle is an
// id, never a pointer: the table of open units is looked up before each use,
// so a handle that was never opened, or is closed, is refused, not followed.
#include "lobefx_dpi.h"

#include <cstdint>
#include <cstdio>
#include <exception>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "named_configs.hpp"
#include "plan.hpp"
#include "rtl_emit.hpp"
#include "tables.hpp"
#include "unit_model.hpp"

namespace {

thread_local std::string last_error;

struct Unit {
  std::unique_ptr<lobefx::UnitModel> model;
  std::string hash;
};

// The unit's hash as runtime_verilate's unit_hash() computes it: FNV-1a of
// the package (fixed table paths) and the three tables.
std::string unit_hash(const lobefx::UnitModel& m) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  auto add = [&](const std::string& s) {
    for (unsigned char c : s) h = (h ^ c) * 0x100000001b3ULL;
    h = (h ^ 0xff) * 0x100000001b3ULL;  // the same separator
  };
  add(lobefx::rtl_package_text(m, "", {"", "R", "C", "M"}));
  std::ostringstream r, c, mat;
  lobefx::write_readmemh(r, m.r_table());
  lobefx::write_readmemh(c, m.c_table());
  lobefx::write_material_readmemh(mat, m.config(), m.materials());
  add(r.str());
  add(c.str());
  add(mat.str());
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

// The open units by handle. Ids are never handed out twice, so a closed
// handle stays refused after later opens. A caller holds its unit by a
// shared_ptr, so a close on another thread cannot free it mid-call.
std::mutex units_mu;
std::unordered_map<std::uintptr_t, std::shared_ptr<const Unit>> units;
std::uintptr_t last_id = 0;

std::string show(void* h) {
  char b[32];
  std::snprintf(b, sizeof b, "%p", h);
  return b;
}

// The unit of h, or null with last_error naming the call and the handle.
std::shared_ptr<const Unit> unit(void* h, const char* call) {
  if (!h) {
    last_error = std::string(call) + ": a null handle (did lobefx_dpi_open fail?)";
    return nullptr;
  }
  bool was_issued;
  {
    std::lock_guard<std::mutex> lock(units_mu);
    if (const auto it = units.find(reinterpret_cast<std::uintptr_t>(h)); it != units.end()) return it->second;
    was_issued = reinterpret_cast<std::uintptr_t>(h) <= last_id;
  }
  last_error = std::string(call) + ": " + show(h) + " is not an open handle" +
               (was_issued ? " (closed already, or not one lobefx_dpi_open returned)"
                           : " (not one lobefx_dpi_open returned)");
  return nullptr;
}

}  // namespace

extern "C" {

void* lobefx_dpi_open(const char* what) {
  try {
    if (!what || !*what) throw std::invalid_argument("no configuration name or plan path");
    const std::string s(what);
    lobefx::UnitConfig cfg;
    bool named = false;
    for (const auto& n : lobefx::rtl_config_names()) named = named || n == s;
    cfg = named ? lobefx::rtl_config(s) : lobefx::derive_plan(lobefx::load_scene(s)).cfg;
    auto u = std::make_shared<Unit>();
    u->model = std::make_unique<lobefx::UnitModel>(cfg);
    u->hash = unit_hash(*u->model);
    std::lock_guard<std::mutex> lock(units_mu);
    const std::uintptr_t id = ++last_id;
    units.emplace(id, std::move(u));
    last_error.clear();
    return reinterpret_cast<void*>(id);
  } catch (const std::exception& e) {
    last_error = std::string("lobefx_dpi_open(") + (what ? what : "NULL") + "): " + e.what();
    return nullptr;
  }
}

int lobefx_dpi_eval(void* h, long long nx, long long ny, long long nz, long long hx, long long hy, long long hz,
                    int mat, int n, long long* y, long long* out) {
  const auto u = unit(h, "lobefx_dpi_eval");
  if (!u) return -1;
  try {
    const lobefx::UnitModel& m = *u->model;
    const lobefx::fx::Format f = m.config().input_fmt();
    const long long codes[6] = {nx, ny, nz, hx, hy, hz};
    lobefx::InputCodes in{};
    for (int i = 0; i < 6; ++i) {
      if (codes[i] < f.min_raw() || codes[i] > f.max_raw())
        throw std::invalid_argument("input code " + std::to_string(i) + " = " + std::to_string(codes[i]) +
                                    " is outside [" + std::to_string(f.min_raw()) + ", " +
                                    std::to_string(f.max_raw()) + "] (signed " + std::to_string(f.width) +
                                    "-bit codes: sign-extend the port)");
      in[static_cast<std::size_t>(i)] = codes[i];
    }
    if (mat < 0 || static_cast<std::size_t>(mat) >= m.materials().size())
      throw std::invalid_argument("material " + std::to_string(mat) + " is outside [0, " +
                                  std::to_string(m.materials().size() - 1) + "]");
    const lobefx::UnitOutput o = m.eval(in, static_cast<std::uint32_t>(mat), n);
    if (y) *y = o.y;
    if (out) *out = o.out;
    return 0;
  } catch (const std::exception& e) {
    last_error = std::string("lobefx_dpi_eval: ") + e.what();
    return -1;
  }
}

int lobefx_dpi_latency(void* h) {
  const auto u = unit(h, "lobefx_dpi_latency");
  return u ? u->model->shape().latency : -1;
}
int lobefx_dpi_input_bits(void* h) {
  const auto u = unit(h, "lobefx_dpi_input_bits");
  return u ? u->model->config().input_bits : -1;
}
int lobefx_dpi_materials(void* h) {
  const auto u = unit(h, "lobefx_dpi_materials");
  return u ? static_cast<int>(u->model->materials().size()) : -1;
}
const char* lobefx_dpi_unit_hash(void* h) {
  const auto u = unit(h, "lobefx_dpi_unit_hash");
  return u ? u->hash.c_str() : "";  // the unit's string: valid until it is closed
}

void lobefx_dpi_close(void* h) {
  if (!h) return;  // (like free)
  std::shared_ptr<const Unit> closing;  // freed outside the lock
  {
    std::lock_guard<std::mutex> lock(units_mu);
    if (const auto it = units.find(reinterpret_cast<std::uintptr_t>(h)); it != units.end()) {
      closing = std::move(it->second);
      units.erase(it);
    }
  }
  if (closing) last_error.clear();
  else unit(h, "lobefx_dpi_close");  // says why there is nothing to close
}

const char* lobefx_dpi_error(void) { return last_error.c_str(); }

}  // extern "C"
