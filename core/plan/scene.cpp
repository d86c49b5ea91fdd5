#include "scene.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "domain.hpp"
#include "scale_fit.hpp"

namespace lobefx {

SceneError::SceneError(const std::string& file, int line, const std::string& key,
                       const std::string& value, const std::string& allowed)
    : std::runtime_error(file + ":" + std::to_string(line) + ": " + key + " = " + value + ": " +
                         allowed),
      key_(key),
      line_(line) {}

SceneError::SceneError(const std::string& file, int line, const std::string& syntax)
    : std::runtime_error(file + ":" + std::to_string(line) + ": not valid TOML: " + syntax),
      key_("(syntax)"),
      line_(line) {}

namespace {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] != b[j - 1])});
      diag = up;
    }
  }
  return row[b.size()];
}

// Reads one table, knowing its allowed keys; every error carries the place.
class Reader {
 public:
  Reader(const std::string& file, const toml::table& t, std::string prefix,
         std::vector<std::string> allowed)
      : file_(file), t_(t), prefix_(std::move(prefix)) {
    for (const auto& [key, node] : t_) {
      const std::string k(key.str());
      if (std::find(allowed.begin(), allowed.end(), k) != allowed.end()) continue;
      std::string list, best;
      std::size_t best_d = 3;  // suggest only close misspellings
      for (std::size_t i = 0; i < allowed.size(); ++i) {
        list += (i ? ", " : "") + allowed[i];
        const std::size_t d = edit_distance(k, allowed[i]);
        if (d < best_d) best_d = d, best = allowed[i];
      }
      const std::string hint = "unknown key; " +
                               (best.empty() ? "" : "did you mean '" + best + "'? ") +
                               "allowed: " + list;
      throw SceneError(file_, line_of(node), full(echo(k)), text(node), hint);
    }
  }

  const toml::node* find(const std::string& key) const { return t_.get(key); }
  int line() const { return static_cast<int>(t_.source().begin.line); }
  int line_of(const toml::node& n) const {
    const int l = static_cast<int>(n.source().begin.line);
    return l > 0 ? l : line();
  }
  std::string full(const std::string& key) const { return prefix_ + key; }

  [[noreturn]] void fail(const std::string& key, const toml::node& n,
                         const std::string& allowed) const {
    throw SceneError(file_, line_of(n), full(key), text(n), allowed);
  }
  [[noreturn]] void missing(const std::string& key, const std::string& allowed) const {
    throw SceneError(file_, line(), full(key), "(missing)", "required; " + allowed);
  }

  template <class Int>
  std::optional<Int> integer(const std::string& key, long long lo, long long hi) const {
    const toml::node* n = find(key);
    if (!n) return std::nullopt;
    const std::string allowed =
        "a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    const auto v = n->value_exact<long long>();
    if (!v || *v < lo || *v > hi) fail(key, *n, allowed);
    return static_cast<Int>(*v);
  }

  std::optional<double> number(const std::string& key, double lo, double hi,
                               bool lo_open = false) const {
    const toml::node* n = find(key);
    if (!n) return std::nullopt;
    return number_of(key, *n, lo, hi, lo_open);
  }

  double number_of(const std::string& key, const toml::node& n, double lo, double hi,
                   bool lo_open = false) const {
    const std::string allowed = "a number in " + std::string(lo_open ? "(" : "[") +
                                format_double(lo) + ", " + format_double(hi) + "]";
    std::optional<double> v;
    if (n.is_floating_point() || n.is_integer()) v = n.value<double>();
    if (!v || !std::isfinite(*v) || *v > hi || *v < lo || (lo_open && *v == lo))
      fail(key, n, allowed);
    return *v;
  }

  std::optional<std::string> string(const std::string& key) const {
    const toml::node* n = find(key);
    if (!n) return std::nullopt;
    if (!n->is_string()) fail(key, *n, "a quoted string");
    return n->value<std::string>();
  }

  std::optional<bool> boolean(const std::string& key) const {
    const toml::node* n = find(key);
    if (!n) return std::nullopt;
    if (!n->is_boolean()) fail(key, *n, "true or false");
    return n->value<bool>();
  }

