#include "report_dir.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "output_file.hpp"
#include "stale_dirs.hpp"

extern char** environ;

namespace lobefx::cli {

namespace fs = std::filesystem;

namespace {
std::string errno_text(const std::string& what, const fs::path& p) {
  return what + " " + p.string() + ": " + std::strerror(errno);
}
}  // namespace

const std::set<std::string>& report_entries() {
  static const std::set<std::string> s{
      "plan.json",        "config.txt",         "quant.csv",          "cosim_mismatch.txt",
      "cosim_mismatch.fst", "error_runtime.csv", "error_runtime.json", "error_runtime.gp",
      "error_runtime.png", "stability.csv",      "spheres.png",        "summary.json",
      "synth",             "error.txt",
      "error_area.gp",     "error_area.png",     "error_frame.gp",     "error_frame.png",
      "frame.png",         "frame_quant.csv"};
  return s;
}

const DirKind& run_report_kind() {
  static const DirKind k{"a lobefx run report", "a report directory",
                         [](const std::string& n) { return report_entries().count(n) > 0; }, true};
  return k;
}

void replace_dir(const fs::path& from, const fs::path& to) {
  if (!fs::exists(fs::symlink_status(to))) {
    if (::rename(from.c_str(), to.c_str()) != 0) throw std::runtime_error(errno_text("cannot rename to", to));
    return;
  }
  if (::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), RENAME_EXCHANGE) == 0) {
    fs::remove_all(from);  // now the old one
    return;
  }
  if (errno != EINVAL && errno != ENOSYS && errno != ENOTSUP)
    throw std::runtime_error(errno_text("cannot exchange with", to));
  std::string aside = own_dir_prefix(to.string() + ".old-") + "XXXXXX";
  if (!::mkdtemp(aside.data())) throw std::runtime_error(errno_text("cannot create", aside));
  if (::rename(to.c_str(), aside.c_str()) != 0) {  // onto the empty directory just made
    const std::string e = errno_text("cannot move aside", to);
    fs::remove(aside);
    throw std::runtime_error(e);
  }
  if (::rename(from.c_str(), to.c_str()) != 0) {
    const std::string e = errno_text("cannot rename to", to);
    ::rename(aside.c_str(), to.c_str());  // put the old one back
    throw std::runtime_error(e);
  }
  fs::remove_all(aside);
}

ReportDir::ReportDir(const std::string& out, const DirKind& kind) : kind_(kind) {
  std::string shown = out;
  while (shown.size() > 1 && shown.back() == '/') shown.pop_back();
  shown_ = shown;
  final_ = fs::weakly_canonical(fs::absolute(shown));  // a symlink: its target
  if (final_.filename().empty() || final_ == final_.root_path())
    throw std::runtime_error("--out " + out + ": not a directory that can be replaced");
  failed_ = final_.string() + ".failed";
  existed_ = fs::exists(fs::symlink_status(final_));
  check_replaceable(final_, shown_);
  if (kind_.keeps_failed) check_replaceable(failed_, failed_shown());
  fs::create_directories(final_.parent_path());
  remove_stale_dirs(final_.parent_path(), {final_.filename().string() + ".tmp-"});
  std::string tmp = own_dir_prefix(final_.string() + ".tmp-") + "XXXXXX";
  if (!::mkdtemp(tmp.data())) throw std::runtime_error(errno_text("cannot create", tmp));
  tmp_ = tmp;
}

ReportDir::~ReportDir() {
  std::error_code ec;
  if (!done_) fs::remove_all(tmp_, ec);  // neither published nor kept: nothing to keep
}

std::string ReportDir::with_tmp_as(std::string msg, const std::string& where) const {
  const std::string t = tmp_.string();
  for (std::size_t at = msg.find(t); at != std::string::npos; at = msg.find(t, at + where.size()))
    msg.replace(at, t.size(), where);
  return msg;
}

void ReportDir::publish() {
  replace_dir(tmp_, final_);
  done_ = true;
}

void ReportDir::keep_failed(const std::string& error) {
  if (!kind_.keeps_failed) throw std::logic_error("keep_failed: " + kind_.what + " keeps no DIR.failed");
  write_file(tmp_ / "error.txt", error + "\n");
  replace_dir(tmp_, failed_);
  done_ = true;
}

void ReportDir::check_replaceable(const fs::path& p, const std::string& shown) const {
  const auto st = fs::status(p);
  if (!fs::exists(st)) return;
  if (!fs::is_directory(st))
    throw std::runtime_error("--out: " + shown + " exists and is not a directory");
  for (const auto& e : fs::directory_iterator(p))
    if (!kind_.holds(e.path().filename().string()))
      throw std::runtime_error("--out: " + shown + " holds " + e.path().filename().string() + ", which is not " +
                               kind_.what + ": it would be replaced with the directory; give a new or " +
                               kind_.folder);
}

bool shell_ok(const std::string& cmd) {
  const char* argv[] = {"sh", "-c", cmd.c_str(), nullptr};
  pid_t pid = -1;
  if (posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char* const*>(argv), environ) != 0) return false;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return false;
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

}  // namespace lobefx::cli
