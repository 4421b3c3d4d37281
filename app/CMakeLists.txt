# SPDX-License-Identifier: MIT
# phistar: the command line (CLI11). run_command.cpp reads as prolog / series loop / epilog; a series
# is series.cpp, a sample sample_run.cpp; result.json and series.csv are defined by sample_result.cpp.
add_executable(phistar main.cpp
  seed_command.cpp run_command.cpp series.cpp sample_run.cpp sample_result.cpp series_tables.cpp
  progress.cpp checkpoint.cpp state_output.cpp statistics_report.cpp stats_command.cpp
  export_command.cpp)
target_link_libraries(phistar PRIVATE phistar_io phistar_decomposition phistar_engine CLI11::CLI11
                      nlohmann_json::nlohmann_json)
