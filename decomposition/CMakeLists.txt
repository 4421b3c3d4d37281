# SPDX-License-Identifier: MIT
# phistar_decomposition: the only target that includes mpi.h directly.
add_library(phistar_decomposition communicator.cpp)
target_include_directories(phistar_decomposition PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(phistar_decomposition PUBLIC phistar_engine PRIVATE MPI::MPI_CXX)
target_compile_options(phistar_decomposition PRIVATE -Wall -Wextra)
