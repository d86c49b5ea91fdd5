// The unit kinds' registry: every kind has its row, descriptor, stage list
// and candidate row, names round-trip, and no code outside the registry
// names a kind's enumerator or asks a configuration which kind it is.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "domain.hpp"
#include "kind_plan.hpp"
#include "kind_report.hpp"
#include "plan.hpp"
#include "tables.hpp"
#include "unit_config.hpp"
#include "unit_kind.hpp"

namespace fs = std::filesystem;
using namespace lobefx;

TEST(UnitKind, NamesRoundTripAndAreDistinct) {
  std::set<std::string> names;
  for (const Lobe l : all_kinds()) {
    EXPECT_EQ(parse_lobe(name(l)), l);
    EXPECT_TRUE(names.insert(name(l)).second) << name(l);
  }
  EXPECT_EQ(names.size(), static_cast<std::size_t>(kKindCount));
  // "a, b or c": every name once, " or " before the last; except leaves one out.
  const std::string all = kind_names();
  for (const Lobe l : all_kinds()) {
    EXPECT_NE(all.find(name(l)), std::string::npos) << all;
    EXPECT_EQ(kind_names(true, l).find(std::string("\"") + name(l) + "\""), std::string::npos);
  }
  if (kKindCount > 1) {
    EXPECT_NE(all.rfind(std::string(" or ") + name(all_kinds().back())), std::string::npos) << all;
  }
}

TEST(UnitKind, AnUnknownNameIsRefusedWithTheList) {
  try {
    parse_lobe("phong");
    FAIL() << "phong parsed";
  } catch (const DomainError& e) {
    const std::string m = e.what();
    for (const Lobe l : all_kinds()) EXPECT_NE(m.find(name(l)), std::string::npos) << m;
    EXPECT_NE(m.find("phong"), std::string::npos) << m;
  }
}

// Each kind's unit builds: its descriptor's tables fill the two slots, its
// w cut is positive, its stage list and candidate row exist.
TEST(UnitKind, EveryKindHasItsParts) {
  for (const Lobe l : all_kinds()) {
    SCOPED_TRACE(name(l));
    UnitConfig c = default_config();
    c.lobe = l;
    if (datapath_of(l).cos_power) {
      c.k_max = 1;
      for (auto& m : c.materials) m.k = 1;
    }
    if (datapath_of(l).table_lobe) c.r_addr_bits = 6;
    c.validate();
    EXPECT_EQ(&c.kind(), &unit_kind(l));
    EXPECT_FALSE(make_r_table(c).entries.empty());
    EXPECT_FALSE(make_c_table(c).entries.empty());
    EXPECT_GT(w_cut_code(c), 0);
    Plan p;
    p.cfg = c;
    const auto stages = kind_stages(l, {p, AngleMode::chord, c.k_max, true, 0});
    EXPECT_GE(stages.size(), 4u);
    // The paper's kind alone has an angle scale, and no candidate row of its own.
    EXPECT_EQ(kind_candidate(l).unit == nullptr, !datapath_of(l).cos_power);
    // The describe line names the kind where there is one.
    if (*kind_row(l).describe) {
      EXPECT_NE(c.describe().find(kind_row(l).describe), std::string::npos);
    }
  }
}

// The rule the registry exists for: outside core/fixed/unit_kind.{hpp,cpp},
// no source of the library or the command line branches on a kind's
// enumerator or asks a configuration whether it is one kind or another.
TEST(UnitKind, NoCodeOutsideTheRegistryBranchesOnAKind) {
  const fs::path root = fs::path(LOBEFX_SCENE_DIR).parent_path().parent_path();
  std::string names;
  for (const Lobe l : all_kinds()) names += std::string(names.empty() ? "" : "|") + name(l);
  // A comparison with an enumerator, a case label, or cfg.blinn()-style
  // questions (a default, "Lobe lobe = Lobe::fmod", is no branch).
  const std::regex enumerator("(==|!=)\\s*Lobe::(" + names + ")\\b|Lobe::(" + names +
                              ")\\s*(==|!=)|case\\s+Lobe::|\\.(" + names + ")\\(\\)");
  int scanned = 0;
  for (const char* dir : {"core", "sim"})
    for (const auto& e : fs::recursive_directory_iterator(root / dir)) {
      const std::string ext = e.path().extension().string();
      if (!e.is_regular_file() || (ext != ".cpp" && ext != ".hpp")) continue;
      const std::string file = e.path().filename().string();
      if (file == "unit_kind.hpp" || file == "unit_kind.cpp") continue;
      std::ifstream in(e.path());
      std::string line;
      int n = 0;
      while (std::getline(in, line)) {
        ++n;
        EXPECT_FALSE(std::regex_search(line, enumerator)) << e.path().string() << ":" << n << ": " << line;
      }
      ++scanned;
    }
  EXPECT_GT(scanned, 100);  // the tree was found
}
