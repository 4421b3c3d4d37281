// SPDX-License-Identifier: MIT
#include "trajectory_file.hpp"

#include "mpi_handle.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <span>

#include "disk_reservation.hpp"
#include "hdf5_handle.hpp"

namespace phistar::io {

namespace {
using hdf5::check;
using hdf5::group;
using hdf5::Handle;

/// MPI-IO access and collective transfers for the slice's communicator.
struct Access {
  Handle fapl{H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "create file access list"};
  Handle dxpl{H5Pcreate(H5P_DATASET_XFER), H5Pclose, "create transfer list"};
  explicit Access(const FileSlice& slice) {
    check(H5Pset_fapl_mpio(fapl, decomposition::native(*slice.comm), MPI_INFO_NULL), "use MPI-IO");
    check(H5Pset_dxpl_mpio(dxpl, H5FD_MPIO_COLLECTIVE), "use collective transfers");
  }
};

/// An extendible dataset of frames: [0][shape…], chunked one frame at a time (at least 64 values
/// per chunk).
void frames_dataset(hid_t parent, const char* name, hid_t type, std::vector<hsize_t> shape) {
  std::vector<hsize_t> dims{0}, max{H5S_UNLIMITED}, chunk{1};
  hsize_t per_frame = 1;
  for (hsize_t d : shape) dims.push_back(d), max.push_back(d), chunk.push_back(d), per_frame *= d;
  if (per_frame < 64) chunk[0] = 64 / per_frame;
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), max.data()), H5Sclose,
               "create dataspace");
  Handle plist(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "create dataset property list");
  check(H5Pset_chunk(plist, static_cast<int>(chunk.size()), chunk.data()), "set chunks");
  Handle set(H5Dcreate2(parent, name, type, space, H5P_DEFAULT, plist, H5P_DEFAULT), H5Dclose,
             std::string("create dataset ") + name);
}

/// An H5MD time-dependent element: a group with step, time and value.
void element(hid_t parent, const char* name, std::vector<hsize_t> shape) {
  Handle g = group(parent, name);
  frames_dataset(g, "step", H5T_STD_I64LE, {});
  frames_dataset(g, "time", H5T_IEEE_F64LE, {});
  frames_dataset(g, "value", H5T_IEEE_F64LE, std::move(shape));
}

/// Extends `path`'s dataset to `frames` frames (collective) and writes frame `frame`: this
/// process's `count` rows from `first` of it (count 0: nothing, still collective).
void put(hid_t file, const std::string& path, hsize_t frames, hsize_t frame, hsize_t first,
         hsize_t count, hid_t mem_type, const void* data, hid_t dxpl) {
  Handle set(H5Dopen2(file, path.c_str(), H5P_DEFAULT), H5Dclose, "open " + path);
  Handle space0(H5Dget_space(set), H5Sclose, "get dataspace");
  const int rank = H5Sget_simple_extent_ndims(space0);
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space0, dims.data(), nullptr);
  dims[0] = frames;
  check(H5Dset_extent(set, dims.data()), "extend " + path);
  Handle space(H5Dget_space(set), H5Sclose, "get dataspace");
  std::vector<hsize_t> start(dims.size(), 0), block(dims.begin(), dims.end());
  start[0] = frame, block[0] = 1;
  if (rank > 1) start[1] = first, block[1] = count;
  std::vector<hsize_t> mem_dims(block.begin(), block.end());
  if (rank > 1 && count == 0) mem_dims[1] = 1;
  Handle mem(H5Screate_simple(rank, mem_dims.data(), nullptr), H5Sclose, "create dataspace");
  if (count == 0) {
    check(H5Sselect_none(space), "select nothing");
    check(H5Sselect_none(mem), "select nothing");
  } else {
    check(H5Sselect_hyperslab(space, H5S_SELECT_SET, start.data(), nullptr, block.data(), nullptr),
          "select " + path);
  }
  check(H5Dwrite(set, mem_type, mem, space, dxpl, data), "write " + path);
}

