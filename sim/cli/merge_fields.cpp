#include "merge_fields.hpp"

#include <cmath>

#include "domain.hpp"

namespace lobefx::cli {

std::string show(const nlohmann::ordered_json& v) { return v.is_null() ? std::string("(absent)") : v.dump(); }

ShardFields::ShardFields(const MergeInput& m, const J& obj, std::string path)
    : m_(m), obj_(obj), path_(std::move(path)) {}

std::string ShardFields::name(const std::string& key) const {
  return "\"" + path_ + (path_.empty() || key.starts_with("[") ? "" : ".") + key + "\"";
}

const ShardFields::J& ShardFields::need(const std::string& key, const std::string& what) const {
  if (!has(key)) fail("no key " + name(key) + " (" + what + ")");
  return obj_[key];
}

ShardFields ShardFields::sub(const std::string& key) const {
  const J& v = need(key, "an object");
  if (!v.is_object()) refuse(key, "is not an object");
  return ShardFields(m_, v, path_.empty() ? key : path_ + "." + key);
}

void ShardFields::refuse(const std::string& key, const std::string& what) const {
  fail(name(key) + " = " + show(has(key) ? obj_[key] : J()) + " " + what);
}

void ShardFields::fail(const std::string& what) const { throw MergeError(m_.file + ": " + what); }

std::uint64_t ShardFields::whole(const std::string& key, std::uint64_t lo, std::uint64_t hi,
                                 const std::string& why) const {
  const J& v = need(key, "a whole number");
  if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<long long>() >= 0))
    refuse(key, "is not a whole number");
  const std::uint64_t x = v.get<std::uint64_t>();
  if (x < lo || x > hi) {
    const std::string range = lo == hi ? std::to_string(lo)
                              : hi == kAny ? ">= " + std::to_string(lo)
                                           : std::to_string(lo) + ".." + std::to_string(hi);
    refuse(key, "is out of range; allowed: " + range + (why.empty() ? "" : " (" + why + ")"));
  }
  return x;
}

double ShardFields::real(const std::string& key, double lo, double hi, const std::string& why) const {
  const J& v = need(key, "a number");
  if (!v.is_number()) refuse(key, "is not a number");
  const double x = v.get<double>();
  if (!(x >= lo && x <= hi)) {
    const std::string range = std::isinf(hi) ? ">= " + format_double(lo)
                              : std::isinf(lo) ? "<= " + format_double(hi)
                                               : format_double(lo) + ".." + format_double(hi);
    refuse(key, "is out of range; allowed: " + range + (why.empty() ? "" : " (" + why + ")"));
  }
  return x;
}

bool ShardFields::boolean(const std::string& key) const {
  const J& v = need(key, "true or false");
  if (!v.is_boolean()) refuse(key, "is not true or false");
  return v.get<bool>();
}

std::string ShardFields::text(const std::string& key) const {
  const J& v = need(key, "a string");
  if (!v.is_string()) refuse(key, "is not a string");
  return v.get<std::string>();
}

std::uint64_t add_count(std::uint64_t sum, const MergeInput& m, const std::string& key) {
  const std::uint64_t x = m.json[key].get<std::uint64_t>();
  std::uint64_t s;
  if (__builtin_add_overflow(sum, x, &s))
    throw MergeError(m.file + ": \"" + key + "\" = " + std::to_string(x) + " takes the files' sum past 2^64 - 1 = " +
                     std::to_string(ShardFields::kAny) + ": they cannot all be true");
  return s;
}

}  // namespace lobefx::cli
