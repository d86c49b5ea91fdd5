#pragma once
// The cache of units verilated at run time (runtime_verilate.hpp): entries
// <cache>/<key>/, each published with a MANIFEST (written last: the size and
// FNV-1a hash of harness.so and of every rtl/ file), private build
// directories .build-<pid>-<n> and .stale-<pid>-<n>, and a lock file for the
// moments that change an entry. Loading a valid entry writes nothing, so a
// read-only cache serves the entries it holds.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

namespace lobefx::cosim {

// $LOBEFX_CACHE_DIR if set, else the build tree's vl_cache directory.
std::string default_cache_dir();
// "" when the cache entry matches its manifest, else what does not (the first
// file missing, of another size or another hash; no or a cut manifest).
std::string check_cache_entry(const std::string& entry_dir);
// Removes cache_dir/.build-<pid>-<n> and .stale-<pid>-<n> directories whose
// process is gone (not this one's); returns how many.
std::size_t remove_stale_builds(const std::string& cache_dir);

namespace vlcache {

// FNV-1a, 64 bits: stable across runs and builds (std::hash need not be).
struct Fnv {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  void bytes(const char* p, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) h = (h ^ static_cast<unsigned char>(p[i])) * 0x100000001b3ULL;
  }
  void add(const std::string& s) {
    bytes(s.data(), s.size());
    h = (h ^ 0xff) * 0x100000001b3ULL;  // separator: ("ab","c") != ("a","bc")
  }
  std::string hex() const {
    char b[17];
    std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
    return b;
  }
};

// Written last, into the private build directory, before it is published.
void write_manifest(const std::filesystem::path& dir);

// An exclusive lock on the cache directory for the moments that change an
// entry (publishing one, moving a damaged one aside), so that a process that
// finds an entry damaged cannot move aside the valid one another process has
// just published in its place.
class CacheLock {
 public:
  explicit CacheLock(const std::filesystem::path& cache);
  ~CacheLock();  // closing releases the lock
  CacheLock(const CacheLock&) = delete;
  CacheLock& operator=(const CacheLock&) = delete;

 private:
  int fd_ = -1;
};

// A private directory name in the cache: .<kind>-<pid>-<n>.
std::filesystem::path private_dir(const std::filesystem::path& cache, const char* kind);
// Moves an entry aside (under the lock) and removes it.
void discard_entry(const std::filesystem::path& cache, const std::filesystem::path& entry);

}  // namespace vlcache
}  // namespace lobefx::cosim
