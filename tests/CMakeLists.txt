# SPDX-License-Identifier: MIT
include_directories(${CMAKE_CURRENT_SOURCE_DIR})  # support/: configurations shared by tests
# Serial gtests (label "serial"), MPI gtests on exactly 2 ranks (label "mpi"), and end-to-end CLI checks
# (label "integration").
set(ENGINE_LIBS phistar_engine)

phistar_serial_test(test_collision_time SOURCES unit/test_collision_time.cpp LIBS ${ENGINE_LIBS})
phistar_serial_test(test_event_tree SOURCES unit/test_event_tree.cpp LIBS ${ENGINE_LIBS})
phistar_serial_test(test_composition SOURCES unit/test_composition.cpp LIBS ${ENGINE_LIBS})
phistar_serial_test(test_placement SOURCES unit/test_placement.cpp LIBS ${ENGINE_LIBS})
phistar_serial_test(test_event_driven SOURCES unit/test_event_driven.cpp LIBS ${ENGINE_LIBS} TIMEOUT 600)
phistar_serial_test(test_seeding SOURCES unit/test_seeding.cpp LIBS ${ENGINE_LIBS})
phistar_serial_test(test_dem_contact SOURCES unit/test_dem_contact.cpp LIBS ${ENGINE_LIBS})
phistar_serial_test(test_dem_forces SOURCES unit/test_dem_forces.cpp LIBS ${ENGINE_LIBS})
phistar_serial_test(test_stress_controller SOURCES unit/test_stress_controller.cpp LIBS ${ENGINE_LIBS})
phistar_serial_test(test_stress_path SOURCES unit/test_stress_path.cpp LIBS ${ENGINE_LIBS})
phistar_serial_test(test_strain_path SOURCES unit/test_strain_path.cpp LIBS ${ENGINE_LIBS})
phistar_serial_test(test_anisotropy SOURCES unit/test_anisotropy.cpp LIBS ${ENGINE_LIBS})
phistar_serial_test(test_stiffness_schedule SOURCES unit/test_stiffness_schedule.cpp LIBS ${ENGINE_LIBS})
phistar_serial_test(test_equilibrium_criteria SOURCES unit/test_equilibrium_criteria.cpp LIBS ${ENGINE_LIBS})
phistar_serial_test(test_force_balance SOURCES unit/test_force_balance.cpp LIBS ${ENGINE_LIBS})
phistar_serial_test(test_dem_system SOURCES unit/test_dem_system.cpp LIBS ${ENGINE_LIBS})
phistar_serial_test(test_statistics SOURCES unit/test_statistics.cpp LIBS ${ENGINE_LIBS})
phistar_serial_test(test_job SOURCES unit/test_job.cpp LIBS phistar_io)
phistar_serial_test(test_partition SOURCES unit/test_partition.cpp LIBS phistar_decomposition)
phistar_serial_test(test_checkpoint_file SOURCES unit/test_checkpoint_file.cpp LIBS phistar_io HDF5::HDF5 MPI::MPI_C)
phistar_serial_test(test_sample_result SOURCES unit/test_sample_result.cpp LIBS phistar_app)
phistar_serial_test(test_h5md SOURCES unit/test_h5md.cpp LIBS phistar_io HDF5::HDF5 MPI::MPI_C)

phistar_mpi_test(test_mpi_communicator RANKS 2 SOURCES mpi/test_communicator.cpp mpi/mpi_main.cpp
                 LIBS phistar_decomposition phistar_io)
phistar_mpi_test(test_mpi_statistics RANKS 2 SOURCES mpi/test_statistics_mpi.cpp mpi/mpi_main.cpp
                 LIBS phistar_decomposition)
phistar_mpi_test(test_mpi_dem_decomposition RANKS 2 SOURCES mpi/test_dem_decomposition.cpp mpi/mpi_main.cpp
                 LIBS phistar_decomposition)

add_test(NAME mpi_harness COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/mpi_harness_test.sh
         $<TARGET_FILE:test_mpi_communicator> ${MPIEXEC_EXECUTABLE})
