// SPDX-License-Identifier: MIT
/// Text outputs (result.json, series.csv, sweep.csv, exports, XDMF) written atomically: to
/// PATH.tmp, flushed, then renamed over PATH, so a reader sees the old file or the whole new one.
#pragma once

#include <string>

namespace phistar::io {

/// Throws std::runtime_error naming the file when it cannot be written or renamed.
void write_text_atomically(const std::string& path, const std::string& text);

}  // namespace phistar::io