hsize_t frames_of(hid_t file, const std::string& path) {
  Handle set(H5Dopen2(file, path.c_str(), H5P_DEFAULT), H5Dclose, "open " + path);
  Handle space(H5Dget_space(set), H5Sclose, "get dataspace");
  hsize_t dims[3] = {0, 0, 0};
  H5Sget_simple_extent_dims(space, dims, nullptr);
  return dims[0];
}

const char* const kElements[] = {"/particles/all/position", "/particles/all/box/edges",
                                 "/observables/packing_fraction", "/observables/stress"};
}  // namespace

void create_trajectory(const std::string& path, const FileSlice& slice,
                       const TrajectoryGrains& rows, const std::string& job_text) {
  const std::string tmp = path + ".tmp";
  try {
    Access access(slice);
    Handle file(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access.fapl), H5Fclose,
                "create " + tmp);
    std::string no_room;  // (disk_reservation.hpp)
    if (slice.first)
      no_room = reserve_file_space(tmp, 0, 20 * slice.total_rows + job_text.size() + (256u << 10));
    if (slice.comm->any(!no_room.empty()))
      throw NoRoomError(path + ": " + (no_room.empty() ? "no room on the disk" : no_room));
    hdf5::Target t;
    t.dxpl = access.dxpl, t.first = slice.first;
    hdf5::write_h5md_header(file);
    Handle particles = group(file, "particles");
    Handle all = group(particles, "all");
    Handle box = group(all, "box");
    hdf5::write_box_attributes(box);
    element(box, "edges", {3});
    element(all, "position", {slice.total_rows, 3});
    const hsize_t n = slice.total_rows, first = slice.first_row, count = rows.id.size();
    hdf5::write_rows(all, "diameter", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, n, 0, first, count,
                     rows.diameter.data(), t);
    hdf5::write_rows(all, "species", H5T_NATIVE_INT32, H5T_STD_I32LE, n, 0, first, count,
                     rows.species.data(), t);
    hdf5::write_rows(all, "id", H5T_NATIVE_INT64, H5T_STD_I64LE, n, 0, first, count, rows.id.data(),
                     t);
    Handle obs = group(file, "observables");
    element(obs, "packing_fraction", {});
    element(obs, "stress", {3, 3});
    Handle par = group(file, "parameters");
    hdf5::write_string_dataset(par, "job", job_text, t);
    hdf5::write_provenance(par, this_build(), t);
  } catch (const NoRoomError&) {  // (the file is closed by now)
    if (slice.first) std::remove(tmp.c_str());
    throw;
  }
  std::int32_t renamed = 1;
  if (slice.first) release_file_space(tmp);
  if (slice.first && std::rename(tmp.c_str(), path.c_str()) != 0) renamed = 0;
  slice.comm->broadcast(std::span<std::int32_t>(&renamed, 1));
  if (!renamed) throw std::runtime_error(path + ": cannot rename the new trajectory into place");
}

namespace {
/// One frame, appended by every writer (the file closed on return).
void write_frame(const std::string& path, const FileSlice& slice, const TrajectoryFrame& f) {
  Access access(slice);
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDWR, access.fapl), H5Fclose, "open " + path);
  const hsize_t frame = frames_of(file, "/particles/all/position/value"), frames = frame + 1;
  const hsize_t mine = slice.first ? 1 : 0;
  std::vector<double> flat;
  for (const auto& p : f.position) flat.insert(flat.end(), p.begin(), p.end());
  for (const char* e : kElements) {
    const std::string at(e);
    put(file, at + "/step", frames, frame, 0, mine, H5T_NATIVE_INT64, &f.step, access.dxpl);
    put(file, at + "/time", frames, frame, 0, mine, H5T_NATIVE_DOUBLE, &f.time, access.dxpl);
  }
  put(file, "/particles/all/position/value", frames, frame, slice.first_row, f.position.size(),
      H5T_NATIVE_DOUBLE, flat.data(), access.dxpl);
  put(file, "/particles/all/box/edges/value", frames, frame, 0, mine ? 3 : 0, H5T_NATIVE_DOUBLE,
      f.edges.data(), access.dxpl);
  put(file, "/observables/packing_fraction/value", frames, frame, 0, mine, H5T_NATIVE_DOUBLE,
      &f.packing_fraction, access.dxpl);
  put(file, "/observables/stress/value", frames, frame, 0, mine ? 3 : 0, H5T_NATIVE_DOUBLE,
      f.stress.data(), access.dxpl);
  check(H5Fflush(file, H5F_SCOPE_GLOBAL), "flush " + path);
}
}  // namespace

