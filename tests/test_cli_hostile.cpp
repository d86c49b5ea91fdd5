// The command line as a hostile user meets it: output lost to a full disk
// or a closed descriptor, signals, stale temporary folders, empty paths,
// odd characters in paths, values too long or too small, the wrong kind of
// file. Each case is a shell script run against the real binary in a
// folder of its own, with its expected exit code, a piece of its standard
// error, and a check of what it left behind; each is one CTest.
//
// A full disk is simulated with a file size limit (`ulimit -f`, SIGXFSZ
// ignored): write(2) then fails with EFBIG, the same path ENOSPC takes, and
// it needs no privileges or mounts, so it cannot be skipped. /dev/full gives
// ENOSPC itself where one stream is enough.
//
// Scripts see $LOBEFX (the binary), $VERILATOR and $SCENES (sim/scenes);
// checks see out.txt and err.txt, the script's standard output and error.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

struct Case {
  const char* name;
  const char* script;
  int code;           // the script's exit code
  const char* err;    // a piece of its standard error ("" none asked)
  const char* check;  // a shell check of what it left, exit 0 when right ("" none)
};

// The start of a scene whose plan is quick (its frame is never drawn here), for printf.
#define SCENE_HEAD "[unit]\\noutput_bits = 12\\naccuracy_ulps = 1\\n[frame]\\nwidth = 8\\nheight = 8\\nlights = 1\\n"
#define TINY_SCENE "printf '" SCENE_HEAD "[[material]]\\nname = \"m\"\\nn = 40\\nk = 2\\n' > tiny.toml\n"

