// SPDX-License-Identifier: MIT
#include "provenance.hpp"

namespace phistar::io {

std::string describe(const Provenance& p) {
  const std::string rev = p.revision.size() > 12 ? p.revision.substr(0, 12) : p.revision;
  return p.version + ", git " + rev + (p.dirty ? " (dirty)" : "");
}

}  // namespace phistar::io
