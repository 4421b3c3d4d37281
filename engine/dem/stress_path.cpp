// SPDX-License-Identifier: MIT
#include "dem/stress_path.hpp"

#include <stdexcept>

namespace phistar::engine::dem {

std::optional<double> StressPath::next_ratio() const {
  if (has_unstable_) {
    if (bisections_ >= o_.refinements) return std::nullopt;
    return 0.5 * (stable_ + unstable_);
  }
  const double r = 1.0 + static_cast<double>(regular_ + 1) * o_.ratio_step;
  // (a relative slack so that max_ratio = 1 + k ΔR is itself tried despite round-off)
  if (r > o_.max_ratio * (1.0 + 1e-12)) return std::nullopt;
  return r;
}

void StressPath::record(bool stable) {
  const std::optional<double> r = next_ratio();
  if (!r) throw std::logic_error("StressPath::record: the path is over");
  ++tried_;
  if (has_unstable_) ++bisections_;
  if (stable) {
    stable_ = *r;
    if (!has_unstable_) ++regular_;
  } else {
    unstable_ = *r, has_unstable_ = true;
  }
}

std::optional<double> StressPath::first_unstable() const {
  if (!has_unstable_) return std::nullopt;
  return unstable_;
}

std::vector<double> StressPath::save() const {
  return {static_cast<double>(tried_), static_cast<double>(regular_),   stable_, unstable_,
          has_unstable_ ? 1.0 : 0.0,   static_cast<double>(bisections_)};
}

StressPath StressPath::restore(const StressPathOptions& options, const std::vector<double>& v) {
  if (v.size() != 6 || v[0] < 0 || v[1] < 0 || v[1] > v[0] || (v[4] != 0.0 && v[4] != 1.0) ||
      v[5] < 0 || v[5] > options.refinements || !(v[2] >= 1.0))
    throw std::runtime_error("a stress path's saved state is inconsistent");
  StressPath p(options);
  p.tried_ = static_cast<std::size_t>(v[0]), p.regular_ = static_cast<std::size_t>(v[1]);
  p.stable_ = v[2], p.unstable_ = v[3], p.has_unstable_ = v[4] == 1.0;
  p.bisections_ = static_cast<int>(v[5]);
  return p;
}

}  // namespace phistar::engine::dem
