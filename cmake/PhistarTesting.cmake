# SPDX-License-Identifier: MIT
# Test helpers: serial gtests and MPI gtests registered explicitly with a rank count, label and timeout.

# phistar_serial_test(NAME SOURCES... [TIMEOUT s])
function(phistar_serial_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS "serial" TIMEOUT ${T_TIMEOUT}
    ENVIRONMENT "PHISTAR_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

# phistar_mpi_test(NAME RANKS n SOURCES... ): runs under mpiexec -n n, root allowed and more ranks
# than cores, so that 2-rank tests run on any machine (Open MPI by its environment variables, no
# command-line flag, so that MPICH's mpiexec runs them too).
function(phistar_mpi_test name)
  cmake_parse_arguments(T "" "RANKS;TIMEOUT" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest MPI::MPI_CXX)
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  add_test(NAME ${name}
    COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${T_RANKS} ${MPIEXEC_PREFLAGS}
            $<TARGET_FILE:${name}> ${MPIEXEC_POSTFLAGS})
  set_tests_properties(${name} PROPERTIES LABELS "mpi" TIMEOUT ${T_TIMEOUT} PROCESSORS ${T_RANKS}
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1;PHISTAR_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()
