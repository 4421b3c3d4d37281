# SPDX-License-Identifier: MIT
add_executable(bench_ls bench_ls.cpp)
target_link_libraries(bench_ls PRIVATE phistar_engine)
