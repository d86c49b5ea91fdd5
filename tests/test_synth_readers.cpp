// What the gate-level and power flows read of a liberty file
// (sim/synth/liberty.*) and of Yosys's mapped netlist (sim/synth/cell_netlist.*):
// the values they take, and errors that name the file and the line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "cell_netlist.hpp"
#include "liberty.hpp"

namespace lobefx::synth {
namespace {

namespace fs = std::filesystem;

std::string write_file(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("lobefx_test_readers_" + name);
  std::ofstream(p) << text;
  return p.string();
}

// The message of what f throws as std::runtime_error ("" when nothing is thrown).
template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

const std::string kLibHead =
    "library (tiny) {\n"          // 1
    "  /* units\n"                // 2
    "     of the library */\n"    // 3
    "  voltage_unit : \"1V\" ;\n"  // 4
    "  nom_voltage : 1.8 ;\n"     // 5
    "  capacitive_load_unit (1, ff) ;\n";  // 6

TEST(LibertyReader, TakesCellsPinsAndUnits) {
  const auto file = write_file("good.lib", kLibHead +
                                               "  cell (NAND2X1) {\n"  // 7
                                               "    area : 32 ;\n"
                                               "    cell_leakage_power : 0.25 ;\n"
                                               "    pin (A, B) { direction : input ; capacitance : 2.5 ; }\n"
                                               "    pin (Y) { direction : output ; \\\n"
                                               "      function : \"(!(A B))\" ;\n"
                                               "      internal_power () { related_pin : \"A\" ; } }\n"
                                               "  }\n"
                                               "  cell (DFFPOSX1) { ff (P, N) { next_state : \"D\" ; }\n"
                                               "    pin (CLK) { direction : input ; clock : true ; rise_capacitance : 4 ; } }\n"
                                               "}\n");
  const Liberty lib = read_liberty(file);
  EXPECT_EQ(lib.name, "tiny");
  EXPECT_DOUBLE_EQ(lib.nom_voltage, 1.8);
  EXPECT_DOUBLE_EQ(lib.capacitance_unit_pf, 1e-3);
  const LibertyCell& nand = lib.cell("NAND2X1");
  EXPECT_DOUBLE_EQ(nand.area, 32);
  EXPECT_DOUBLE_EQ(nand.leakage, 0.25);
  EXPECT_FALSE(nand.sequential);
  ASSERT_EQ(nand.pins.size(), 3u);
  EXPECT_DOUBLE_EQ(nand.pins.at("B").capacitance, 2.5);
  EXPECT_DOUBLE_EQ(nand.pins.at("B").rise_capacitance, 2.5);  // capacitance when no rise_capacitance
  EXPECT_EQ(nand.pins.at("Y").function, "(!(A B))");
  EXPECT_TRUE(nand.pins.at("Y").internal_power);
  EXPECT_EQ(nand.outputs(), std::vector<std::string>{"Y"});
  const LibertyCell& ff = lib.cell("DFFPOSX1");
  EXPECT_TRUE(ff.sequential);
  EXPECT_TRUE(ff.pins.at("CLK").clock);
  EXPECT_DOUBLE_EQ(ff.pins.at("CLK").rise_capacitance, 4);
  EXPECT_NE(error_of([&] { (void)lib.cell("XOR9"); }).find("no cell XOR9"), std::string::npos);
}

TEST(LibertyReader, ErrorsNameTheFileAndLine) {
  struct Case {
    const char* name;
    std::string text, want;
  };
  const Case cases[] = {
      {"comment.lib", kLibHead + "  cell (A) {\n  /* never closed\n}\n", ":8: liberty syntax: unterminated comment"},
      // a continuation's newline is counted: the comment opens on line 9
      {"cont.lib", kLibHead + "  cell (A) { \\\n  area : 1 ; \\\n  /* open\n", ":9: liberty syntax: unterminated comment"},
      // a value's error names its group's line
      {"area.lib", kLibHead + "  cell (INVX1) {\n  area : big ; }\n}\n", ":7: INVX1 area: not a number: 'big'"},
      {"string.lib", kLibHead + "  cell (A) { pin (Y) { function : \"(!A) ; } }\n}\n",
       ":7: liberty syntax: unterminated string"},
      {"group.lib", kLibHead + "  cell (A) { area : 1 ;\n", ": liberty syntax: unterminated group cell (from line 7)"},
      {"cap.lib", "library (x) {\n  capacitive_load_unit (1, nf) ;\n  cell (A) { }\n}\n",
       ":2: capacitive_load_unit nf: allowed pf or ff"},
      {"nocap.lib", "library (x) {\n  cell (A) { }\n}\n", ": no capacitive_load_unit (1, pf) in the library group"},
      {"volt.lib", "library (x) {\n  voltage_unit : \"1mV\" ;\n}\n", ": voltage_unit 1mV: only 1V is read"},
      {"nocell.lib", "library (x) {\n  capacitive_load_unit (1, pf) ;\n}\n", ": no cell groups in the library"},
      {"head.lib", "cell (A) { }\n", ":1: liberty syntax: expected 'library (NAME) {'"},
      {"inf.lib", kLibHead + "  cell (A) { area : inf ; }\n}\n", ":7: A area: not a number: 'inf'"},
  };
  for (const auto& c : cases) {
    const auto file = write_file(c.name, c.text);
    const std::string e = error_of([&] { (void)read_liberty(file); });
    EXPECT_NE(e.find(file), std::string::npos) << c.name << ": " << e;
    EXPECT_NE(e.find(c.want), std::string::npos) << c.name << ": " << e;
  }
  EXPECT_NE(error_of([] { (void)read_liberty("/nonexistent/x.lib"); }).find("cannot read the liberty file /nonexistent/x.lib"),
            std::string::npos);
}

TEST(CellNetlistReader, ExpandsTheHierarchyIntoLeafCells) {
  const auto file = write_file("good.v",
                               "/* Generated by Yosys */\n"
                               "(* top =  1  *)\n"
                               "module lobefx_top(clk, a, y);\n"
                               "  input clk;\n  input [1:0] a;\n  output y;\n  wire n1;\n"
                               "  stage \\u_s (.a(a), .y(n1));\n"
                               "  INVX1 \\out$1 (.A(n1), .Y(y));  // a comment\n"
                               "endmodule\n"
                               "module stage(a, y);\n  input [1:0] a;\n  output y;\n"
                               "  NAND2X1 g (.A(a[0]), .B(1'b1), .Y(y));\n"
                               "  TIEHI t (.Y());\n"
                               "endmodule\n");
  const CellNetlist n = read_cell_netlist(file, "lobefx_top");
  ASSERT_EQ(n.cells.size(), 3u);
  EXPECT_EQ(n.cells[0].full_name(), "u_s/g");
  EXPECT_EQ(n.cells[0].type, "NAND2X1");
  ASSERT_NE(n.cells[0].pin("A"), nullptr);
  EXPECT_EQ(n.cells[0].pin("A")->name, "a");
  EXPECT_EQ(n.cells[0].pin("A")->bit, 0);
  EXPECT_TRUE(n.cells[0].pin("B")->constant());
  EXPECT_EQ(n.cells[0].pin("B")->bit, 1);
  EXPECT_EQ(n.cells[0].pin("Y")->name, "y");  // the net in the cell's own module
  EXPECT_EQ(n.cells[1].full_name(), "u_s/t");
  EXPECT_EQ(n.cells[1].pin("Y"), nullptr);  // an open pin is not a connection
  EXPECT_EQ(n.cells[2].full_name(), "out$1");
  EXPECT_EQ(n.cells[2].pin("A")->name, "n1");
}

TEST(CellNetlistReader, ErrorsNameTheFileAndLine) {
  struct Case {
    const char* name;
    std::string text, want;
  };
  const std::string head = "module lobefx_top(a, y);\n  input a;\n  output y;\n";
  const Case cases[] = {
      {"attr.v", "/* two\nlines */\n(* keep\nmodule m; endmodule\n", ":3: unterminated (* attribute *)"},
      {"comment.v", head + "/* never closed\n", ":4: unterminated comment"},
      {"initial.v", head + "  initial y = a;\nendmodule\n", ":4: module lobefx_top has behavioural code ('initial')"},
      {"end.v", head + "  INVX1 i (.A(a), .Y(y));\n", "module lobefx_top has no endmodule"},
      {"order.v", head + "  INVX1 i (a, y);\nendmodule\n", ":4: instance i: only named connections (.PIN(net)) are read"},
      {"bus.v", head + "  INVX1 i (.A({a, a}), .Y(y));\nendmodule\n", ":4: cell i pin A: not one net bit"},
      {"bit.v", head + "  INVX1 i (.A(a[99999999999]), .Y(y));\nendmodule\n", ":4: cell i pin A: not one net bit"},
      {"const.v", head + "  INVX1 i (.A(2'b10), .Y(y));\nendmodule\n", ":4: cell i pin A: not one net bit"},
      {"char.v", head + "  INVX1 i (.A(a), .Y(y)); @\nendmodule\n", ":4: unexpected character '@'"},
      {"top.v", "module other(a);\n  input a;\nendmodule\n", ": no module lobefx_top"},
      {"deep.v", "module lobefx_top(a);\n  lobefx_top again (.a(a));\nendmodule\n", "hierarchy deeper than 64"},
  };
  for (const auto& c : cases) {
    const auto file = write_file(c.name, c.text);
    const std::string e = error_of([&] { (void)read_cell_netlist(file, "lobefx_top"); });
    EXPECT_NE(e.find(file), std::string::npos) << c.name << ": " << e;
    EXPECT_NE(e.find(c.want), std::string::npos) << c.name << ": " << e;
  }
  EXPECT_NE(error_of([] { (void)read_cell_netlist("/nonexistent/x.v", "t"); }).find("cannot read the netlist /nonexistent/x.v"),
            std::string::npos);
}

}  // namespace
}  // namespace lobefx::synth