  // The value as the message shows it (echo(): cut, control characters escaped).
  static std::string text(const toml::node& n) {
    std::ostringstream ss;
    if (n.is_string())
      return echo_quoted(*n.value<std::string>());
    if (n.is_table())
      ss << "{...}";
    else if (n.is_array())
      ss << *n.as_array();
    else
      n.visit([&](const auto& v) { ss << v; });
    return echo(ss.str());
  }

 private:
  const std::string& file_;
  const toml::table& t_;
  std::string prefix_;
};

const toml::table& table_at(const std::string& file, const toml::table& root,
                            const std::string& key) {
  const toml::node* n = root.get(key);
  if (!n->is_table())
    throw SceneError(file, static_cast<int>(n->source().begin.line), key, Reader::text(*n),
                     "a table [" + key + "]");
  return *n->as_table();
}

// Every key a [[material]] may have.
const std::vector<std::string> kMaterialKeys{"name",    "n",       "k",     "max_delta",    "normalise", "scale",
                                             "texture", "channel", "texel", "texel_factor", "wrap"};

SceneMaterial read_material(const std::string& file, const toml::table& t, std::size_t index,
                            Lobe kind) {
  const KindRow& row = kind_row(kind);
  const std::string lobe = row.name;
  const std::string prefix = "material[" + std::to_string(index + 1) + "].";
  Reader r(file, t, prefix, kMaterialKeys);
  SceneMaterial m;
  m.line = r.line();
  const auto name = r.string("name");
  if (!name) r.missing("name", "a quoted string naming the material");
  if (name->empty()) r.fail("name", *r.find("name"), "a non-empty string");
  // Names go into reports, CSV files and text tables: no control characters,
  // commas or quotes.
  std::string marks;
  for (const char c : SceneLimits::kNamePunctuation.substr(1)) marks += std::string(" ") + c;
  const std::string allowed_name = "a name of at most " + std::to_string(SceneLimits::kNameMax) +
                                   " characters: ASCII letters, digits, space and" + marks;
  if (name->size() > SceneLimits::kNameMax) r.fail("name", *r.find("name"), allowed_name);
  for (const char c : *name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    SceneLimits::kNamePunctuation.find(c) != std::string_view::npos;
    if (!ok) r.fail("name", *r.find("name"), allowed_name);
  }
  // Names are read, compared and printed as written: spaces alone, or a
  // space at either end, would name a material that reads like another.
  if (name->find_first_not_of(' ') == std::string::npos)
    r.fail("name", *r.find("name"), "a name that is not blank (spaces alone name nothing)");
  if (name->front() == ' ' || name->back() == ' ')
    r.fail("name", *r.find("name"),
           "a name without a leading or trailing space (it reads as \"" +
               name->substr(name->find_first_not_of(' '), name->find_last_not_of(' ') - name->find_first_not_of(' ') + 1) +
               "\")");
  m.name = *name;

  const toml::node* n = r.find("n");
  if (!n) r.missing("n", "a number, or { per_pixel = [lo, hi] }");
  constexpr double lo = SceneLimits::kNMin, hi = SceneLimits::kNMax;
  if (const toml::table* pp = n->as_table()) {
    Reader rp(file, *pp, prefix + "n.", {"per_pixel"});
    const toml::node* range = rp.find("per_pixel");
    if (!range) rp.missing("per_pixel", "[lo, hi], the range of n in the gloss map");
    const toml::array* a = range->as_array();
    if (!a || a->size() != 2) rp.fail("per_pixel", *range, "two numbers [lo, hi] with lo < hi");
    m.n_lo = rp.number_of("per_pixel[1]", *a->get(0), lo, hi);
    m.n = rp.number_of("per_pixel[2]", *a->get(1), lo, hi);
    if (!(m.n_lo < m.n)) rp.fail("per_pixel", *range, "two numbers [lo, hi] with lo < hi");
    m.per_pixel = true;
  } else {
    m.n = m.n_lo = r.number_of("n", *n, lo, hi);
  }

  if (row.datapath.cos_power) {
    // cos^n has no power k, no epicenter budget and no angle scale.
    for (const char* key : {"k", "max_delta", "scale"})
      if (const toml::node* x = r.find(key))
        r.fail(key, *x, "no " + std::string(key) + " with lobe = \"" + lobe + "\" (" + row.cos_n_note +
                            "): leave it out");
    if (m.n_lo < 2) r.fail("n", *n, "n >= 2 with lobe = \"" + lobe + "\"");
    if (row.datapath.table_lobe && m.per_pixel)
      r.fail("n", *n, "a number with lobe = \"" + lobe + "\" (one table per fixed n: no per-pixel n)");
    m.k = 1;
    m.normalise = r.boolean("normalise").value_or(true);
    return m;
  }
  const toml::node* k = r.find("k");
  if (!k) r.missing("k", "a whole number, or \"auto\" with max_delta");
  const auto max_delta = r.number("max_delta", 0, 1, true);
  if (k->is_string()) {
    if (*k->value<std::string>() != "auto") r.fail("k", *k, "a whole number, or \"auto\"");
    if (!max_delta) r.missing("max_delta", "with k = \"auto\": a number in (0, 1]");
    m.max_delta = *max_delta;
  } else {
    const std::string allowed = "a whole number in [1, " + std::to_string(SceneLimits::kKMax) +
                                "] below n (n >= " + format_double(m.n_lo) + ")";
    const auto kv = k->value_exact<long long>();
    if (!kv || *kv < 1 || *kv > SceneLimits::kKMax || *kv >= m.n_lo) r.fail("k", *k, allowed);
    m.k = static_cast<int>(*kv);
    if (max_delta) r.fail("max_delta", *r.find("max_delta"), "only with k = \"auto\"");
  }
  m.normalise = r.boolean("normalise").value_or(true);
  if (const toml::node* sc = r.find("scale")) {
    const std::string allowed = "a number in [" + format_double(kScaleMin) + ", " + format_double(kScaleMax) +
                                "], \"minimax\" or \"epicenter\"";
    if (sc->is_string()) {
      const std::string fit = *sc->value<std::string>();
      if (fit != "minimax" && fit != "epicenter") r.fail("scale", *sc, allowed);
      m.scale_fit = fit;
    } else {
      std::optional<double> v;
      if (sc->is_floating_point() || sc->is_integer()) v = sc->value<double>();
      if (!v || !std::isfinite(*v) || *v < kScaleMin || *v > kScaleMax) r.fail("scale", *sc, allowed);
      m.scale = *v;
    }
  }
  return m;
}

