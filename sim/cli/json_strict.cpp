#include "json_strict.hpp"

#include <set>
#include <vector>

namespace lobefx::cli {

nlohmann::ordered_json parse_json_strict(const std::string& text) {
  using J = nlohmann::ordered_json;
  // The open objects and arrays, outermost first: an object's keys so far
  // and its current key, an array's current element.
  struct Open {
    bool object;
    std::set<std::string> keys;
    std::string key;
    std::size_t index = 0;
  };
  std::vector<Open> open;
  auto path = [&open] {
    std::string p;
    for (const auto& o : open)
      p += o.object ? (p.empty() ? "" : ".") + o.key : "[" + std::to_string(o.index) + "]";
    return p;
  };
  auto value_done = [&open] {
    if (!open.empty() && !open.back().object) ++open.back().index;
  };
  auto check = [&](int, J::parse_event_t event, J& parsed) {
    switch (event) {
      case J::parse_event_t::object_start: open.push_back({true, {}, {}}); break;
      case J::parse_event_t::array_start: open.push_back({false, {}, {}}); break;
      case J::parse_event_t::key:
        open.back().key = parsed.get<std::string>();
        if (!open.back().keys.insert(open.back().key).second)
          throw DuplicateKeyError("the key \"" + path() + "\" appears twice in one object");
        break;
      case J::parse_event_t::object_end:
      case J::parse_event_t::array_end:
        open.pop_back();
        value_done();
        break;
      case J::parse_event_t::value: value_done(); break;
    }
    return true;
  };
  return J::parse(text, check);
}

}  // namespace lobefx::cli
