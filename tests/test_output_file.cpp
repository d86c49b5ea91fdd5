// core/reference/output_file.hpp: every file lobefx writes is whole or an
// error naming it and the reason. A full disk is /dev/full (ENOSPC on every
// write) and, for a file that fails part way, a file size limit
// (RLIMIT_FSIZE: write(2) fails with EFBIG past it, the same path a full disk
// takes), set in a child process so that this one keeps its limits.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include "output_file.hpp"

namespace lobefx {
namespace {

namespace fs = std::filesystem;

std::string text_of(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("lobefx_test_output_file_" + std::to_string(getpid()));
  fs::create_directories(d);
  return d / name;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const OutputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(OutputFile, WritesTheWholeText) {
  const fs::path p = scratch("whole.txt");
  const std::string big(300000, 'x');  // past the buffer
  write_file(p, "a\n" + big);
  EXPECT_EQ(text_of(p), "a\n" + big);
  write_file_with(p, [](std::ostream& o) { o << "line " << 1 << "\n"; });
  EXPECT_EQ(text_of(p), "line 1\n");
  fs::remove_all(p.parent_path());
}

TEST(OutputFile, AFullDiskIsAnErrorNamingTheFileAndTheReason) {
  EXPECT_EQ(error_of([] { write_file("/dev/full", "x"); }), "cannot write /dev/full: No space left on device");
  EXPECT_EQ(error_of([] { write_file("/dev/full", std::string(200000, 'x')); }),
            "cannot write /dev/full: No space left on device");
  EXPECT_EQ(error_of([] {
              OutputFile f("/dev/full");
              for (int i = 0; i < 100000; ++i) f << i << "\n";
              f.close();
            }),
            "cannot write /dev/full: No space left on device");
  EXPECT_TRUE(fs::exists("/dev/full"));  // not a regular file: never removed
}

TEST(OutputFile, ACreateThatFailsNamesThePath) {
  EXPECT_EQ(error_of([] { write_file("/nonexistent-lobefx/x.csv", "x"); }),
            "cannot create /nonexistent-lobefx/x.csv: No such file or directory");
  const fs::path d = scratch("a_dir");
  fs::create_directories(d);
  EXPECT_EQ(error_of([&] { write_file(d, "x"); }), "cannot create " + d.string() + ": Is a directory");
  fs::remove_all(d.parent_path());
}

TEST(OutputFile, AGivenDescriptorReportsItsFailure) {
  const int fd = ::open("/dev/full", O_WRONLY);
  ASSERT_GE(fd, 0);
  {
    OutputFile out(fd, "standard output");
    out << "hello\n";
    EXPECT_EQ(out.flush_error(), "No space left on device");
    EXPECT_EQ(error_of([&] { out.close(); }), "cannot write standard output: No space left on device");
  }
  EXPECT_EQ(::fcntl(fd, F_GETFD), 0) << "a given descriptor is not closed";
  ::close(fd);
  const int null = ::open("/dev/null", O_WRONLY);
  OutputFile ok(null, "null");
  ok << "fine\n";
  EXPECT_EQ(ok.flush_error(), "");
  ::close(null);
}

// A file that fails part way (its size limit reached, as a disk that fills)
// is an error, and is removed: no short file is left to be taken for whole.
TEST(OutputFile, AFileThatFailsPartWayIsRemoved) {
  const fs::path p = scratch("limited.csv");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);  // EFBIG instead of the signal
    const rlimit lim{8192, 8192};
    if (setrlimit(RLIMIT_FSIZE, &lim) != 0) _exit(2);
    const std::string e = error_of([&] {
      OutputFile f(p);
      for (int i = 0; i < 100000; ++i) f << i << ",row\n";
      f.close();
    });
    _exit(e == "cannot write " + p.string() + ": File too large" && !fs::exists(p) ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "1: the error or the file was wrong; 2: the size limit could not be set";
  fs::remove_all(p.parent_path());
}

TEST(OutputFile, AFileNotClosedIsNotLeftBehind) {
  const fs::path p = scratch("unfinished.csv");
  try {
    OutputFile f(p);
    f << "header\n";
    throw std::runtime_error("the job failed before the file was done");
  } catch (const std::runtime_error&) {
  }
  EXPECT_FALSE(fs::exists(p));
  fs::remove_all(p.parent_path());
}

}  // namespace
}  // namespace lobefx
