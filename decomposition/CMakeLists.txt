# SPDX-License-Identifier: MIT
# phistar_decomposition: the only target that includes mpi.h directly (communicator.cpp), plus the partitions
# (rank grid, METIS blocks) and the DEM stage's MPI Domain built on it.
add_library(phistar_decomposition communicator.cpp partition.cpp metis_partition.cpp partition_setup.cpp mpi_domain.cpp gather.cpp gid_blocks.cpp)
target_include_directories(phistar_decomposition PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(phistar_decomposition PUBLIC phistar_engine PRIVATE MPI::MPI_CXX METIS::METIS)