set_tests_properties(mpi_harness PROPERTIES LABELS "mpi" TIMEOUT 120 PROCESSORS 2
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")

add_test(NAME cli_seed COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:phistar>
         ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_seed PROPERTIES LABELS "integration" TIMEOUT 300)

add_test(NAME cli_mpi_ranks COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/mpi_ranks_test.sh $<TARGET_FILE:phistar>
         ${MPIEXEC_EXECUTABLE})
set_tests_properties(cli_mpi_ranks PROPERTIES LABELS "integration;mpi" TIMEOUT 600 PROCESSORS 2
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")

add_test(NAME cli_series COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/series_test.sh $<TARGET_FILE:phistar>
         ${MPIEXEC_EXECUTABLE})
set_tests_properties(cli_series PROPERTIES LABELS "integration;mpi" TIMEOUT 300 PROCESSORS 2
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")

add_test(NAME cli_checkpoint COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/checkpoint_test.sh $<TARGET_FILE:phistar>
         ${MPIEXEC_EXECUTABLE})
set_tests_properties(cli_checkpoint PROPERTIES LABELS "integration;mpi" TIMEOUT 300 PROCESSORS 2
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")

add_test(NAME cli_stress_path COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/stress_path_test.sh $<TARGET_FILE:phistar>
         ${MPIEXEC_EXECUTABLE})
set_tests_properties(cli_stress_path PROPERTIES LABELS "integration;mpi" TIMEOUT 400 PROCESSORS 2
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
add_test(NAME cli_strain_path COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/strain_path_test.sh $<TARGET_FILE:phistar>
         ${MPIEXEC_EXECUTABLE})
set_tests_properties(cli_strain_path PROPERTIES LABELS "integration;mpi" TIMEOUT 300 PROCESSORS 2
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")

# The reliability suite (label "reliability"): reruns into a used folder, damaged state files.
add_test(NAME reliability_foreign_folder COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reliability/foreign_folder_test.sh
         $<TARGET_FILE:phistar>)
set_tests_properties(reliability_foreign_folder PROPERTIES LABELS "reliability" TIMEOUT 300)
add_test(NAME reliability_bad_input COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reliability/bad_input_test.sh
         $<TARGET_FILE:phistar>)
set_tests_properties(reliability_bad_input PROPERTIES LABELS "reliability" TIMEOUT 300)
add_test(NAME reliability_full_disk COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reliability/full_disk_test.sh
         $<TARGET_FILE:phistar>)
set_tests_properties(reliability_full_disk PROPERTIES LABELS "reliability" TIMEOUT 300 SKIP_RETURN_CODE 77)
add_test(NAME reliability_kill COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reliability/kill_test.sh
         $<TARGET_FILE:phistar>)
set_tests_properties(reliability_kill PROPERTIES LABELS "reliability" TIMEOUT 600)
add_test(NAME reliability_progress COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reliability/progress_test.sh
         $<TARGET_FILE:phistar>)
set_tests_properties(reliability_progress PROPERTIES LABELS "reliability" TIMEOUT 300)
# Write faults on demand (LD_PRELOAD), for reliability_write_faults. Not in the sanitizer pass: ASan must be the
# first library loaded.
add_library(failing_writes MODULE reliability/failing_writes.cpp)
target_link_libraries(failing_writes PRIVATE ${CMAKE_DL_LIBS})
add_test(NAME reliability_write_faults COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reliability/write_faults_test.sh
         $<TARGET_FILE:phistar> ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:failing_writes>)
set_tests_properties(reliability_write_faults PROPERTIES LABELS "reliability;mpi" TIMEOUT 300 PROCESSORS 2
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
add_test(NAME reliability_node_memory COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reliability/node_memory_test.sh
         $<TARGET_FILE:phistar> ${MPIEXEC_EXECUTABLE})
set_tests_properties(reliability_node_memory PROPERTIES LABELS "reliability;mpi" TIMEOUT 300 PROCESSORS 2
  SKIP_RETURN_CODE 77
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")

# The committed .clang-format applied to every C++ source (Debian's clang-format 14; .ci/install-deps installs it).
find_program(PHISTAR_CLANG_FORMAT NAMES clang-format clang-format-14)
if(PHISTAR_CLANG_FORMAT)
  add_test(NAME style_format COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/style/check_format.sh ${PHISTAR_CLANG_FORMAT}
           ${PROJECT_SOURCE_DIR})
  set_tests_properties(style_format PROPERTIES LABELS "style" TIMEOUT 120)
endif()
# docs/job-keys.md is what `phistar keys` prints from the job schema: regenerate it with
#   ./build/app/phistar keys > docs/job-keys.md
add_test(NAME doc_job_keys COMMAND bash -c "\"$1\" keys | diff -u \"$2\" -" doc_job_keys
         $<TARGET_FILE:phistar> ${PROJECT_SOURCE_DIR}/docs/job-keys.md)
set_tests_properties(doc_job_keys PROPERTIES LABELS "style" TIMEOUT 60)
add_test(NAME style_mpi_tests COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/style/check_mpi_tests.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(style_mpi_tests PROPERTIES LABELS "style" TIMEOUT 60)
if(NOT PHISTAR_CLANG_FORMAT)
  message(WARNING "clang-format not found: the formatting check is skipped (run .ci/install-deps)")
endif()

# Python tools (jobs/*.py) run on Debian's /usr/bin/python3 with python3-numpy/scipy/matplotlib
# and python3-h5py (.ci/install-deps installs them); a pyenv python3 earlier on PATH has no numpy.
find_program(PHISTAR_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(PHISTAR_SYSTEM_PYTHON)
  add_test(NAME tool_fss COMMAND ${PHISTAR_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_fss.py)
  set_tests_properties(tool_fss PROPERTIES LABELS "tools" TIMEOUT 120 ENVIRONMENT "MPLBACKEND=Agg")
  add_test(NAME tool_paired COMMAND ${PHISTAR_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_paired.py)
  set_tests_properties(tool_paired PROPERTIES LABELS "tools" TIMEOUT 60)
  add_test(NAME cli_export COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/export_test.sh $<TARGET_FILE:phistar>
           ${MPIEXEC_EXECUTABLE} ${PHISTAR_SYSTEM_PYTHON})
  set_tests_properties(cli_export PROPERTIES LABELS "integration;mpi;tools" TIMEOUT 300 PROCESSORS 2
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
  add_test(NAME reliability_state_files COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reliability/state_files_test.sh
           $<TARGET_FILE:phistar> ${MPIEXEC_EXECUTABLE} ${PHISTAR_SYSTEM_PYTHON})
  set_tests_properties(reliability_state_files PROPERTIES LABELS "reliability;mpi" TIMEOUT 300 PROCESSORS 2
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
  # docs/performance.md is what bench/performance_report.py makes of bench/records/.
  add_test(NAME doc_performance COMMAND bash -c "\"$1\" \"$2\" -o - | diff -u \"$3\" -" doc_performance
           ${PHISTAR_SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/bench/performance_report.py
           ${PROJECT_SOURCE_DIR}/docs/performance.md)
  set_tests_properties(doc_performance PROPERTIES LABELS "style" TIMEOUT 60)
  add_test(NAME tool_figure COMMAND ${PHISTAR_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_figure.py)
  set_tests_properties(tool_figure PROPERTIES LABELS "tools" TIMEOUT 120 ENVIRONMENT "MPLBACKEND=Agg")
else()
  message(WARNING "/usr/bin/python3 not found: the jobs/fss.py test is skipped (run .ci/install-deps)")
endif()

# Slower builds (tests/sanitize/run.sh: sanitizers at -O1) scale every test's timeout.
set(PHISTAR_TEST_TIME_SCALE 1 CACHE STRING "factor applied to every test's timeout")
if(NOT PHISTAR_TEST_TIME_SCALE EQUAL 1)
  get_property(phistar_tests DIRECTORY PROPERTY TESTS)
  foreach(t IN LISTS phistar_tests)
    get_test_property(${t} TIMEOUT timeout)
    if(timeout)
      math(EXPR timeout "${timeout} * ${PHISTAR_TEST_TIME_SCALE}")
      set_tests_properties(${t} PROPERTIES TIMEOUT ${timeout})
    endif()
  endforeach()
endif()
