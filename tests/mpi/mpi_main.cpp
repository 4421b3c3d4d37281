// SPDX-License-Identifier: MIT
// main() of the MPI gtests: MPI for the whole run, results printed by rank 0 only; the exit status
// is a failure if any rank failed.
#include <gtest/gtest.h>

#include "communicator.hpp"

using namespace phistar;

int main(int argc, char** argv) {
  decomposition::MpiSession mpi(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  // Print from rank 0 only, so the two ranks' reports do not interleave (tests reduce their checks
  // over ranks).
  if (decomposition::Communicator::world().rank() != 0) {
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  const int failed = RUN_ALL_TESTS();
  return decomposition::Communicator::world().sum(failed) > 0 ? 1 : 0;
}
