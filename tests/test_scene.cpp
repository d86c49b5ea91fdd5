// Scene files: the examples and the built-in scene parse; every kind of bad
// file gets an error naming file, line, key, value and what is allowed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "plan.hpp"
#include "scene.hpp"

#ifndef LOBEFX_SCENE_DIR
#error "LOBEFX_SCENE_DIR must name sim/scenes"
#endif

namespace lobefx {
namespace {

const std::string kDir = LOBEFX_SCENE_DIR;

TEST(Scene, BuiltInDefault) {
  const Scene s = default_scene();
  EXPECT_EQ(s.file, "<built-in>");
  ASSERT_EQ(s.materials.size(), 2u);
  EXPECT_EQ(s.materials[0].name, "lacquer");
  EXPECT_EQ(s.materials[0].k, 3);
  EXPECT_EQ(s.materials[1].k, 0);  // auto
  EXPECT_DOUBLE_EQ(s.materials[1].max_delta, 0.02);
  EXPECT_EQ(s.width * s.height, 1920 * 1080);
}

TEST(Scene, Examples) {
  const Scene g = load_scene(kDir + "/glossy.toml");
  EXPECT_EQ(g.lights, 2);
  ASSERT_EQ(g.materials.size(), 1u);
  EXPECT_EQ(g.materials[0].line, 12);  // the [[material]] header

  const Scene m = load_scene(kDir + "/mixed.toml");
  ASSERT_EQ(m.materials.size(), 4u);
  EXPECT_FALSE(m.materials[3].normalise);
  EXPECT_EQ(m.output_bits, 14);

  const Scene p = load_scene(kDir + "/glossmap.toml");
  ASSERT_TRUE(p.materials[0].per_pixel);
  EXPECT_EQ(p.materials[0].n_lo, 8);
  EXPECT_EQ(p.materials[0].n, 512);

  const Scene x = load_scene(kDir + "/extreme.toml");
  EXPECT_EQ(x.materials[0].n, 40000);
}

struct Bad {
  const char* text;
  int line;
  const char* key;
  const char* message;  // a piece the message must contain
};

class BadScene : public testing::TestWithParam<Bad> {};

TEST_P(BadScene, NamesTheProblem) {
  const Bad& b = GetParam();
  try {
    parse_scene(b.text, "bad.toml");
    FAIL() << "accepted: " << b.text;
  } catch (const SceneError& e) {
    EXPECT_EQ(e.line(), b.line) << e.what();
    EXPECT_EQ(e.key(), b.key) << e.what();
    EXPECT_NE(std::string(e.what()).find(b.message), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("bad.toml:", 0), 0u) << e.what();
  }
}

constexpr const char* kMat = "\n[[material]]\nname = \"m\"\nn = 100\nk = 2\n";

INSTANTIATE_TEST_SUITE_P(
    EveryKind, BadScene,
    testing::Values(
        Bad{"[unit\n", 1, "(syntax)", "bad.toml:1: not valid TOML: "},
        Bad{"[unit]\nouput_bits = 16\n", 2, "unit.ouput_bits", "did you mean 'output_bits'?"},
        Bad{"[unti]\n", 1, "unti", "did you mean 'unit'?"},
        Bad{"[unit]\ncolour = 1\n", 2, "unit.colour", "unknown key; allowed: output_bits, accuracy_ulps"},
        Bad{"[unit]\noutput_bits = 40\n", 2, "unit.output_bits",
            "40: a whole number in [8, 24]"},
        // Below 8 output bits no unit can be sized: the scene says so, with the line.
        Bad{"[unit]\noutput_bits = 7\n", 2, "unit.output_bits", "7: a whole number in [8, 24]"},
        Bad{"[unit]\noutput_bits = 16.5\n", 2, "unit.output_bits", "a whole number"},
        Bad{"[unit]\noutput_bits = \"16\"\n", 2, "unit.output_bits", "a whole number"},
        Bad{"[unit]\naccuracy_ulps = 0\n", 2, "unit.accuracy_ulps", "a number in [0.5, 1e+06]"},
        Bad{"[unit]\naccuracy_ulps = nan\n", 2, "unit.accuracy_ulps", "a number in"},
        Bad{"[unit]\ninput_bits = 4\n", 2, "unit.input_bits", "[8, 30]"},
        Bad{"[unit]\nangle = \"acos\"\n", 2, "unit.angle", "\"chord\" or \"dot\""},
        Bad{"unit = 3\n", 1, "unit", "a table [unit]"},
        Bad{"[frame]\nwidth = 0\n", 2, "frame.width", "[1, 16384]"},
        Bad{"[frame]\nlights = 1000\n", 2, "frame.lights", "[1, 64]"},
        Bad{"[frame]\nwidht = 10\n", 2, "frame.widht", "did you mean 'width'?"},
        Bad{"[unit]\n", 1, "material", "at least one [[material]]"},
        Bad{"material = 5\n", 1, "material", "one or more [[material]] tables"},
        Bad{"[[material]]\nn = 100\nk = 2\n", 1, "material[1].name", "required"},
        Bad{"[[material]]\nname = \"\"\nn = 100\nk = 2\n", 2, "material[1].name", "non-empty"},
        Bad{"[[material]]\nname = \"m\"\nk = 2\n", 1, "material[1].n", "required"},
        Bad{"[[material]]\nname = \"m\"\nn = 1\nk = 1\n", 3, "material[1].n",
            "a number in [1.5, 1e+06]"},
        Bad{"[[material]]\nname = \"m\"\nn = inf\nk = 1\n", 3, "material[1].n", "a number in"},
        Bad{"[[material]]\nname = \"m\"\nn = 2e6\nk = 1\n", 3, "material[1].n", "1e+06"},
        Bad{"[[material]]\nname = \"m\"\nn = \"shiny\"\nk = 1\n", 3, "material[1].n",
            "a number in"},
        Bad{"[[material]]\nname = \"m\"\nn = 100\n", 1, "material[1].k", "required"},
        Bad{"[[material]]\nname = \"m\"\nn = 100\nk = 0\n", 4, "material[1].k",
            "a whole number in [1, 15] below n"},
        Bad{"[[material]]\nname = \"m\"\nn = 5\nk = 5\n", 4, "material[1].k", "below n (n >= 5)"},
        Bad{"[[material]]\nname = \"m\"\nn = 100\nk = 2.5\n", 4, "material[1].k", "whole number"},
        Bad{"[[material]]\nname = \"m\"\nn = 100\nk = \"best\"\n", 4, "material[1].k",
            "or \"auto\""},
        Bad{"[[material]]\nname = \"m\"\nn = 100\nk = \"auto\"\n", 1, "material[1].max_delta",
            "required"},
        Bad{"[[material]]\nname = \"m\"\nn = 100\nk = \"auto\"\nmax_delta = 0\n", 5,
            "material[1].max_delta", "(0, 1]"},
        Bad{"[[material]]\nname = \"m\"\nn = 100\nk = 2\nmax_delta = 0.1\n", 5,
            "material[1].max_delta", "only with k = \"auto\""},
        Bad{"[[material]]\nname = \"m\"\nn = 100\nk = 2\nnormalise = 1\n", 5,
            "material[1].normalise", "true or false"},
        Bad{"[[material]]\nname = \"m\"\nn = 100\nk = 2\nnormalize = true\n", 5,
            "material[1].normalize", "did you mean 'normalise'?"},
        Bad{"[[material]]\nname = \"m\"\nn = { per_pixel = [600, 8] }\nk = 2\n", 3,
            "material[1].n.per_pixel", "lo < hi"},
        Bad{"[[material]]\nname = \"m\"\nn = { per_pixel = [8] }\nk = 2\n", 3,
            "material[1].n.per_pixel", "two numbers"},
        Bad{"[[material]]\nname = \"m\"\nn = { per_pixel = [1, 8] }\nk = 2\n", 3,
            "material[1].n.per_pixel[1]", "[1.5, 1e+06]"},
        Bad{"[[material]]\nname = \"m\"\nn = { perpixel = [1, 8] }\nk = 2\n", 3,
            "material[1].n.perpixel", "did you mean 'per_pixel'?"},
        Bad{"[[material]]\nname = \"m\"\nn = { per_pixel = [8, 512] }\nk = 8\n", 4,
            "material[1].k", "below n (n >= 8)"},
        Bad{"[[material]]\nname = \"m\"\nn = 100\nk = 2\n[[material]]\nname = \"m\"\nn = 9\n"
            "k = 1\n",
            5, "material[2].name", "not used by another material"},
        // The plan searches input_bits up to 30: the scene allows no more.
        Bad{"[unit]\ninput_bits = 31\n", 2, "unit.input_bits", "31: a whole number in [8, 30]"},
        Bad{"[[material]]\nname = \"a\\u0007b\"\nn = 100\nk = 2\n", 2, "material[1].name",
            "\"a\\x07b\": a name of at most 64 characters: ASCII letters, digits, space and _ - . + ( )"},
        Bad{"[[material]]\nname = \"a\\nb\"\nn = 100\nk = 2\n", 2, "material[1].name", "a\\x0ab"},
        Bad{"[[material]]\nname = \"a,b\"\nn = 100\nk = 2\n", 2, "material[1].name", "ASCII letters"},
        Bad{"[[material]]\nname = \"a\\\"b\"\nn = 100\nk = 2\n", 2, "material[1].name", "ASCII letters"},
        Bad{"[[material]]\nname = \"\xC3\xA9mail\"\nn = 100\nk = 2\n", 2, "material[1].name",
            "\\xc3\\xa9mail"},
        Bad{"[[material]]\nname = \"xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx\"\n"
            "n = 100\nk = 2\n",
            2, "material[1].name", "at most 64 characters"},
        Bad{"", 1, "material", "at least one [[material]]"},
        Bad{"[[material]]\nname = \"m\"\nn = 100\nk = 9223372036854775808\n", 4, "(syntax)",
            "not valid TOML"},
        Bad{"[[material]]\nname = \"m\"\nn = 100\nk = 2147483648\n", 4, "material[1].k",
            "2147483648: a whole number in [1, 15]"},
        Bad{"[[material]]\nname = \"m\"\nn = 100\nk = 2\nscale = 2.5\n", 5, "material[1].scale",
            "2.5: a number in [0.3, 2], \"minimax\" or \"epicenter\""},
        Bad{"[[material]]\nname = \"m\"\nn = 100\nk = 2\nscale = nan\n", 5, "material[1].scale",
            "a number in [0.3, 2]"},
        Bad{"[[material]]\nname = \"m\"\nn = 100\nk = 2\nscale = \"best\"\n", 5, "material[1].scale",
            "\"minimax\" or \"epicenter\""},
        Bad{"[[material]]\nname = \"m\"\nn = 100\nk = 2\nscale = true\n", 5, "material[1].scale",
            "a number in"},
        Bad{"[[material]]\nname = \"m\"\nn = 100\nk = 2\nsclae = 1\n", 5, "material[1].sclae",
            "did you mean 'scale'?"},
        // A blank name, or one with a space at an end, reads like another.
        Bad{"[[material]]\nname = \" \"\nn = 100\nk = 2\n", 2, "material[1].name",
            "\" \": a name that is not blank"},
        Bad{"[[material]]\nname = \"   \"\nn = 100\nk = 2\n", 2, "material[1].name", "not blank"},
        Bad{"[[material]]\nname = \"a\"\nn = 100\nk = 2\n[[material]]\nname = \"a \"\nn = 9\nk = 1\n", 6,
            "material[2].name", "\"a \": a name without a leading or trailing space (it reads as \"a\")"},
        Bad{"[[material]]\nname = \" lacquer\"\nn = 100\nk = 2\n", 2, "material[1].name",
            "without a leading or trailing space (it reads as \"lacquer\")"},
        // 0.5 ulp is the rounding alone: the least accuracy the widths reach
        // grows with the output (either key first).
        Bad{"[unit]\noutput_bits = 24\naccuracy_ulps = 0.5\n", 3, "unit.accuracy_ulps",
            "0.5: a number in [1, 1e+06] with output_bits = 24 (0.5 ulp is the output's rounding alone"},
        Bad{"[unit]\naccuracy_ulps = 0.9\noutput_bits = 24\n", 2, "unit.accuracy_ulps", "[1, 1e+06] with output_bits = 24"},
        Bad{"[unit]\naccuracy_ulps = 0.5\n", 2, "unit.accuracy_ulps", "[0.5078125, 1e+06] with output_bits = 16"}),
    [](const testing::TestParamInfo<Bad>& info) { return "case" + std::to_string(info.index); });

TEST(Scene, ScaleIsANumberOrAFit) {
  const Scene s = parse_scene(std::string(kMat) + "scale = 0.8\n" +
                                  "\n[[material]]\nname = \"x\"\nn = 100\nk = 2\nscale = \"minimax\"\n" +
                                  "\n[[material]]\nname = \"e\"\nn = 100\nk = 2\nscale = \"epicenter\"\n" +
                                  "\n[[material]]\nname = \"p\"\nn = 100\nk = 2\n",
                              "s.toml");
  ASSERT_EQ(s.materials.size(), 4u);
  EXPECT_EQ(s.materials[0].scale, 0.8);
  EXPECT_EQ(s.materials[0].scale_fit, "");
  EXPECT_EQ(s.materials[1].scale_fit, "minimax");
  EXPECT_EQ(s.materials[2].scale_fit, "epicenter");
  EXPECT_EQ(s.materials[3].scale, 0.95);  // the paper's a unless given
  EXPECT_EQ(s.materials[3].scale_fit, "");
}

TEST(Scene, MissingFile) {
  try {
    load_scene("/nonexistent/scene.toml");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scene.toml"), std::string::npos);
  }
}

TEST(Scene, DefaultsFillMissingTables) {
  const Scene s = parse_scene(kMat);
  EXPECT_EQ(s.output_bits, 16);
  EXPECT_EQ(s.angle, "chord");
  EXPECT_FALSE(s.input_bits.has_value());
  EXPECT_TRUE(s.materials[0].normalise);
}

// Each [unit] and [frame] key left out is recorded with the default taken.
TEST(Scene, DefaultsTakenAreRecorded) {
  const std::vector<std::string> all = {"unit.output_bits = 16", "unit.accuracy_ulps = 1",
                                        "unit.angle = \"chord\"", "frame.width = 1920",
                                        "frame.height = 1080", "frame.lights = 1"};
  EXPECT_EQ(parse_scene(kMat).defaults, all);
  const Scene some = parse_scene(std::string("[unit]\noutput_bits = 12\nangle = \"dot\"\n[frame]\nlights = 2\n") + kMat);
  EXPECT_EQ(some.defaults, (std::vector<std::string>{"unit.accuracy_ulps = 1", "frame.width = 1920",
                                                     "frame.height = 1080"}));
  EXPECT_TRUE(default_scene().defaults.empty());
  EXPECT_TRUE(load_scene(kDir + "/glossy.toml").defaults.empty());
}

// The scene's ranges are the plan's: both ends of input_bits plan, at the
// smallest output_bits.
TEST(Scene, WidthRangesAreThePlans) {
  for (const char* bits : {"8", "30"}) {
    const Scene s = parse_scene(std::string("[unit]\noutput_bits = 8\naccuracy_ulps = 4\ninput_bits = ") +
                                bits + kMat);
    const Plan p = derive_plan(s, {32, 1});
    EXPECT_EQ(p.cfg.input_bits, std::stoi(bits));
  }
}

TEST(Scene, NamesWithTheAllowedCharacters) {
  const Scene s = parse_scene("[[material]]\nname = \"Worn paint_2 (v1.5-b+)\"\nn = 100\nk = 2\n");
  EXPECT_EQ(s.materials[0].name, "Worn paint_2 (v1.5-b+)");
}

// A value of a million characters is cut in the message, with its length
// (the string's, not counting the quotes the message puts around it).
TEST(Scene, LongValuesAreCut) {
  for (const std::string& text :
       {"[unit]\nangle = \"" + std::string(1000000, 'x') + "\"\n" + kMat,
        "[[material]]\nname = \"" + std::string(1000000, 'x') + "\"\nn = 100\nk = 2\n"}) {
    try {
      parse_scene(text, "long.toml");
      FAIL();
    } catch (const SceneError& e) {
      EXPECT_LT(std::string(e.what()).size(), 300u);
      EXPECT_NE(std::string(e.what()).find("\"... (1000000 characters, first 64 shown)"), std::string::npos)
          << e.what();
    }
  }
  // An unknown key of a million characters too.
  try {
    parse_scene("[unit]\n" + std::string(1000000, 'k') + " = 1\n", "long.toml");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_LT(std::string(e.what()).size(), 400u);
    EXPECT_NE(std::string(e.what()).find("... (1000000 characters, first 64 shown) = 1: unknown key"),
              std::string::npos)
        << e.what();
  }
}

TEST(Scene, NulByteIsASyntaxError) {
  const std::string text = std::string("[[material]]\nname = \"m\"") + '\0' + "\nn = 100\nk = 2\n";
  try {
    parse_scene(text, "nul.toml");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.key(), "(syntax)");
    EXPECT_EQ(e.line(), 2);
  }
}

TEST(Scene, ByteOrderMarkIsAccepted) {
  EXPECT_EQ(parse_scene(std::string("\xEF\xBB\xBF") + kMat).materials.size(), 1u);
}

std::string load_error(const std::string& path) {
  try {
    load_scene(path);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "(no error)";
}

// A scene file is read up to 16 MiB and no further; a directory says so.
TEST(Scene, FileReadIsBounded) {
  EXPECT_EQ(load_error("/dev/zero"),
            "/dev/zero:0: (file) = /dev/zero: more than 16 MiB; allowed: a scene file of at most 16 MiB");
  const auto dir = std::filesystem::temp_directory_path() / "lobefx_scene_dir";
  std::filesystem::create_directories(dir);
  EXPECT_EQ(load_error(dir.string()),
            dir.string() + ":0: (file) = " + dir.string() + ": a directory; allowed: a scene file (TOML)");
  const auto big = dir / "big.toml";
  {
    std::ofstream f(big, std::ios::binary);
    f << kMat << std::string((16 << 20) - std::string(kMat).size(), '\n');
  }
  EXPECT_EQ(load_scene(big.string()).materials.size(), 1u);  // 16 MiB exactly
  std::ofstream(big, std::ios::app) << "\n";
  EXPECT_NE(load_error(big.string()).find("more than 16 MiB"), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace lobefx
