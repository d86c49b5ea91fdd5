#pragma once
// Switching activity from a VCD stream (IEEE 1364 value change dump), read
// as it is written (a simulator may write it into a pipe): per bit of every
// variable, how often it toggled between 0 and 1 and how long it was 1.
// Changes to or from x or z are not toggles (a net leaving its unknown
// initial value has not switched); time at x or z is not time at 1.
#include <cstdint>
#include <istream>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

namespace lobefx::synth {

struct BitActivity {
  std::uint64_t toggles = 0;
  double high_time = 0;  // in the dump's time units
};

class VcdActivity {
 public:
  // Reads the whole stream, keeping the variables inside the first scope
  // named root_scope; std::runtime_error naming `name` and the line on what
  // it cannot read.
  void read(std::istream& in, const std::string& name, const std::string& root_scope);

  // The bit of the variable at `path` below the root scope (its scopes and
  // its own name, joined by '/'; escaped names without their backslash); bit
  // < 0 for a one-bit variable. Empty when the dump has no such variable or bit.
  std::optional<BitActivity> find(const std::string& path, int bit) const;

  double start_time() const { return start_; }  // the first timestamp
  double end_time() const { return end_; }      // the last
  std::size_t variables() const { return names_.size(); }
  std::uint64_t changes() const { return changes_; }

 private:
  struct Signal {
    int msb = 0, lsb = 0;             // the declared range (0, 0 for a scalar)
    std::vector<char> value;          // per bit, msb first: '0' '1' 'x'
    std::vector<double> since;        // when the bit last changed
    std::vector<BitActivity> bits;
  };
  void change(Signal& s, const char* v, std::size_t n, double t);
  void finish();
  // The signal of an identifier code (a base-94 number of printable
  // characters): short codes index a table, longer ones a map. -1: none.
  long long signal_of(const char* code, std::size_t n) const;
  void add_code(const std::string& code, std::size_t signal);

  std::unordered_map<std::string, std::size_t> names_;  // path -> signal
  std::vector<int> short_codes_;                        // codes of up to 3 characters
  std::unordered_map<std::string, std::size_t> long_codes_;
  std::vector<Signal> sigs_;
  double start_ = 0, end_ = 0;
  std::uint64_t changes_ = 0;
};

}  // namespace lobefx::synth
