// SPDX-License-Identifier: MIT
// Test inputs kept as files under tests/data/ (ctest sets PHISTAR_SOURCE_DIR; a test run by hand
// from the source tree finds them too).
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace phistar::testing {

inline std::filesystem::path source_dir() {
  const char* s = std::getenv("PHISTAR_SOURCE_DIR");
  return s ? std::filesystem::path(s) : std::filesystem::path(".");
}

/// tests/data/<relative>, e.g. "jobs/species.toml".
inline std::filesystem::path fixture(const std::string& relative) {
  return source_dir() / "tests/data" / relative;
}

/// The text of a fixture (empty when it cannot be read: the test then fails on its content).
inline std::string fixture_text(const std::string& relative) {
  std::ifstream in(fixture(relative), std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace phistar::testing
