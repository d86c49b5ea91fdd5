#include "output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <streambuf>
#include <vector>

namespace lobefx {

// A buffer onto a descriptor: write(2) until all is written, EINTR retried;
// the first failure's errno is kept, and every write after it fails too (the
// stream's badbit), so that nothing is written past a hole.
class OutputFile::Buf : public std::streambuf {
 public:
  Buf(int fd, bool owned, std::string name)
      : fd_(fd), owned_(owned), lines_(::isatty(fd) == 1), name_(std::move(name)), buf_(1 << 16) {
    struct stat st {};
    removable_ = owned_ && ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode);  // never /dev/full itself
    setp(buf_.data(), buf_.data() + buf_.size());
  }
  // Not finished: the file is not whole, and is removed.
  ~Buf() override {
    if (owned_ && fd_ >= 0) {
      ::close(fd_);
      if (removable_) ::unlink(name_.c_str());
    }
  }

  const std::string& name() const { return name_; }
  int error() const { return error_; }

  // Flushes and, if owned, closes (removing the file if it is not whole);
  // the errno of the first failure, 0 none.
  int finish(bool stream_ok) {
    drain();
    if (owned_ && fd_ >= 0) {
      if (::close(fd_) != 0 && error_ == 0) error_ = errno;  // NFS and quotas may report here
      fd_ = -1;
      if ((error_ != 0 || !stream_ok) && removable_) ::unlink(name_.c_str());
    }
    return error_;
  }

 protected:
  int_type overflow(int_type c) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
      if (lines_ && c == '\n' && !drain()) return traits_type::eof();
    }
    return traits_type::not_eof(c);
  }

  std::streamsize xsputn(const char* s, std::streamsize n) override {
    if (n <= epptr() - pptr()) {
      std::memcpy(pptr(), s, static_cast<std::size_t>(n));
      pbump(static_cast<int>(n));
      // A terminal sees each line as it is written, as with stdio.
      if (lines_ && std::memchr(s, '\n', static_cast<std::size_t>(n)) && !drain()) return 0;
      return n;
    }
    if (!drain()) return 0;
    if (n < epptr() - pptr()) return xsputn(s, n);
    return write_all(s, static_cast<std::size_t>(n)) ? n : 0;
  }

  int sync() override { return drain() ? 0 : -1; }

 private:
  bool drain() {
    const std::size_t n = static_cast<std::size_t>(pptr() - pbase());
    setp(buf_.data(), buf_.data() + buf_.size());
    return n == 0 ? error_ == 0 : write_all(buf_.data(), n);
  }

  bool write_all(const char* p, std::size_t n) {
    if (error_ != 0 || fd_ < 0) {
      if (error_ == 0) error_ = EBADF;
      return false;
    }
    while (n > 0) {
      const ssize_t w = ::write(fd_, p, n);
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) {
        error_ = w < 0 ? errno : EIO;
        return false;
      }
      p += w;
      n -= static_cast<std::size_t>(w);
    }
    return true;
  }

  int fd_;
  bool owned_, lines_, removable_ = false;
  std::string name_;
  std::vector<char> buf_;
  int error_ = 0;
};

namespace {

int create(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) throw OutputError("cannot create " + path.string() + ": " + std::strerror(errno));
  return fd;
}

}  // namespace

OutputFile::OutputFile(const std::filesystem::path& path)
    : std::ostream(nullptr), buf_(std::make_unique<Buf>(create(path), true, path.string())) {
  rdbuf(buf_.get());
}

OutputFile::OutputFile(int fd, std::string name)
    : std::ostream(nullptr), buf_(std::make_unique<Buf>(fd, false, std::move(name))) {
  rdbuf(buf_.get());
}

OutputFile::~OutputFile() = default;

const std::string& OutputFile::name() const { return buf_->name(); }

std::string OutputFile::flush_error() {
  flush();
  const int e = buf_->error();
  if (e != 0) return std::strerror(e);
  return *this ? "" : "the stream failed";
}

void OutputFile::close() {
  flush();
  const int e = buf_->finish(!fail());
  if (e != 0) throw OutputError("cannot write " + name() + ": " + std::strerror(e));
  if (!*this) throw OutputError("cannot write " + name());
}

void write_file(const std::filesystem::path& path, std::string_view text) {
  OutputFile f(path);
  f.write(text.data(), static_cast<std::streamsize>(text.size()));
  f.close();
}

}  // namespace lobefx