void append_trajectory_frame(const std::string& path, const FileSlice& slice,
                             const TrajectoryFrame& f) {
  // Room for the frame (twice its data, for the chunks and B-tree nodes it may add) past the
  // file's end before HDF5 writes any of it (disk_reservation.hpp); given back once it is closed.
  std::string no_room;
  if (slice.first) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(path, ec);
    no_room =
        reserve_file_space(path, ec ? 0 : size, 2 * (24 * slice.total_rows + 256) + (64u << 10));
    if (!no_room.empty()) release_file_space(path);
  }
  if (slice.comm->any(!no_room.empty()))
    throw NoRoomError(path + ": " + (no_room.empty() ? "no room on the disk" : no_room));
  write_frame(path, slice, f);
  if (slice.first) release_file_space(path);
}

std::uint64_t truncate_trajectory(const std::string& path, std::int64_t last_step) {
  H5E_auto2_t func;
  void* data;
  H5Eget_auto2(H5E_DEFAULT, &func, &data);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  struct Restore {
    H5E_auto2_t f;
    void* d;
    ~Restore() { H5Eset_auto2(H5E_DEFAULT, f, d); }
  } restore{func, data};
  const hid_t raw = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (raw < 0) throw std::runtime_error(path + ": cannot open as an HDF5 file");
  Handle file(raw, H5Fclose, "open " + path);
  // A run killed while appending a frame may have extended some datasets and not the others: the
  // frames every dataset holds are the complete ones.
  hsize_t frames = ~hsize_t{0};
  for (const char* e : kElements)
    for (const char* part : {"/step", "/time", "/value"})
      frames = std::min(frames, frames_of(file, std::string(e) + part));
  const std::string steps_path = "/particles/all/position/step";
  std::vector<std::int64_t> steps(frames);
  if (frames) {
    Handle set(H5Dopen2(file, steps_path.c_str(), H5P_DEFAULT), H5Dclose, "open " + steps_path);
    Handle space(H5Dget_space(set), H5Sclose, "get dataspace");
    const hsize_t start = 0;
    check(H5Sselect_hyperslab(space, H5S_SELECT_SET, &start, nullptr, &frames, nullptr),
          "select steps");
    Handle mem(H5Screate_simple(1, &frames, nullptr), H5Sclose, "create dataspace");
    check(H5Dread(set, H5T_NATIVE_INT64, mem, space, H5P_DEFAULT, steps.data()),
          "read " + steps_path);
  }
  hsize_t keep = 0;
  while (keep < frames && steps[keep] <= last_step) ++keep;
  for (const char* e : kElements)
    for (const char* part : {"/step", "/time", "/value"}) {
      const std::string at = std::string(e) + part;
      Handle set(H5Dopen2(file, at.c_str(), H5P_DEFAULT), H5Dclose, "open " + at);
      Handle space(H5Dget_space(set), H5Sclose, "get dataspace");
      hsize_t dims[4] = {0, 0, 0, 0};
      H5Sget_simple_extent_dims(space, dims, nullptr);
      dims[0] = keep;
      check(H5Dset_extent(set, dims), "shrink " + at);
    }
  return keep;
}

}  // namespace phistar::io
