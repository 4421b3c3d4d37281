// SPDX-License-Identifier: MIT
#include "hdf5_errors.hpp"

#include <hdf5.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>

namespace phistar::io {

namespace {

std::mutex recorded_mutex;
std::string recorded;

herr_t record_stack(hid_t stack, void*) {
  char* text = nullptr;
  std::size_t size = 0;
  if (std::FILE* mem = open_memstream(&text, &size)) {
    H5Eprint2(stack, mem);
    std::fclose(mem);
    const std::lock_guard<std::mutex> lock(recorded_mutex);
    if (recorded.size() < (1u << 20)) recorded.append(text, size);  // (bounded)
    std::free(text);
  }
  return 0;
}

}  // namespace

void redirect_hdf5_errors() { H5Eset_auto2(H5E_DEFAULT, record_stack, nullptr); }

std::string take_hdf5_errors() {
  const std::lock_guard<std::mutex> lock(recorded_mutex);
  std::string out;
  out.swap(recorded);
  return out;
}

std::string save_hdf5_errors(const std::string& dir) {
  const std::string stack = take_hdf5_errors();
  if (stack.empty()) return "";
  const std::string log = (std::filesystem::path(dir) / "hdf5-errors.log").string();
  std::ofstream out(log, std::ios::app);
  out << "---- process " << getpid() << "\n" << stack;
  out.flush();
  return out ? " (HDF5's error stack: " + log + ")" : "";
}

}  // namespace phistar::io
