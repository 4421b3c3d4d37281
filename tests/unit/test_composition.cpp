// SPDX-License-Identifier: MIT
// The binary helper reproduces every (N, p) → N2 of the paper's Table 1 (docs/protocol.md §7).
#include <gtest/gtest.h>

#include <cmath>

#include "composition.hpp"

using namespace phistar::engine;

TEST(BinaryComposition, PaperTable1) {
  struct Row {
    std::int64_t n;
    double p;
    std::int64_t n2;
  };
  for (const Row& r :
       {Row{2916, 0.5, 104}, Row{1372, 0.5, 49}, Row{700, 0.5, 25}, Row{2916, 0.7, 232},
        Row{1372, 0.7, 109}, Row{704, 0.7, 56}, Row{352, 0.7, 28}, Row{4000, 0.0, 0}}) {
    EXPECT_EQ(binary_large_count(r.n, 3.0, r.p), r.n2) << "N=" << r.n << " p=" << r.p;
    const Composition c = binary_composition(r.n, 3.0, r.p);
    EXPECT_EQ(c.total(), r.n);
    if (r.n2 > 0) {
      EXPECT_EQ(c.species.size(), 2u);
      EXPECT_EQ(c.species[1].count, r.n2);
      EXPECT_NEAR(c.volume_fraction(1), r.p, 0.01);  // rounding N2 moves p by < 1 %
    }
  }
}

TEST(BinaryComposition, SmallestSpeciesIsTheUnit) {
  const Composition c = binary_composition(2916, 3.0, 0.5);
  EXPECT_EQ(c.species[0].diameter, 1.0);
  EXPECT_EQ(c.species[1].diameter, 3.0);
  EXPECT_EQ(Composition::mass(3.0), 27.0);  // masses ∝ d³
}

TEST(BinaryComposition, RejectsAllLarge) {
  EXPECT_THROW(binary_composition(10, 1.0, 0.99), std::invalid_argument);
}
