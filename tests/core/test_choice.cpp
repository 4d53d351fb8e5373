// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/core/choice.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace mip;

TEST(Choice, CheapestThatMeetsTheTarget)
{
    // fast and bad, slow and good, middling; the middling one is the answer
    // for a target between the two errors.
    const std::vector<Candidate> c = {{1.0, 0.1, 1}, {9.0, 0.001, 64}, {3.0, 0.01, 4}};
    ErrorTarget t;
    t.rmse = 0.02;
    EXPECT_EQ(cheapest_meeting(c, t), 2u);
    t.rmse = 0.5;
    EXPECT_EQ(cheapest_meeting(c, t), 0u);
    t.rmse = 0.001;  // met exactly
    EXPECT_EQ(cheapest_meeting(c, t), 1u);
    t.rmse = 1e-4;
    EXPECT_FALSE(cheapest_meeting(c, t));
}

TEST(Choice, PsnrTargetIsTheRmseTarget)
{
    ErrorTarget t;
    t.psnr = 40;  // rmse <= 0.01
    EXPECT_TRUE(t.met_by(0.0099));
    EXPECT_TRUE(t.met_by(0.01));
    EXPECT_FALSE(t.met_by(0.0101));
    EXPECT_TRUE(t.met_by(0.0));
    EXPECT_FALSE(t.met_by(std::numeric_limits<double>::quiet_NaN()));
    t.rmse = 0.005;  // both: the tighter holds
    EXPECT_FALSE(t.met_by(0.008));
    EXPECT_TRUE(t.met_by(0.004));
    EXPECT_EQ(t.text(), "rmse <= 0.005 and psnr >= 40 dB");
}

TEST(Choice, TiesGoToTheLowerCostThenTheFirst)
{
    const std::vector<Candidate> c = {{2.0, 0.01, 16}, {2.0, 0.01, 4}, {2.0, 0.01, 4}};
    ErrorTarget t;
    t.rmse = 0.1;
    EXPECT_EQ(cheapest_meeting(c, t), 1u);
}
