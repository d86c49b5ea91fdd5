// The main of every GoogleTest program: each process gets its own TMPDIR.
// CTest runs each TEST of a program as its own process, in parallel, and two
// suites (CI and a developer's) may run at once; a fixed folder under the
// shared temp directory let one test overwrite another's files. Everything a
// test or the lobefx it starts puts in fs::temp_directory_path() lands here,
// and the folder is removed when the program ends (kept when
// LOBEFX_KEEP_TEST_TMP is set, to look at after a failure).
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  const char* parent = std::getenv("TMPDIR");
  std::string pattern = std::string(parent && *parent ? parent : "/tmp") + "/lobefx_test.XXXXXX";
  if (!mkdtemp(pattern.data())) {
    std::perror(("lobefx tests: cannot make a private temp folder " + pattern).c_str());
    return 1;
  }
  // As /tmp itself: a test that drops to another user (the read-only cache
  // test runs its child as nobody) still reaches and uses the folder.
  chmod(pattern.c_str(), 01777);
  setenv("TMPDIR", pattern.c_str(), 1);
  const int rc = RUN_ALL_TESTS();
  if (!std::getenv("LOBEFX_KEEP_TEST_TMP")) {
    std::error_code ec;
    std::filesystem::remove_all(pattern, ec);
  }
  return rc;
}
