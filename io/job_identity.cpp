// SPDX-License-Identifier: MIT
#include "job_identity.hpp"

#include <cstdint>
#include <cstdio>
#include <map>
#include <sstream>
#include <utility>

namespace phistar::io {

namespace {

/// The "key = value" lines of a rendered job, as table.key → value; the n-th table of an array of
/// tables ([[system.species]]) is table[n].
std::vector<std::pair<std::string, std::string>> keyed_lines(const std::string& toml) {
  std::vector<std::pair<std::string, std::string>> out;
  std::map<std::string, int> arrays;
  std::istringstream in(toml);
  std::string table;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("[[", 0) == 0) {
      const std::string name = line.substr(2, line.find("]]") - 2);
      table = name + "[" + std::to_string(arrays[name]++) + "]";
    } else if (line.rfind('[', 0) == 0) {
      table = line.substr(1, line.find(']') - 1);
    } else if (const auto eq = line.find(" = "); eq != std::string::npos) {
      out.emplace_back(table + "." + line.substr(0, eq), line.substr(eq + 3));
    }
  }
  return out;
}

}  // namespace

std::string identity_digest(const Job& j) {
  std::uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a offset basis and prime
  for (unsigned char c : j.restart_identity()) h = (h ^ c) * 0x100000001b3ull;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::vector<std::string> identity_differences(const Job& a, const Job& b) {
  const auto la = keyed_lines(a.restart_identity()), lb = keyed_lines(b.restart_identity());
  std::map<std::string, std::string> mb(lb.begin(), lb.end());
  std::map<std::string, std::string> ma(la.begin(), la.end());
  std::vector<std::string> out;
  for (const auto& [key, value] : la) {
    const auto it = mb.find(key);
    if (it == mb.end())
      out.push_back(key + " = " + value + " vs (absent)");
    else if (it->second != value)
      out.push_back(key + " = " + value + " vs " + it->second);
  }
  for (const auto& [key, value] : lb)
    if (!ma.count(key)) out.push_back(key + " = (absent) vs " + value);
  return out;
}

}  // namespace phistar::io
