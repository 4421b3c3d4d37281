// SPDX-License-Identifier: MIT
/// The one error a user sees for a bad job file: file, line, key, value and what is allowed, on one line.
/// Everything that rejects input throws this; the application prints what() and exits with status 2.
#pragma once

#include <stdexcept>
#include <string>

namespace phistar::io {

class JobError : public std::runtime_error {
 public:
  JobError(const std::string& file, long line, const std::string& key, const std::string& value,
           const std::string& allowed)
      : std::runtime_error(format(file, line, key, value, allowed)) {}

 private:
  static std::string format(const std::string& file, long line, const std::string& key, const std::string& value,
                            const std::string& allowed) {
    std::string s = file + ":" + std::to_string(line) + ": ";
    if (!key.empty()) s += "key '" + key + "'";
    if (!value.empty()) s += " = " + value;
    if (!key.empty() || !value.empty()) s += ": ";
    return s + allowed;
  }
};

}  // namespace phistar::io