// A path the scene file names, resolved against its folder (an absolute one
// as it is; a scene read from a string: against the working directory).
std::string beside(const std::string& file, const std::string& p) {
  const std::filesystem::path q(p);
  if (q.is_absolute() || file.empty() || file.front() == '<') return q.lexically_normal().string();
  return (std::filesystem::path(file).parent_path() / q).lexically_normal().string();
}

// The file a key names must exist as a regular file.
void existing_file(const Reader& r, const std::string& key, const std::string& path, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(path, ec)) return;
  const bool there = std::filesystem::exists(path, ec);
  r.fail(key, *r.find(key), what + " (" + path + (there ? " is not a regular file)" : " does not exist)"));
}

std::string read_wrap(const Reader& r, const toml::node& n) {
  const std::string allowed = "\"repeat\", \"clamp\" or \"mirror\", or two of them [u, v]";
  const auto v = n.value<std::string>();
  if (!v || (*v != "repeat" && *v != "clamp" && *v != "mirror")) r.fail("wrap", n, allowed);
  return *v;
}

// A per-pixel material's texture (SceneTexture); the keys that go with it
// only with it.
void read_texture(const std::string& file, const toml::table& t, std::size_t index, bool has_asset,
                  SceneMaterial& m) {
  Reader r(file, t, "material[" + std::to_string(index + 1) + "].", kMaterialKeys);
  const auto given = r.string("texture");
  if (!given) {
    for (const char* key : {"channel", "texel", "texel_factor", "wrap"})
      if (const toml::node* x = r.find(key)) r.fail(key, *x, "only with texture = \"...\"");
    return;
  }
  if (!m.per_pixel)
    r.fail("texture", *r.find("texture"), "a texture with n = { per_pixel = [lo, hi] } only (the range its texels map into)");
  if (!has_asset)
    r.fail("texture", *r.find("texture"), "a texture with [frame] asset only (the asset's UVs sample it)");
  SceneTexture x;
  x.given = *given;
  if (given->size() > 1 && given->front() == '*' &&
      given->find_first_not_of("0123456789", 1) == std::string::npos && given->size() <= 6) {
    x.path = *given;  // the asset's embedded texture
  } else {
    if (given->empty() || given->front() == '*')
      r.fail("texture", *r.find("texture"), "a file (relative to the scene file), or \"*N\": the asset's embedded texture N");
    x.path = beside(file, *given);
    existing_file(r, "texture", x.path, "an existing image file");
  }
  if (const auto c = r.string("channel")) {
    if (c->size() != 1 || std::string_view("rgba").find((*c)[0]) == std::string_view::npos)
      r.fail("channel", *r.find("channel"), "\"r\", \"g\", \"b\" or \"a\"");
    x.channel = (*c)[0];
  }
  x.texel = r.string("texel").value_or(x.texel);
  if (x.texel != "roughness" && x.texel != "glossiness" && x.texel != "ns")
    r.fail("texel", *r.find("texel"), "\"roughness\", \"glossiness\" or \"ns\" (how a texel maps to n)");
  x.factor = r.number("texel_factor", 0, SceneLimits::kTexelFactorMax, true).value_or(x.factor);
  if (const toml::node* w = r.find("wrap")) {
    if (const toml::array* a = w->as_array()) {
      if (a->size() != 2) r.fail("wrap", *w, "two of \"repeat\", \"clamp\", \"mirror\": [u, v]");
      x.wrap_u = read_wrap(r, *a->get(0));
      x.wrap_v = read_wrap(r, *a->get(1));
    } else {
      x.wrap_u = x.wrap_v = read_wrap(r, *w);
    }
  }
  m.texture = std::move(x);
}

}  // namespace

