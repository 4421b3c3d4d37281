// SPDX-License-Identifier: MIT
/// XDMF 3 sidecars: a small XML file next to an H5MD state that tells ParaView (and VisIt) where
/// the grains are in the HDF5 file — the positions as a poly-vertex point set with diameter,
/// species, id and any extra per-grain values as point attributes, and the periodic cell as a
/// hexahedron — so the state opens directly (spheres via the Point Gaussian representation scaled
/// by diameter). The data stay in the HDF5 file.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hard_sphere_state.hpp"

namespace phistar::io {

/// Writes `xdmf_path` atomically, pointing at `h5_path` (written relative to the sidecar's folder
/// when they share it): `grains` rows, cell `edges`, and the extra 1-D per-grain datasets
/// /particles/all/<name> for `extra`.
void write_xdmf_sidecar(const std::string& xdmf_path, const std::string& h5_path,
                        std::uint64_t grains, const engine::Vec3& edges,
                        const std::vector<std::string>& extra);

}  // namespace phistar::io
