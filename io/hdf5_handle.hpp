// SPDX-License-Identifier: MIT
/// Internal to io/: an owning HDF5 identifier and the small helpers the state and trajectory
/// writers share.
#pragma once

#include <hdf5.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "provenance.hpp"

namespace phistar::io::hdf5 {

/// Owns one HDF5 identifier and closes it with the matching function.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t), const std::string& what) : id_(id), close_(close) {
    if (id_ < 0) throw std::runtime_error("HDF5: cannot " + what);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  operator hid_t() const { return id_; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

inline void check(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error("HDF5: cannot " + what);
}

inline Handle group(hid_t parent, const char* name) {
  return Handle(H5Gcreate2(parent, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                std::string("create group ") + name);
}

/// Where one process's data go in a (possibly collective) write: its grain and contact rows, the
/// transfer list, whether it writes the shared part. A serial write is the one process holding
/// everything.
struct Target {
  hid_t dxpl = H5P_DEFAULT;
  bool first = true;
  hsize_t first_row = 0, rows = 0, total_rows = 0, first_contact = 0, contacts = 0,
          total_contacts = 0;
};

/// A dataset of `total` rows of `cols` values (cols 0: 1-D; `scalar`: one value), of which this
/// process writes rows [first, first + count) from `data` (count may be 0: it still takes part in
/// the collective calls).
void write_rows(hid_t parent, const char* name, hid_t mem_type, hid_t file_type, hsize_t total,
                hsize_t cols, hsize_t first, hsize_t count, const void* data, const Target& t,
                bool scalar = false);
/// A dataset of the shared part (dims empty: a scalar), written by the first process only.
void write_dataset(hid_t parent, const char* name, hid_t mem_type, hid_t file_type,
                   const std::vector<hsize_t>& dims, const void* data, const Target& t);
void write_string_dataset(hid_t parent, const char* name, const std::string& value,
                          const Target& t);
void write_h5md_header(hid_t file);
/// /parameters/{phistar_version, git_revision, git_dirty, build_flags} into `parameters`.
void write_provenance(hid_t parameters, const Provenance& p, const Target& t);
void write_box_attributes(hid_t box);

}  // namespace phistar::io::hdf5
