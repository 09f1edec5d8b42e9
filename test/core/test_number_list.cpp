// SPDX-License-Identifier: BSD-3-Clause
#include <gtest/gtest.h>

#include "scanfeat/number_list.h"

using scanfeat::parseNumberList;

TEST(NumberList, TakesExactlyTheCountOfCommaSeparatedNumbers) {
  double v[4] = {0, 0, 0, 0};
  ASSERT_TRUE(parseNumberList("0.01,0.001,0.01,0.001", 4, v));
  EXPECT_EQ(v[0], 0.01);
  EXPECT_EQ(v[1], 0.001);
  EXPECT_EQ(v[2], 0.01);
  EXPECT_EQ(v[3], 0.001);
  ASSERT_TRUE(parseNumberList(" -0.3 , 2e-2,180 ", 3, v));
  EXPECT_EQ(v[0], -0.3);
  EXPECT_EQ(v[1], 0.02);
  EXPECT_EQ(v[2], 180.0);
}

TEST(NumberList, RejectsAnyOtherTextAndLeavesTheValues) {
  for (const char* bad : {"", "1,2", "1,2,3,4", "1,,3", "1,2,3x", "1;2;3", "a,b,c", "1,2,nan",
                          "1,inf,3", "1,2,1e999", ",1,2", "1,2,3,"}) {
    double v[3] = {7, 8, 9};
    EXPECT_FALSE(parseNumberList(bad, 3, v)) << "'" << bad << "'";
    EXPECT_EQ(v[0], 7) << bad;
    EXPECT_EQ(v[1], 8) << bad;
    EXPECT_EQ(v[2], 9) << bad;
  }
  double v = 0;
  EXPECT_FALSE(parseNumberList("1", 0, &v));
}
