// SPDX-License-Identifier: MIT
#include "h5md_file.hpp"

#include <hdf5.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "version.hpp"

namespace phistar::io {

namespace {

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

void check(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error("HDF5: cannot " + what);
}

Handle group(hid_t parent, const char* name) {
  return Handle(H5Gcreate2(parent, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, std::string("create group ") + name);
}

void write_dataset(hid_t parent, const char* name, hid_t mem_type, hid_t file_type, const std::vector<hsize_t>& dims,
                   const void* data) {
  Handle space(dims.empty() ? H5Screate(H5S_SCALAR) : H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
               H5Sclose, "create dataspace");
  Handle set(H5Dcreate2(parent, name, file_type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose,
             std::string("create dataset ") + name);
  check(H5Dwrite(set, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), std::string("write dataset ") + name);
}

void write_string_attribute(hid_t obj, const char* name, const std::string& value) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "copy string type");
  check(H5Tset_size(type, value.size() + 1), "size string type");
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "create dataspace");
  Handle attr(H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose, std::string("create attribute ") + name);
  check(H5Awrite(attr, type, value.c_str()), std::string("write attribute ") + name);
}

void write_int_attribute(hid_t obj, const char* name, const std::vector<int>& values) {
  const hsize_t n = values.size();
  Handle space(n == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr), H5Sclose, "create dataspace");
  Handle attr(H5Acreate2(obj, name, H5T_STD_I32LE, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
              std::string("create attribute ") + name);
  check(H5Awrite(attr, H5T_NATIVE_INT, values.data()), std::string("write attribute ") + name);
}

void write_string_dataset(hid_t parent, const char* name, const std::string& value) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "copy string type");
  check(H5Tset_size(type, H5T_VARIABLE), "size string type");
  check(H5Tset_cset(type, H5T_CSET_UTF8), "set UTF-8");
  const char* p = value.c_str();
  write_dataset(parent, name, type, type, {}, &p);
}

// ----------------------------------------------------------------- reading

Handle open_dataset(hid_t file, const std::string& path, const std::string& file_name) {
  if (H5Lexists(file, path.c_str(), H5P_DEFAULT) <= 0)
    throw std::runtime_error(file_name + ": not a phistar state file: missing " + path);
  return Handle(H5Dopen2(file, path.c_str(), H5P_DEFAULT), H5Dclose, "open " + path);
}

hsize_t extent(hid_t set, int rank, const std::string& path, const std::string& file_name) {
  Handle space(H5Dget_space(set), H5Sclose, "get dataspace");
  hsize_t dims[2] = {0, 0};
  if (H5Sget_simple_extent_ndims(space) != rank)
    throw std::runtime_error(file_name + ": " + path + " has the wrong rank");
  H5Sget_simple_extent_dims(space, dims, nullptr);
  return dims[0];
}

