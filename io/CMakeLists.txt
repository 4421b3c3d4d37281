# SPDX-License-Identifier: MIT
# phistar_io: job files (toml++), HDF5 state files and checkpoints (parallel HDF5: collective writes
# of DEM states, serial for seeds), XDMF sidecars, the files of a run's folder, provenance.
string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type)
list(JOIN PHISTAR_FP_FLAGS " " fp_flags)
set(PHISTAR_BUILD_FLAGS "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}, ${CMAKE_BUILD_TYPE}: ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${build_type}} ${fp_flags} -march=${PHISTAR_ARCH}")
if(PHISTAR_SANITIZE)
  string(APPEND PHISTAR_BUILD_FLAGS " -fsanitize=address,undefined")
endif()
string(REGEX REPLACE "  +" " " PHISTAR_BUILD_FLAGS "${PHISTAR_BUILD_FLAGS}")
# The revision is read at every build (a target always runs), the source rewritten only if it changed.
set(revision_source ${CMAKE_CURRENT_BINARY_DIR}/provenance_this_build.cpp)
add_custom_target(phistar_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${revision_source}
          -DVERSION=${PROJECT_VERSION} "-DFLAGS=${PHISTAR_BUILD_FLAGS}"
          -P ${PROJECT_SOURCE_DIR}/cmake/PhistarRevision.cmake
  BYPRODUCTS ${revision_source}
  COMMENT "phistar: reading the git revision")
add_library(phistar_io job.cpp job_schema.cpp job_sweep.cpp job_identity.cpp checkpoint_file.cpp sample_files.cpp
            h5md_file.cpp hdf5_errors.cpp disk_reservation.cpp state_validation.cpp xdmf.cpp trajectory_file.cpp
            text_file.cpp provenance.cpp ${revision_source})
add_dependencies(phistar_io phistar_revision)
target_include_directories(phistar_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(phistar_io PUBLIC phistar_engine phistar_decomposition
                      PRIVATE tomlplusplus::tomlplusplus HDF5::HDF5 MPI::MPI_C)