const std::vector<Case>& cases() {
  static const std::vector<Case> v = {
      // --- standard output (exit 3: output lost)
      {"StdoutFull", "$LOBEFX coef --n 10 --k 2 > /dev/full", 3,
       "lobefx coef: cannot write standard output: No space left on device", ""},
      {"StdoutClosed", "$LOBEFX coef --n 10 --k 2 >&-", 3,
       "lobefx coef: cannot write standard output: Bad file descriptor", ""},
      {"StdoutFullHelp", "$LOBEFX --help > /dev/full", 3, "lobefx: cannot write standard output", ""},
      {"StdoutFullEvalRows",
       "i=0; { echo n,k,x; while [ $i -lt 5000 ]; do echo 10,2,0.5; i=$((i+1)); done; } | $LOBEFX eval > /dev/full",
       3, "lobefx eval: cannot write standard output: No space left on device", ""},
      // With fd 1 closed, the first file opened would be fd 1 and take the output.
      {"StdoutClosedDoesNotLandInAFile", "$LOBEFX vectors --config narrow --count 5 --out v >&-", 3,
       "lobefx vectors: cannot write standard output: Bad file descriptor",
       "head -1 v/vectors.csv | grep -q '^index,' && [ $(wc -l < v/nx.memh) = 5 ] && ! grep -q vectors v/*.memh"},
      // --- files on a full disk
      {"VectorsFullDisk",
       "trap '' XFSZ; ulimit -f 64 || exit 99\n$LOBEFX vectors --config narrow --count 100000 --out v", 1,
       ": File too large; v/ was not created", "[ ! -e v ] && [ -z \"$(ls -d v.tmp-* 2>/dev/null)\" ]"},
      {"VectorsFullDiskKeepsTheEarlierSet",
       "$LOBEFX vectors --config narrow --count 10 --out v > /dev/null || exit 98\n"
       "trap '' XFSZ; ulimit -f 64 || exit 99\n$LOBEFX vectors --config narrow --count 100000 --out v",
       1, ": File too large; v/ is unchanged", "[ $(wc -l < v/nx.memh) = 10 ] && [ $(wc -l < v/vectors.csv) = 11 ]"},
      {"RunFullDisk",
       TINY_SCENE "trap '' XFSZ; ulimit -f 1 || exit 99\n$LOBEFX run tiny.toml --no-synth --samples 16 --out rep",
       1, "step 1 (plan): cannot write rep.failed/plan.json: File too large",
       "[ ! -e rep ] && grep -q 'File too large' rep.failed/error.txt && [ ! -e rep.failed/plan.json ]"},
      // --- a vectors folder is replaced whole
      {"VectorsStagesNotLeftBeside",
       "$LOBEFX vectors --config narrow --count 10 --stages --out v > /dev/null || exit 98\n"
       "$LOBEFX vectors --config narrow --count 10 --out v",
       0, "", "[ -z \"$(ls v | grep stage_)\" ] && grep -q '\"stages\": {}' v/vectors.json"},
      {"VectorsRefusesAFolderOfOtherFiles", "mkdir v && touch v/notes.txt\n$LOBEFX vectors --config narrow --out v",
       1, "v holds notes.txt, which is not a lobefx vectors file", "[ -e v/notes.txt ] && [ ! -e v/nx.memh ]"},
      // --- signals and what they leave
      {"RunSigterm",
       "$LOBEFX run $SCENES/glossy.toml --no-synth --samples 1000000 --out rep 2> log &\npid=$!\n"
       "i=0; until grep -q '\\[1/8\\]' log; do sleep 0.1; i=$((i+1)); [ $i -lt 1200 ] || exit 98; done\n"
       "sleep 0.5; kill -TERM $pid; wait $pid; rc=$?; cat log >&2; exit $rc",
       143, "step 1 (plan): interrupted (SIGTERM)",
       "grep -q 'interrupted (SIGTERM)' rep.failed/error.txt && [ -z \"$(ls -d rep.tmp-* 2>/dev/null)\" ] && "
       "[ ! -e rep ]"},
      {"StaleTmpOfADeadProcessRemoved",
       "dead=$(sh -c 'echo $$')\nmkdir v.tmp-$dead-abcdef v.tmp-$$-live00\n"
       "$LOBEFX vectors --config narrow --count 1 --out v > /dev/null; rc=$?\n"
       "[ -d v.tmp-$$-live00 ] || exit 97\n[ ! -e v.tmp-$dead-abcdef ] || exit 96\nexit $rc",
       0, "", "[ -d v ]"},
      // --- an empty path is an error naming the flag, not the default
      {"PlanEmptyScene", "$LOBEFX plan ''", 105, "lobefx plan: scene is empty; allowed: a scene file (TOML)", ""},
      {"CosimEmptyScene", "$LOBEFX cosim --scene ''", 105, "lobefx cosim: --scene is empty", ""},
      {"CosimEmptyCacheDir", "$LOBEFX cosim --config narrow --cache-dir ''", 105,
       "lobefx cosim: --cache-dir is empty", ""},
      {"CosimEmptyTrace", "$LOBEFX cosim --config narrow --trace ''", 105, "lobefx cosim: --trace is empty", ""},
      {"CosimEmptyMismatchTrace", "$LOBEFX cosim --config narrow --mismatch-trace ''", 105,
       "lobefx cosim: --mismatch-trace is empty", ""},
      {"CosimEmptyRtl", "$LOBEFX cosim --rtl '' --top x", 105, "lobefx cosim: --rtl is empty", ""},
      {"RunEmptyOut", "$LOBEFX run --out ''", 105, "lobefx run: --out is empty; allowed: a directory path",
       "[ -z \"$(ls | grep -v -e '^case.sh$' -e '^check.sh$' -e '^out.txt$' -e '^err.txt$')\" ]"},
      {"RunEmptyCacheDir", "$LOBEFX run --cache-dir ''", 105, "lobefx run: --cache-dir is empty", ""},
      {"EmitRtlEmptyScene", "$LOBEFX emit-rtl '' --out r", 105, "lobefx emit-rtl: scene is empty", "[ ! -e r ]"},
      {"VectorsEmptyScene", "$LOBEFX vectors '' --out v", 105, "lobefx vectors: scene is empty", "[ ! -e v ]"},
      {"SynthEmptyYosys", "$LOBEFX synth --config narrow --yosys ''", 105, "lobefx synth: --yosys is empty", ""},
      // --- a path with a quote, a backslash and a newline is a valid string in the package
      {"EmitRtlOddPath",
       "d=$(printf 'q\"x\\\\y\\nz')\n$LOBEFX emit-rtl --config narrow --out \"$d\" > /dev/null || exit 98\n"
       "cd \"$d\" && $VERILATOR --lint-only -Wall --top-module lobefx_top $(cat lobefx.f)",
       0, "", "grep -qF 'R_FILE = \"'\"$PWD\"'/q\\\"x\\\\y\\012z/lobefx_r.memh\";' q*/lobefx_cfg_pkg.sv"},
      // --- messages
      {"NameOf65Characters",
       "printf '" SCENE_HEAD "[[material]]\\nname = \"%065d\"\\nn = 40\\nk = 2\\n' 0 > s.toml\n$LOBEFX plan s.toml",
       1, "0\"... (65 characters, first 64 shown): a name of at most 64 characters", ""},
      {"KeyOf100kCharactersIsCut",
       "printf '[unit]\\n%0100000d = 1\\n' 0 > s.toml\n$LOBEFX plan s.toml", 1,
       "0... (100000 characters, first 64 shown) = 1: unknown key",
       "[ $(wc -c < err.txt) -lt 1000 ]"},
      {"GapThatUnderflowsIsZero", "$LOBEFX cosim --config narrow --gap 1e-400 --vectors 100", 0, "",
       "grep -q '^mismatches = 0' out.txt"},
      {"FlagThatUnderflowsSaysSo", "$LOBEFX coef --n 1e-400 --k 1", 105,
       "--n = 1e-400 is out of range (too small for a double: it reads as 0); allowed: a finite number >= 1", ""},
      {"StdinIsADirectory", "$LOBEFX eval < .", 1,
       "lobefx eval: stdin line 1: cannot read standard input: Is a directory", ""},
      {"RtlIsAFile", "touch f.sv\n$LOBEFX cosim --rtl f.sv --top x", 1,
       "the RTL directory f.sv is not a directory (give the folder of the .sv files)", ""},
  };
  return v;
}

