# SPDX-License-Identifier: MIT
# Finds every dependency from Debian 12 packages and stops with the package to install when one is missing.

macro(phistar_missing what debian_pkg)
  message(FATAL_ERROR "phistar: ${what} not found. On Debian 12 install it with:  apt-get install ${debian_pkg}")
endmacro()

find_package(MPI COMPONENTS C CXX)
if(NOT MPI_FOUND)
  phistar_missing("MPI (Open MPI)" "libopenmpi-dev openmpi-bin")
endif()

# Debian installs the parallel HDF5 under /usr/include/hdf5/openmpi; prefer it over the serial flavour.
set(HDF5_PREFER_PARALLEL TRUE)
find_package(HDF5 COMPONENTS C)
if(NOT HDF5_FOUND)
  phistar_missing("HDF5" "libhdf5-openmpi-dev")
endif()
if(NOT HDF5_IS_PARALLEL)
  phistar_missing("a parallel (MPI) build of HDF5 (found a serial one: ${HDF5_INCLUDE_DIRS})" "libhdf5-openmpi-dev")
endif()

find_package(Eigen3 3.3 NO_MODULE)
if(NOT Eigen3_FOUND)
  phistar_missing("Eigen3" "libeigen3-dev")
endif()

find_package(METIS)
if(NOT METIS_FOUND)
  phistar_missing("METIS" "libmetis-dev")
endif()

find_package(tomlplusplus 3)
if(NOT tomlplusplus_FOUND)
  phistar_missing("toml++" "libtomlplusplus-dev")
endif()

find_package(CLI11 2)
if(NOT CLI11_FOUND)
  phistar_missing("CLI11" "libcli11-dev")
endif()

find_package(nlohmann_json 3)
if(NOT nlohmann_json_FOUND)
  phistar_missing("nlohmann-json" "nlohmann-json3-dev")
endif()

if(PHISTAR_BUILD_TESTS)
  find_package(GTest)
  if(NOT GTest_FOUND)
    phistar_missing("GoogleTest" "libgtest-dev")
  endif()
endif()
