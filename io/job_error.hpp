// SPDX-License-Identifier: MIT
/// The one error a user sees for a bad job file: file, line, key, value and what is allowed, on one
/// line. Everything that rejects input throws this; the application prints what() and exits with
/// status 2.
#pragma once

#include <charconv>
#include <stdexcept>
#include <string>

namespace phistar::io {

/// Shortest text that reads back as the same double (0.05, not 0.050000000000000003), for messages.
inline std::string format_number(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

class JobError : public std::runtime_error {
 public:
  JobError(const std::string& file, long line, const std::string& key, const std::string& value,
           const std::string& allowed)
      : std::runtime_error(format(file, line, key, value, allowed)) {}

 private:
  static std::string format(const std::string& file, long line, const std::string& key,
                            const std::string& value, const std::string& allowed) {
    std::string s = file + ":" + std::to_string(line) + ": ";
    if (!key.empty()) s += "key '" + key + "'";
    if (!value.empty()) s += " = " + value;
    if (!key.empty() || !value.empty()) s += ": ";
    return s + allowed;
  }
};

}  // namespace phistar::io
