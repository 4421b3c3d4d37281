# SPDX-License-Identifier: MIT
add_executable(bench_ls bench_ls.cpp)
target_link_libraries(bench_ls PRIVATE phistar_engine)
add_executable(bench_dem bench_dem.cpp)
target_link_libraries(bench_dem PRIVATE phistar_decomposition phistar_engine)
