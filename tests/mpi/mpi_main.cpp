// SPDX-License-Identifier: MIT
// main() of the MPI gtests: MPI for the whole run, on exactly 2 ranks (any other count is refused
// with a message). Rank 0 prints the report; a failed check on any rank is printed at once,
// prefixed "[rank r]", and a test that failed on another rank only is named by rank 0 at its end.
// The exit status is a failure if any rank failed. Tests use EXPECT, never ASSERT (a fatal
// assertion returns on one rank while the other waits in a collective: a hang, not a failure);
// tests/style/check_mpi_tests.sh enforces it.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <ctime>
#include <memory>
#include <span>

#include "communicator.hpp"

using namespace phistar;

namespace {

constexpr int kRanks = 2;

/// Forwards the default printer's events on rank 0 (nothing elsewhere), prints every failed
/// check of any rank with its rank, and reduces each test's verdict over the ranks at its end
/// (every rank runs the same tests in the same order, so the reduction is collective).
class RankPrinter : public ::testing::TestEventListener {
 public:
  RankPrinter(std::unique_ptr<::testing::TestEventListener> inner, int rank)
      : inner_(std::move(inner)), rank_(rank) {}

  void OnTestPartResult(const ::testing::TestPartResult& r) override {
    if (!r.failed()) return;
    std::fprintf(stderr, "[rank %d] %s:%d: Failure\n%s\n", rank_,
                 r.file_name() ? r.file_name() : "(unknown file)", r.line_number(), r.summary());
    std::fflush(stderr);
  }
  void OnTestEnd(const ::testing::TestInfo& info) override {
    const bool failed_here = info.result()->Failed();
    const std::int64_t failed_ranks =
        decomposition::Communicator::world().sum(std::int64_t{failed_here});
    if (rank_ == 0 && failed_ranks > (failed_here ? 1 : 0))
      std::fprintf(stderr, "[rank 0] %s.%s failed on %lld other rank(s)\n", info.test_suite_name(),
                   info.name(), static_cast<long long>(failed_ranks - (failed_here ? 1 : 0)));
    if (rank_ == 0) inner_->OnTestEnd(info);
  }

  void OnTestProgramStart(const ::testing::UnitTest& u) override { on0(&L::OnTestProgramStart, u); }
  void OnTestIterationStart(const ::testing::UnitTest& u, int i) override {
    if (rank_ == 0) inner_->OnTestIterationStart(u, i);
  }
  void OnEnvironmentsSetUpStart(const ::testing::UnitTest& u) override {
    on0(&L::OnEnvironmentsSetUpStart, u);
  }
  void OnEnvironmentsSetUpEnd(const ::testing::UnitTest& u) override {
    on0(&L::OnEnvironmentsSetUpEnd, u);
  }
  void OnTestSuiteStart(const ::testing::TestSuite& s) override {
    if (rank_ == 0) inner_->OnTestSuiteStart(s);
  }
  void OnTestStart(const ::testing::TestInfo& info) override {
    if (rank_ == 0) inner_->OnTestStart(info);
  }
  void OnTestSuiteEnd(const ::testing::TestSuite& s) override {
    if (rank_ == 0) inner_->OnTestSuiteEnd(s);
  }
  void OnEnvironmentsTearDownStart(const ::testing::UnitTest& u) override {
    on0(&L::OnEnvironmentsTearDownStart, u);
  }
  void OnEnvironmentsTearDownEnd(const ::testing::UnitTest& u) override {
    on0(&L::OnEnvironmentsTearDownEnd, u);
  }
  void OnTestIterationEnd(const ::testing::UnitTest& u, int i) override {
    if (rank_ == 0) inner_->OnTestIterationEnd(u, i);
  }
  void OnTestProgramEnd(const ::testing::UnitTest& u) override { on0(&L::OnTestProgramEnd, u); }

 private:
  using L = ::testing::TestEventListener;
  void on0(void (L::*event)(const ::testing::UnitTest&), const ::testing::UnitTest& u) {
    if (rank_ == 0) (inner_.get()->*event)(u);
  }
  std::unique_ptr<::testing::TestEventListener> inner_;
  int rank_;
};

}  // namespace

int main(int argc, char** argv) {
  decomposition::MpiSession mpi(&argc, &argv);
  const auto world = decomposition::Communicator::world();
  if (world.size() != kRanks) {
    if (world.rank() == 0)
      std::fprintf(stderr,
                   "%s: the MPI tests run on exactly %d ranks (mpiexec -n %d %s), not on %d; ctest "
                   "starts them so\n",
                   argv[0], kRanks, kRanks, argv[0], world.size());
    return 2;
  }
  ::testing::InitGoogleTest(&argc, argv);
  // The ranks must run the same tests in the same order (their collectives pair up): one shuffle
  // seed for all, rank 0's. One XML report, rank 0's.
  if (GTEST_FLAG_GET(shuffle)) {
    std::int32_t seed = GTEST_FLAG_GET(random_seed);
    if (seed == 0) seed = static_cast<std::int32_t>(std::time(nullptr) % 99999) + 1;
    world.broadcast(std::span<std::int32_t>(&seed, 1));
    GTEST_FLAG_SET(random_seed, seed);
  }
  if (world.rank() != 0) GTEST_FLAG_SET(output, "");
  auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
  std::unique_ptr<::testing::TestEventListener> inner(
      listeners.Release(listeners.default_result_printer()));
  listeners.Append(new RankPrinter(std::move(inner), world.rank()));
  const int failed = RUN_ALL_TESTS();
  return world.sum(std::int64_t{failed != 0}) > 0 ? 1 : 0;
}
