# SPDX-License-Identifier: MIT
# phistar_io: job files (toml++) and HDF5 state files (parallel HDF5: collective writes of DEM states, serial for seeds), XDMF sidecars.
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.hpp @ONLY)
add_library(phistar_io job.cpp job_schema.cpp job_sweep.cpp h5md_file.cpp xdmf.cpp trajectory_file.cpp text_file.cpp)
target_include_directories(phistar_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(phistar_io PUBLIC phistar_engine phistar_decomposition PRIVATE tomlplusplus::tomlplusplus HDF5::HDF5 MPI::MPI_C)
