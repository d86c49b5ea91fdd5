#pragma once
// A shard's fields as lobefx merge reads them: each of the kind and range it
// must have, or a MergeError naming the file, the field (its path from the
// top: "shard.index", "[3].e2e_max_ulp"), its value and what is allowed.
#include <cstdint>
#include <limits>
#include <string>

#include "merge.hpp"

namespace lobefx::cli {

class ShardFields {
 public:
  using J = nlohmann::ordered_json;
  static constexpr std::uint64_t kAny = std::numeric_limits<std::uint64_t>::max();

  // The fields of `obj` (within m's document at `path`, "" the top).
  ShardFields(const MergeInput& m, const J& obj, std::string path = "");

  const MergeInput& input() const { return m_; }
  bool has(const std::string& key) const { return obj_.is_object() && obj_.contains(key); }
  const J& need(const std::string& key, const std::string& what) const;
  // The object at key.
  ShardFields sub(const std::string& key) const;
  // `"path.key"`, as errors name it.
  std::string name(const std::string& key) const;

  // A whole number in [lo, hi] (why: what the range is, for the message).
  std::uint64_t whole(const std::string& key, std::uint64_t lo = 0, std::uint64_t hi = kAny,
                      const std::string& why = "") const;
  // A number in [lo, hi].
  double real(const std::string& key, double lo = -std::numeric_limits<double>::infinity(),
              double hi = std::numeric_limits<double>::infinity(), const std::string& why = "") const;
  bool boolean(const std::string& key) const;
  std::string text(const std::string& key) const;

  // MergeError: `FILE: "path.key" = VALUE what`.
  [[noreturn]] void refuse(const std::string& key, const std::string& what) const;
  // MergeError: `FILE: what`.
  [[noreturn]] void fail(const std::string& what) const;

 private:
  const MergeInput& m_;
  const J& obj_;
  std::string path_;
};

// A value as messages show it ("(absent)" for none).
std::string show(const nlohmann::ordered_json& v);

// sum + m's `key` (a count summed over the files), or a MergeError naming
// the file when the sum passes 2^64 - 1 (counts that cannot all be true).
std::uint64_t add_count(std::uint64_t sum, const MergeInput& m, const std::string& key);

}  // namespace lobefx::cli