Scene parse_scene(std::string_view text, const std::string& file) {
  toml::table root;
  try {
    root = toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    throw SceneError(file, static_cast<int>(e.source().begin.line), echo(e.description(), 160));
  }
  Scene s;
  s.file = file;
  Reader top(file, root, "", {"unit", "frame", "material"});
  const toml::table empty;
  auto noted = [&s](const toml::table& t, const std::string& section, const std::string& key,
                    const std::string& value) {
    if (!t.get(key)) s.defaults.push_back(section + "." + key + " = " + value);
  };
  {
    const toml::table& t = root.get("unit") ? table_at(file, root, "unit") : empty;
    noted(t, "unit", "output_bits", std::to_string(s.output_bits));
    noted(t, "unit", "accuracy_ulps", format_double(s.accuracy_ulps));
    noted(t, "unit", "angle", '"' + s.angle + '"');
  }
  {
    const toml::table& t = root.get("frame") ? table_at(file, root, "frame") : empty;
    noted(t, "frame", "width", std::to_string(s.width));
    noted(t, "frame", "height", std::to_string(s.height));
    noted(t, "frame", "lights", std::to_string(s.lights));
  }

  if (root.get("unit")) {
    Reader u(file, table_at(file, root, "unit"), "unit.",
             {"output_bits", "accuracy_ulps", "input_bits", "angle", "lobe", "clock_mhz", "target", "max_err_blinn"});
    s.output_bits = u.integer<int>("output_bits", SceneLimits::kOutputBitsMin,
                                   SceneLimits::kOutputBitsMax)
                        .value_or(s.output_bits);
    s.accuracy_ulps =
        u.number("accuracy_ulps", SceneLimits::kAccuracyMin, SceneLimits::kAccuracyMax)
            .value_or(s.accuracy_ulps);
    if (const double lo = SceneLimits::accuracy_min(s.output_bits); s.accuracy_ulps < lo)
      u.fail("accuracy_ulps", *u.find("accuracy_ulps"),
             "a number in [" + format_double(lo) + ", " + format_double(SceneLimits::kAccuracyMax) +
                 "] with output_bits = " + std::to_string(s.output_bits) +
                 " (0.5 ulp is the output's rounding alone; the datapath's widths, its cos and power chain at most "
                 "30 fraction bits, leave 0.5 + 2^(max(output_bits, 18) - 25) ulp)");
    s.input_bits =
        u.integer<int>("input_bits", SceneLimits::kInputBitsMin, SceneLimits::kInputBitsMax);
    s.angle = u.string("angle").value_or(s.angle);
    if (s.angle != "chord" && s.angle != "dot")
      u.fail("angle", *u.find("angle"), "\"chord\" or \"dot\"");
    if (const auto lobe = u.string("lobe")) {
      try {
        s.lobe = parse_lobe(*lobe);
      } catch (const DomainError&) {
        u.fail("lobe", *u.find("lobe"), kind_names(true));
      }
    }
    s.clock_mhz = u.number("clock_mhz", SceneLimits::kClockMhzMin, SceneLimits::kClockMhzMax);
    s.max_err_blinn = u.number("max_err_blinn", SceneLimits::kMaxErrBlinnMin, SceneLimits::kMaxErrBlinnMax, true);
    s.target = u.string("target").value_or(s.target);
    s.target_given = u.find("target") != nullptr;
    if (std::find(std::begin(SceneLimits::kTargets), std::end(SceneLimits::kTargets), s.target) ==
        std::end(SceneLimits::kTargets))
      u.fail("target", *u.find("target"), "\"asic-osu018\", \"asic-osu035\", \"asic-osu050\" or \"ice40-up5k\"");
  }
  if (root.get("frame")) {
    Reader f(file, table_at(file, root, "frame"), "frame.", {"width", "height", "lights", "asset"});
    s.width = f.integer<int>("width", 1, SceneLimits::kFrameMax).value_or(s.width);
    s.height = f.integer<int>("height", 1, SceneLimits::kFrameMax).value_or(s.height);
    s.lights = f.integer<int>("lights", 1, SceneLimits::kLightsMax).value_or(s.lights);
    if (const auto a = f.string("asset")) {
      if (a->empty()) f.fail("asset", *f.find("asset"), "a 3D asset file (glTF, OBJ or another Assimp reads)");
      s.asset_given = *a;
      s.asset = beside(file, *a);
      existing_file(f, "asset", s.asset, "an existing 3D asset file (glTF, OBJ or another Assimp reads)");
    }
  }

  const toml::node* mats = root.get("material");
  if (!mats) throw SceneError(file, 1, "material", "(missing)", "at least one [[material]]");
  const toml::array* arr = mats->as_array();
  if (!arr || !arr->is_array_of_tables() || arr->empty())
    throw SceneError(file, static_cast<int>(mats->source().begin.line), "material",
                     Reader::text(*mats), "one or more [[material]] tables");
  if (arr->size() > SceneLimits::kMaterialsMax)
    throw SceneError(file, static_cast<int>(mats->source().begin.line), "material",
                     std::to_string(arr->size()) + " materials",
                     "at most " + std::to_string(SceneLimits::kMaterialsMax));
  std::set<std::string> names;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    SceneMaterial m = read_material(file, *arr->get(i)->as_table(), i, s.lobe);
    read_texture(file, *arr->get(i)->as_table(), i, !s.asset.empty(), m);
    if (!names.insert(m.name).second)
      throw SceneError(file, m.line, "material[" + std::to_string(i + 1) + "].name",
                       '"' + echo(m.name) + '"', "a name not used by another material");
    s.materials.push_back(std::move(m));
  }
  return s;
}

