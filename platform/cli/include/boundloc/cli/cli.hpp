// SPDX-License-Identifier: Apache-2.0
/// \file
/// The command-line convention of boundloc's executables (boundloc-node and the host
/// tools), on CLI11: `--help` prints the options on stdout and exits 0; a usage error
/// prints "TOOL: OPTION: what is wrong" on stderr and exits 2; numbers are checked
/// (decimal, finite, in range) before the tool does anything.
#pragma once

#include <CLI/CLI.hpp>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>

namespace boundloc::cli {

inline constexpr int kExitUsage = 2;  ///< bad command line (or bad input, per tool)

/// Check of an integer option: optional '-' and decimal digits only, within [lo, hi].
/// The text is rewritten in canonical decimal, so "010" means 10 (CLI11 alone reads
/// it as octal). Use with `->transform(...)`.
template <class T>
CLI::Validator integer(T lo, T hi = std::numeric_limits<T>::max()) {
  static_assert(std::is_integral_v<T>);
  const std::string range =
      hi == std::numeric_limits<T>::max() ? ">= " + std::to_string(lo) : std::to_string(lo) + ".." + std::to_string(hi);
  return CLI::Validator(
      [lo, hi, range](std::string& s) -> std::string {
        const std::string bad = "'" + s + "' is not an integer " + range;
        const std::size_t first = !s.empty() && s[0] == '-' ? 1 : 0;
        if (s.size() == first || s.find_first_not_of("0123456789", first) != std::string::npos) return bad;
        errno = 0;
        if (first == 1) {
          const long long v = std::strtoll(s.c_str(), nullptr, 10);
          if (errno != 0 || std::cmp_less(v, lo) || std::cmp_greater(v, hi)) return bad;
          s = std::to_string(v);
        } else {
          const unsigned long long v = std::strtoull(s.c_str(), nullptr, 10);
          if (errno != 0 || std::cmp_less(v, lo) || std::cmp_greater(v, hi)) return bad;
          s = std::to_string(v);
        }
        return {};
      },
      range);
}

/// Check of a real option: a finite number, lo <= x and x <= hi (strict when open).
inline CLI::Validator real(double lo, double hi = std::numeric_limits<double>::infinity(), bool lo_open = false,
                           bool hi_open = false) {
  auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return std::string(b);
  };
  std::string range = (lo_open ? "> " : ">= ") + num(lo);
  if (std::isfinite(hi)) range += (hi_open ? " and < " : " and <= ") + num(hi);
  return CLI::Validator(
      [lo, hi, lo_open, hi_open, range](const std::string& s) -> std::string {
        char* end = nullptr;
        errno = 0;
        const double v = std::strtod(s.c_str(), &end);
        const bool ok = !s.empty() && s[0] != ' ' && end == s.c_str() + s.size() && errno == 0 && std::isfinite(v) &&
                        (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
        return ok ? std::string() : "'" + s + "' is not a number " + range;
      },
      range);
}

/// Check of a real option: a finite number > 0.
inline CLI::Validator positive() { return real(0, std::numeric_limits<double>::infinity(), true); }

/// Adds a checked option that shows its default: `--seed S  random seed (>= 0; default 1)`.
/// Integer options take their check as a transform (it rewrites the text in decimal).
template <class T>
CLI::Option* checked(CLI::App& app, const std::string& name, T& value, const std::string& help,
                     const std::string& value_name, const CLI::Validator& valid) {
  CLI::Option* opt = app.add_option(name, value, help)->type_name(value_name);
  if constexpr (std::is_integral_v<T>) opt->transform(valid);
  else opt->check(valid);
  return opt->capture_default_str();
}

/// Prints "TOOL: message" and a pointer to --help on stderr; returns kExitUsage. For
/// the checks a tool makes after parsing (options that need each other, ...).
inline int usage_error(const CLI::App& app, const std::string& message) {
  std::fprintf(stderr, "%s: %s\nRun '%s --help' for the options.\n", app.get_name().c_str(), message.c_str(),
               app.get_name().c_str());
  return kExitUsage;
}

/// The help layout: "--seed S   random seed (>= 0; default 1)": the option's checks and
/// default in words after its description rather than glued to its value's name. An
/// option whose value's name has a ':' sets it with option_text() (no checks shown).
class Formatter : public CLI::Formatter {
 public:
  std::string make_option_opts(const CLI::Option* opt) const override {
    if (!opt->get_option_text().empty()) return " " + opt->get_option_text();
    if (opt->get_type_size() == 0) return {};
    const std::string full = opt->get_type_name();
    std::string out = " " + full.substr(0, full.find(':'));
    if (opt->get_expected_max() == CLI::detail::expected_max_vector_size) out += " ...";
    return out;
  }
  std::string make_option_desc(const CLI::Option* opt) const override {
    std::string notes;
    const std::string full = opt->get_option_text().empty() ? opt->get_type_name() : std::string();
    for (std::size_t p = full.find(':'); p != std::string::npos;) {
      const std::size_t q = full.find(':', p + 1);
      notes += (notes.empty() ? "" : "; ") + full.substr(p + 1, q == std::string::npos ? q : q - p - 1);
      p = q;
    }
    if (opt->get_required() && opt->get_type_size() != 0)
      notes += (notes.empty() ? "" : "; ") + std::string("required");
    if (!opt->get_default_str().empty()) notes += (notes.empty() ? "" : "; ") + ("default " + opt->get_default_str());
    return opt->get_description() + (notes.empty() ? "" : " (" + notes + ")");
  }
};

/// Parses the command line. Returns the exit status when the tool is to stop now (0
/// after --help, kExitUsage after a usage error, reported on stderr), nullopt otherwise.
inline std::optional<int> parse(CLI::App& app, int argc, const char* const* argv) {
  app.formatter(std::make_shared<Formatter>());
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) sub->formatter(app.get_formatter());
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) {
      std::fflush(stderr);
      return app.exit(e);  // --help: the options on stdout
    }
    return usage_error(app, e.what());
  }
  return std::nullopt;
}

}  // namespace boundloc::cli