template <typename T>
std::vector<T> read_vector(hid_t file, const std::string& path, hid_t mem_type, hsize_t expect, int rank,
                           const std::string& file_name) {
  Handle set = open_dataset(file, path, file_name);
  const hsize_t n = extent(set, rank, path, file_name);
  if (expect != 0 && n != expect) throw std::runtime_error(file_name + ": " + path + " has the wrong length");
  std::vector<T> v(static_cast<std::size_t>(n) * (rank == 2 ? 3 : 1));
  check(H5Dread(set, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "read " + path);
  return v;
}

template <typename T>
T read_scalar(hid_t file, const std::string& path, hid_t mem_type, const std::string& file_name) {
  Handle set = open_dataset(file, path, file_name);
  Handle space(H5Dget_space(set), H5Sclose, "get dataspace");
  if (H5Sget_simple_extent_type(space) != H5S_SCALAR) throw std::runtime_error(file_name + ": " + path + " is not a scalar");
  T v{};
  check(H5Dread(set, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, &v), "read " + path);
  return v;
}

std::string read_string_dataset(hid_t file, const std::string& path, const std::string& file_name) {
  Handle set = open_dataset(file, path, file_name);
  Handle type(H5Dget_type(set), H5Tclose, "get type");
  char* p = nullptr;
  Handle mem(H5Tcopy(H5T_C_S1), H5Tclose, "copy string type");
  check(H5Tset_size(mem, H5T_VARIABLE), "size string type");
  check(H5Tset_cset(mem, H5Tget_cset(type)), "set string encoding");
  check(H5Dread(set, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, &p), "read " + path);
  std::string s = p ? p : "";
  Handle space(H5Dget_space(set), H5Sclose, "get dataspace");
  H5Dvlen_reclaim(mem, space, H5P_DEFAULT, &p);
  return s;
}

std::vector<double> flatten(const std::vector<engine::Vec3>& v) {
  std::vector<double> out;
  out.reserve(3 * v.size());
  for (const auto& a : v) out.insert(out.end(), a.begin(), a.end());
  return out;
}

std::vector<engine::Vec3> unflatten(const std::vector<double>& v) {
  std::vector<engine::Vec3> out(v.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
  return out;
}

}  // namespace

void check_writable(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::absolute(fs::path(path)).parent_path();
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw std::runtime_error(path + ": output directory " + dir.string() + " does not exist");
  if (access(dir.c_str(), W_OK) != 0) throw std::runtime_error(path + ": output directory " + dir.string() + " is not writable");
}

void write_state_file(const std::string& path, const StateFile& f) {
  const std::string tmp = path + ".tmp." + std::to_string(getpid());
  const auto& s = f.state;
  const hsize_t n = s.size();
  try {
    Handle file(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose, "create " + tmp);
    {
      Handle h5md = group(file, "h5md");
      write_int_attribute(h5md, "version", {1, 1});
      Handle author = group(h5md, "author");
      write_string_attribute(author, "name", "phistar user");
      Handle creator = group(h5md, "creator");
      write_string_attribute(creator, "name", "phistar");
      write_string_attribute(creator, "version", kVersion);
    }
    {
      Handle particles = group(file, "particles");
      Handle all = group(particles, "all");
      Handle box = group(all, "box");
      write_int_attribute(box, "dimension", {3});
      {
        Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "copy string type");
        check(H5Tset_size(type, 9), "size string type");
        const hsize_t three = 3;
        Handle space(H5Screate_simple(1, &three, nullptr), H5Sclose, "create dataspace");
        Handle attr(H5Acreate2(box, "boundary", type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose, "create boundary");
        const char periodic[3][9] = {"periodic", "periodic", "periodic"};
        check(H5Awrite(attr, type, periodic), "write boundary");
      }
      const double edges[3] = {f.edges[0] > 0.0 ? f.edges[0] : s.box, f.edges[1] > 0.0 ? f.edges[1] : s.box,
                               f.edges[2] > 0.0 ? f.edges[2] : s.box};
      write_dataset(box, "edges", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {3}, edges);
      const auto pos = flatten(s.position), vel = flatten(s.velocity);
      write_dataset(all, "position", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {n, 3}, pos.data());
      write_dataset(all, "velocity", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {n, 3}, vel.data());
      write_dataset(all, "diameter", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {n}, s.diameter.data());
      write_dataset(all, "species", H5T_NATIVE_INT32, H5T_STD_I32LE, {n}, s.species.data());
      write_dataset(all, "id", H5T_NATIVE_INT64, H5T_STD_I64LE, {n}, s.id.data());
      for (const auto& [name, values] : f.grain_values) {
        if (values.size() != n) throw std::runtime_error(path + ": " + name + " has " + std::to_string(values.size()) + " values for " + std::to_string(n) + " grains");
        write_dataset(all, name.c_str(), H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {n}, values.data());
      }
    }
    if (!f.contact_pairs.empty()) {
      Handle contacts = group(file, "contacts");
      const hsize_t nc = f.contact_pairs.size();
      write_dataset(contacts, "pairs", H5T_NATIVE_INT64, H5T_STD_I64LE, {nc, 2}, f.contact_pairs.data());
      write_dataset(contacts, "normal_force", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {nc}, f.contact_force.data());
    }
    {
      Handle obs = group(file, "observables");
      for (const auto& [name, value] : f.observables)
        write_dataset(obs, name.c_str(), H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {}, &value);
      for (const auto& [name, values] : f.observable_arrays)
        write_dataset(obs, name.c_str(), H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {values.size()}, values.data());
    }
    {
      Handle par = group(file, "parameters");
      write_string_dataset(par, "job", f.job_text);
      write_string_dataset(par, "phistar_version", kVersion);
      const int ranks = f.ranks;
      write_dataset(par, "ranks", H5T_NATIVE_INT, H5T_STD_I32LE, {}, &ranks);
    }
    check(H5Fflush(file, H5F_SCOPE_GLOBAL), "flush " + tmp);
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot rename the finished temporary file into place");
  }
}

StateFile read_state_file(const std::string& path) {
  H5E_auto2_t old_func;
  void* old_data;
  H5Eget_auto2(H5E_DEFAULT, &old_func, &old_data);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // our messages, not HDF5's stack dump
  struct Restore {
    H5E_auto2_t f;
    void* d;
    ~Restore() { H5Eset_auto2(H5E_DEFAULT, f, d); }
  } restore{old_func, old_data};
  const hid_t raw = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (raw < 0) throw std::runtime_error(path + ": cannot open as an HDF5 file");
  Handle file(raw, H5Fclose, "open " + path);
  StateFile f;
  auto& s = f.state;
  const auto edges = read_vector<double>(file, "/particles/all/box/edges", H5T_NATIVE_DOUBLE, 3, 1, path);
  f.edges = {edges[0], edges[1], edges[2]};
  s.box = edges[0];  // a DEM state's cell is orthorhombic: f.edges has the three lengths
  s.diameter = read_vector<double>(file, "/particles/all/diameter", H5T_NATIVE_DOUBLE, 0, 1, path);
  const hsize_t n = s.diameter.size();
  s.position = unflatten(read_vector<double>(file, "/particles/all/position", H5T_NATIVE_DOUBLE, n, 2, path));
  s.velocity = unflatten(read_vector<double>(file, "/particles/all/velocity", H5T_NATIVE_DOUBLE, n, 2, path));
  s.species = read_vector<std::int32_t>(file, "/particles/all/species", H5T_NATIVE_INT32, n, 1, path);
  s.id = read_vector<std::int64_t>(file, "/particles/all/id", H5T_NATIVE_INT64, n, 1, path);
  f.job_text = read_string_dataset(file, "/parameters/job", path);
  f.ranks = read_scalar<int>(file, "/parameters/ranks", H5T_NATIVE_INT, path);
  Handle obs(H5Gopen2(file, "/observables", H5P_DEFAULT), H5Gclose, "open /observables");
  H5G_info_t info;
  check(H5Gget_info(obs, &info), "list /observables");
  for (hsize_t k = 0; k < info.nlinks; ++k) {
    char name[256];
    H5Lget_name_by_idx(obs, ".", H5_INDEX_NAME, H5_ITER_INC, k, name, sizeof name, H5P_DEFAULT);
    const std::string at = std::string("/observables/") + name;
    Handle set = open_dataset(file, at, path);
    Handle space(H5Dget_space(set), H5Sclose, "get dataspace");
    if (H5Sget_simple_extent_type(space) == H5S_SCALAR) f.observables[name] = read_scalar<double>(file, at, H5T_NATIVE_DOUBLE, path);
    else f.observable_arrays[name] = read_vector<double>(file, at, H5T_NATIVE_DOUBLE, 0, 1, path);
  }
  return f;
}

}  // namespace phistar::io