Scene load_scene(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw SceneError(path, 0, "(file)", path, "a directory; allowed: a scene file (TOML)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError(path, 0, "(file)", path, "a readable scene file");
  // At most one byte past the limit: /dev/zero or a huge file stops here.
  std::string text;
  char buf[1 << 16];
  while (text.size() <= SceneLimits::kFileBytesMax) {
    const std::size_t want = std::min(sizeof buf, SceneLimits::kFileBytesMax + 1 - text.size());
    in.read(buf, static_cast<std::streamsize>(want));
    if (in.gcount() <= 0) break;
    text.append(buf, static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw SceneError(path, 0, "(file)", path, "a readable scene file (a read failed)");
  if (text.size() > SceneLimits::kFileBytesMax)
    throw SceneError(path, 0, "(file)", path,
                     "more than " + std::to_string(SceneLimits::kFileBytesMax >> 20) +
                         " MiB; allowed: a scene file of at most " +
                         std::to_string(SceneLimits::kFileBytesMax >> 20) + " MiB");
  return parse_scene(text, path);
}

std::string_view default_scene_text() {
  return R"(# lobefx built-in default scene: two glossy materials at 1080p, one light.
[unit]
output_bits = 16
accuracy_ulps = 1
angle = "chord"

[frame]
width = 1920
height = 1080
lights = 1

[[material]]
name = "lacquer"
n = 300
k = 3
normalise = true

[[material]]
name = "satin"
n = 40
k = "auto"
max_delta = 0.02
normalise = true
)";
}

Scene default_scene() { return parse_scene(default_scene_text(), "<built-in>"); }

}  // namespace lobefx