// The case's name where CTest lists the parameter.
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

std::string text_of(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// Runs `sh file` in dir with the environment above; its exit code.
int sh(const fs::path& dir, const std::string& file, const std::string& redirect) {
  const std::string cmd = "cd '" + dir.string() + "' && LOBEFX='" LOBEFX_BIN "' VERILATOR='" LOBEFX_VERILATOR
                          "' SCENES='" LOBEFX_SCENE_DIR "' sh " + file + " " + redirect;
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

class Hostile : public ::testing::TestWithParam<Case> {};

TEST_P(Hostile, Case) {
  const Case& c = GetParam();
  const fs::path dir = fs::temp_directory_path() / ("lobefx_hostile_" + std::to_string(getpid())) / c.name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "case.sh") << c.script << "\n";
  const int code = sh(dir, "case.sh", "> out.txt 2> err.txt");
  const std::string out = text_of(dir / "out.txt"), err = text_of(dir / "err.txt");
  const std::string shown = std::string("script:\n") + c.script + "\nstdout:\n" + out.substr(0, 2000) +
                            "\nstderr:\n" + err.substr(0, 2000);
  EXPECT_EQ(code, c.code) << shown;
  EXPECT_NE(err.find(c.err), std::string::npos) << "expected in stderr: " << c.err << "\n" << shown;
  if (*c.check) {
    std::ofstream(dir / "check.sh") << c.check << "\n";
    EXPECT_EQ(sh(dir, "check.sh", "> /dev/null 2>&1"), 0) << "check failed: " << c.check << "\n" << shown;
  }
  if (!::testing::Test::HasFailure()) fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Cli, Hostile, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.name); });

}  // namespace
