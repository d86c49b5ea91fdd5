#include "flag_checks.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>

#include "domain.hpp"

namespace lobefx::cli {
namespace {

std::string to_string(__int128 v) {
  if (v == 0) return "0";
  const bool neg = v < 0;
  unsigned __int128 m = neg ? -static_cast<unsigned __int128>(v) : static_cast<unsigned __int128>(v);
  std::string s;
  for (; m; m /= 10) s.insert(s.begin(), static_cast<char>('0' + static_cast<int>(m % 10)));
  return neg ? "-" + s : s;
}

std::string real_range(double lo, double hi, bool lo_open) {
  if (hi == std::numeric_limits<double>::max())
    return "a finite number " + std::string(lo_open ? "> " : ">= ") + format_double(lo);
  return "a number in " + std::string(lo_open ? "(" : "[") + format_double(lo) + ", " +
         format_double(hi) + "]";
}

}  // namespace

namespace detail {

CLI::Validator whole_check(std::string where, __int128 lo, __int128 hi) {
  const std::string range = "a whole number in [" + to_string(lo) + ", " + to_string(hi) + "]";
  return CLI::Validator(
      [where, lo, hi, range](std::string& s) -> std::string {
        std::size_t i = 0;
        const bool neg = !s.empty() && s[0] == '-';
        if (!s.empty() && (s[0] == '-' || s[0] == '+')) i = 1;
        if (i == s.size())
          throw FlagError(where + " = " + echo(s) + " is not a whole number; allowed: " + range);
        unsigned __int128 m = 0;
        bool big = false;  // more than 38 digits: past every range here
        for (std::size_t j = i; j < s.size(); ++j) {
          if (s[j] < '0' || s[j] > '9')
            throw FlagError(where + " = " + echo(s) + " is not a whole number; allowed: " + range);
          if (m > (static_cast<unsigned __int128>(1) << 120)) big = true;
          if (!big) m = 10 * m + static_cast<unsigned>(s[j] - '0');
        }
        const __int128 v = neg ? -static_cast<__int128>(m) : static_cast<__int128>(m);
        if (big || v < lo || v > hi)
          throw FlagError(where + " = " + echo(s) + " is out of range; allowed: " + range);
        s = to_string(v);  // plain decimal for CLI11's conversion (no sign, no leading 0)
        return "";
      },
      "in [" + to_string(lo) + ", " + to_string(hi) + "]");
}

}  // namespace detail

CLI::Option* add_real(CLI::App* cmd, const std::string& flag, double& var, const std::string& help,
                      double lo, double hi, bool lo_open) {
  const std::string where = "lobefx " + cmd->get_name() + ": " + flag;
  const std::string range = real_range(lo, hi, lo_open);
  return cmd->add_option(flag, var, help)
      ->transform(CLI::Validator(
          [where, lo, hi, lo_open, range](std::string& s) -> std::string {
            const char* b = s.data();
            const char* e = b + s.size();
            if (b != e && *b == '+') ++b;  // from_chars takes no leading '+'
            double v = 0;
            const auto r = std::from_chars(b, e, v);
            if (s.empty() || r.ec == std::errc::invalid_argument || r.ptr != e)
              throw FlagError(where + " = " + echo(s) + " is not a number; allowed: " + range);
            // A number too small for a double (1e-400) is the 0 it reads as; one too large is out of range.
            std::string as_read;
            if (r.ec == std::errc::result_out_of_range) {
              v = std::strtod(std::string(b, e).c_str(), nullptr);
              if (std::isinf(v)) throw FlagError(where + " = " + echo(s) + " is out of range; allowed: " + range);
              as_read = " (too small for a double: it reads as " + format_double(v) + ")";
            }
            if (!std::isfinite(v) || v < lo || v > hi || (lo_open && v == lo))
              throw FlagError(where + " = " + echo(s) + " is out of range" + as_read + "; allowed: " + range);
            s = format_double(v);  // reads back as the same double
            return "";
          },
          range));
}

CLI::Option* add_choice(CLI::App* cmd, const std::string& flag, std::string& var,
                        const std::string& help, std::vector<std::string> names) {
  const std::string where = "lobefx " + cmd->get_name() + ": " + flag;
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  return cmd->add_option(flag, var, help)
      ->check(CLI::Validator(
          [where, names, list](std::string& s) -> std::string {
            for (const auto& n : names)
              if (s == n) return "";
            throw FlagError(where + " = " + echo(s) + " is unknown; allowed: " + list);
          },
          "one of: " + list));
}

CLI::Option* add_shard(CLI::App* cmd, const std::string& flag, Shard& var, const std::string& help) {
  const std::string where = "lobefx " + cmd->get_name() + ": " + flag;
  const std::string range = "I/N, whole numbers with N in [1, " + to_string(FlagLimits::kShardsMax) +
                            "] and I in [0, N-1]";
  return cmd
      ->add_option_function<std::string>(
          flag,
          [&var](const std::string& s) {  // checked by the transform below
            const auto slash = s.find('/');
            var.index = std::stoull(s.substr(0, slash));
            var.count = std::stoull(s.substr(slash + 1));
          },
          help)
      ->transform(CLI::Validator(
          [where, range](std::string& s) -> std::string {
            const auto slash = s.find('/');
            auto whole = [](const std::string& t) {
              if (t.empty() || t.size() > 18 || t.find_first_not_of("0123456789") != std::string::npos) return -1LL;
              return std::stoll(t);
            };
            if (slash == std::string::npos)
              throw FlagError(where + " = " + echo(s) + " is not I/N; allowed: " + range);
            const long long i = whole(s.substr(0, slash)), n = whole(s.substr(slash + 1));
            if (i < 0 || n < 0)
              throw FlagError(where + " = " + echo(s) + " is not I/N; allowed: " + range);
            if (n < 1 || n > static_cast<long long>(FlagLimits::kShardsMax) || i >= n)
              throw FlagError(where + " = " + echo(s) + " is out of range; allowed: " + range);
            s = std::to_string(i) + "/" + std::to_string(n);
            return "";
          },
          "I/N"));
}

CLI::Option* add_path(CLI::App* cmd, const std::string& flag, std::string& var, const std::string& help,
                      const std::string& allowed) {
  const std::string where = "lobefx " + cmd->get_name() + ": " + flag;
  return cmd->add_option(flag, var, help)
      ->check(CLI::Validator(
          [where, allowed](std::string& s) -> std::string {
            if (s.empty()) throw FlagError(where + " is empty; allowed: " + allowed);
            return "";
          },
          "PATH"));
}

CLI::Option* add_out_dir(CLI::App* cmd, const std::string& flag, std::string& var,
                         const std::string& help) {
  const std::string where = "lobefx " + cmd->get_name() + ": " + flag;
  return cmd->add_option(flag, var, help)
      ->check(CLI::Validator(
          [where](std::string& s) -> std::string {
            namespace fs = std::filesystem;
            std::error_code ec;
            if (s.empty()) throw FlagError(where + " is empty; allowed: a directory path");
            if (fs::exists(s, ec) && !fs::is_directory(s, ec))
              throw FlagError(where + " = " + echo(s) + " exists and is not a directory; allowed: a directory path");
            return "";
          },
          "DIR"));
}

}  // namespace lobefx::cli
