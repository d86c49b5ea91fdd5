#pragma once
// Every file lobefx writes goes through here, so that a full disk, a quota
// or a closed descriptor is an error naming the file and the reason, never a
// short file and exit 0. An OutputFile is a std::ostream onto a file
// descriptor (a file it creates, or one it is given, as standard output)
// that remembers the errno of the first write that failed; close() flushes,
// closes and throws an OutputError when anything since the open failed:
//
//   cannot write out/vectors.csv: No space left on device
//
// write_file() wraps the whole open-fill-close, so that no caller can forget
// the check.
#include <filesystem>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace lobefx {

class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class OutputFile : public std::ostream {
 public:
  // Creates (or truncates) path; OutputError "cannot create PATH: reason".
  explicit OutputFile(const std::filesystem::path& path);
  // An open descriptor (standard output, say), shown as `name`; not closed.
  OutputFile(int fd, std::string name);
  // Closes an owned descriptor and removes the file: reached without close()
  // only on the way out of an error, when the file is not whole.
  ~OutputFile() override;
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  // Flushes and closes; OutputError "cannot write NAME: reason" when any
  // write since the open failed, or the flush or the close (a regular file
  // is then removed: it is whole or not there).
  void close();
  // Flushes; "" when every write so far reached the descriptor, else the reason.
  std::string flush_error();
  const std::string& name() const;

 private:
  class Buf;
  std::unique_ptr<Buf> buf_;
};

// text into path, written whole and checked (OutputError otherwise).
void write_file(const std::filesystem::path& path, std::string_view text);

// fill(std::ostream&) writes the file at path, then it is closed and checked.
template <class Fill>
void write_file_with(const std::filesystem::path& path, Fill&& fill) {
  OutputFile f(path);
  fill(static_cast<std::ostream&>(f));
  f.close();
}

}  // namespace lobefx
