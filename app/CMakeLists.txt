# SPDX-License-Identifier: MIT
add_executable(phistar main.cpp seed_command.cpp run_command.cpp statistics_report.cpp stats_command.cpp state_output.cpp checkpoint.cpp export_command.cpp)
target_link_libraries(phistar PRIVATE phistar_io phistar_decomposition phistar_engine CLI11::CLI11 nlohmann_json::nlohmann_json)
