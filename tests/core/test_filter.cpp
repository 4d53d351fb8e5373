// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/core/filter.h"

#include "reference.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

using namespace mip;

TEST(Filter, TableNamesAreUniqueAndParseBack)
{
    std::set<std::string_view> names;
    for (const FilterInfo& f : filter_table) {
        EXPECT_TRUE(names.insert(f.name).second) << f.name;
        ASSERT_TRUE(parse_filter(f.name));
        EXPECT_EQ(*parse_filter(f.name), f.kind);
        EXPECT_EQ(to_string(f.kind), f.name);
        EXPECT_GT(f.radius, 0.0);
    }
    EXPECT_FALSE(parse_filter("sinc"));
    EXPECT_EQ(filter_names(" "),
              "box triangle gaussian bspline mitchell catmull-rom lanczos2 lanczos3 kaiser");
}

TEST(Filter, RadiiAreThePublishedOnes)
{
    EXPECT_EQ(radius(FilterKind::Box), 0.5);
    EXPECT_EQ(radius(FilterKind::Triangle), 1.0);
    EXPECT_EQ(radius(FilterKind::Gaussian), 2.0);
    EXPECT_EQ(radius(FilterKind::BSpline), 2.0);
    EXPECT_EQ(radius(FilterKind::Mitchell), 2.0);
    EXPECT_EQ(radius(FilterKind::CatmullRom), 2.0);
    EXPECT_EQ(radius(FilterKind::Lanczos2), 2.0);
    EXPECT_EQ(radius(FilterKind::Lanczos3), 3.0);
    EXPECT_EQ(radius(FilterKind::Kaiser), 3.0);
}

TEST(Filter, ZeroAtAndBeyondTheRadius)
{
    for (const FilterInfo& f : filter_table)
        for (double x : {f.radius, f.radius + 1e-9, f.radius + 0.5, 10.0, 1e6}) {
            EXPECT_EQ(eval(f.kind, x), 0.0) << f.name << " at " << x;
            EXPECT_EQ(eval(f.kind, -x), 0.0) << f.name << " at " << -x;
        }
}

TEST(Filter, EvenAndMatchesTheIndependentDefinition)
{
    for (const FilterInfo& f : filter_table)
        for (double x = -3.2; x <= 3.2; x += 0.0137) {
            EXPECT_EQ(eval(f.kind, x), eval(f.kind, -x)) << f.name;
            EXPECT_NEAR(eval(f.kind, x), ref::kernel(std::string(f.name), x), 1e-12) << f.name << " " << x;
        }
}

TEST(Filter, AnalyticValues)
{
    // The Mitchell-Netravali cubic is (6-2B)/6 at 0 and B/6 at 1, whatever C.
    EXPECT_NEAR(eval(FilterKind::BSpline, 0.0), 4.0 / 6.0, 1e-15);
    EXPECT_NEAR(eval(FilterKind::BSpline, 1.0), 1.0 / 6.0, 1e-15);
    EXPECT_NEAR(eval(FilterKind::Mitchell, 0.0), 16.0 / 18.0, 1e-15);
    EXPECT_NEAR(eval(FilterKind::Mitchell, 1.0), 1.0 / 18.0, 1e-15);
    EXPECT_NEAR(eval(FilterKind::CatmullRom, 0.0), 1.0, 1e-15);
    EXPECT_NEAR(eval(FilterKind::CatmullRom, 1.0), 0.0, 1e-15);
    EXPECT_NEAR(eval(FilterKind::CatmullRom, 0.5), 0.5625, 1e-15);    // Keys: 9/16
    EXPECT_NEAR(eval(FilterKind::CatmullRom, 1.5), -0.0625, 1e-15);   // -1/16
    EXPECT_NEAR(eval(FilterKind::Gaussian, 1.0), std::exp(-2.0), 1e-15);
    EXPECT_NEAR(eval(FilterKind::Triangle, 0.25), 0.75, 1e-15);
    // Lanczos and Kaiser interpolate: 1 at 0, 0 at every other integer.
    for (FilterKind k : {FilterKind::Lanczos2, FilterKind::Lanczos3, FilterKind::Kaiser}) {
        EXPECT_NEAR(eval(k, 0.0), 1.0, 1e-15);
        for (int n = 1; n < 3; ++n)
            EXPECT_NEAR(eval(k, double(n)), 0.0, 1e-15);
    }
    // lanczos2(0.5) = sinc(1/2) sinc(1/4) = (2/pi) * (4 sin(pi/4)/pi)
    const double pi = 3.14159265358979323846;
    EXPECT_NEAR(eval(FilterKind::Lanczos2, 0.5), (2 / pi) * (4 * std::sin(pi / 4) / pi), 1e-15);
    // Kaiser window value at x = 3 - tiny approaches I0(0)/I0(4) = 1/I0(4) times sinc.
    EXPECT_NEAR(bessel_i0(0.0), 1.0, 1e-15);
    EXPECT_NEAR(bessel_i0(4.0), 11.301921952136330, 1e-12);  // tabulated I0(4)
}

TEST(Filter, CubicsAreContinuousAtTheKnots)
{
    for (FilterKind k : {FilterKind::BSpline, FilterKind::Mitchell, FilterKind::CatmullRom}) {
        EXPECT_NEAR(eval(k, 1.0 - 1e-9), eval(k, 1.0 + 1e-9), 1e-7);
        EXPECT_NEAR(eval(k, 2.0 - 1e-9), 0.0, 1e-7);
    }
}
