#pragma once
// The checks of every subcommand's flag values. They run on the value as
// typed, before CLI11 converts it (CLI11 reads integers with strtoull, which
// wraps -1 to 2^64-1, clamps 18446744073709551616 and reads 010 as octal),
// and a bad value is a FlagError naming the subcommand, the flag, the value
// as typed (cut by echo()) and the allowed range in words:
//
//   lobefx cosim: --vectors = -1 is out of range; allowed: a whole number in [1, 1000000000]
#include <CLI/CLI.hpp>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace lobefx::cli {

// The limits of the count flags, documented in README "Command line".
struct FlagLimits {
  // cosim --vectors: the whole campaign; one process (a shard) runs at most kCosimVectorsMax.
  static constexpr std::uint64_t kCosimCampaignMax = 1'000'000'000'000;
  static constexpr std::uint64_t kCosimVectorsMax = 1'000'000'000;
  static constexpr std::uint64_t kShardsMax = 1'000'000;  // --shard I/N: N
  static constexpr std::uint64_t kVectorsCountMax = 10'000'000;  // vectors --count
  static constexpr std::uint64_t kRunCosimVectorsMax = 100'000'000;
  static constexpr int kJobsMax = 256;
  static constexpr std::size_t kQuantSamplesMax = 10'000'000;
  static constexpr std::size_t kPlanSamplesMin = 16, kPlanSamplesMax = 1'000'000;
  static constexpr int kNextpnrSeedMax = 1 << 30;
  static constexpr int kPnrTimeoutMax = 86400;
};

// A bad flag value; what() is the whole message (CLI11's validation exit code).
class FlagError : public CLI::ParseError {
 public:
  explicit FlagError(const std::string& what)
      : CLI::ParseError(what, CLI::ExitCodes::ValidationError) {}
};

namespace detail {
// lo and hi wide enough for every integer flag, unsigned 64-bit included.
CLI::Validator whole_check(std::string where, __int128 lo, __int128 hi);
}  // namespace detail

// A whole number in [lo, hi]: decimal digits with an optional sign, nothing
// else (no 1e3, 0x10 or 2.0). A transform, not a check: it hands CLI11 the
// number in plain decimal (010 is ten, not octal eight).
template <class Int>
CLI::Option* add_whole(CLI::App* cmd, const std::string& flag, Int& var, const std::string& help,
                       Int lo, Int hi) {
  return cmd->add_option(flag, var, help)
      ->transform(detail::whole_check("lobefx " + cmd->get_name() + ": " + flag, lo, hi));
}

// A seed: any whole number in [0, 2^64 - 1].
inline CLI::Option* add_seed(CLI::App* cmd, const std::string& flag, std::uint64_t& var,
                             const std::string& help) {
  return add_whole<std::uint64_t>(cmd, flag, var, help, 0,
                                  std::numeric_limits<std::uint64_t>::max());
}

// A finite real in [lo, hi], or (lo, hi] when lo_open.
CLI::Option* add_real(CLI::App* cmd, const std::string& flag, double& var, const std::string& help,
                      double lo, double hi, bool lo_open = false);

// One of `names`; a wrong one is answered with the list.
CLI::Option* add_choice(CLI::App* cmd, const std::string& flag, std::string& var,
                        const std::string& help, std::vector<std::string> names);

// --shard I/N: this process's part of a campaign, shard I of N (0 <= I < N,
// 1 <= N <= FlagLimits::kShardsMax), both whole numbers as add_whole reads them.
struct Shard {
  std::uint64_t index = 0, count = 1;
};
CLI::Option* add_shard(CLI::App* cmd, const std::string& flag, Shard& var, const std::string& help);

// A path (or a name) the command takes: not empty, for "" would silently
// mean the default (the built-in scene, the build tree's cache, no trace).
// `allowed` says what it names: "a scene file (TOML)".
CLI::Option* add_path(CLI::App* cmd, const std::string& flag, std::string& var, const std::string& help,
                      const std::string& allowed);

// A directory the command writes into (created if missing): not empty, and
// not the name of something that exists and is not a directory.
CLI::Option* add_out_dir(CLI::App* cmd, const std::string& flag, std::string& var,
                         const std::string& help);

}  // namespace lobefx::cli
