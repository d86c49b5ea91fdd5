// The main of every GoogleTest program: each process gets its own TMPDIR.
// CTest runs each TEST of a program as its own process, in parallel, and two
// suites (CI and a developer's) may run at once; a fixed folder under the
// shared temp directory let one test overwrite another's files. Everything a
// test or the lobefx it starts puts in fs::temp_directory_path() lands here,
// and the folder is removed when the program ends (kept when
// LOBEFX_KEEP_TEST_TMP is set, to look at after a failure).
#include <gtest/gtest.h>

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
  // mkdtemp's folder is the owner's alone; a test run as root that drops to
  // nobody (test_runtime_verilate's read-only cache) reads what it put there.
  std::filesystem::permissions(pattern,
                               std::filesystem::perms::owner_all | std::filesystem::perms::group_read |
                                   std::filesystem::perms::group_exec | std::filesystem::perms::others_read |
                                   std::filesystem::perms::others_exec);
  setenv("TMPDIR", pattern.c_str(), 1);
  const int rc = RUN_ALL_TESTS();
  if (!std::getenv("LOBEFX_KEEP_TEST_TMP")) {
    std::error_code ec;
    std::filesystem::remove_all(pattern, ec);
  }
  return rc;
}
