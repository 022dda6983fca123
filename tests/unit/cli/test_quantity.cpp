#include "hexapod/cli/quantity.hpp"

#include <catch2/catch.hpp>
#include <cmath>

using namespace hexapod::cli;
using Catch::Matchers::Contains;

TEST_CASE("quantities in every unit become SI", "[cli][quantity]") {
  CHECK(parseQuantity("10mm", Dimension::Length) == Approx(0.01));
  CHECK(parseQuantity("-2.5e-3m", Dimension::Length) == Approx(-2.5e-3));
  CHECK(parseQuantity("+3um", Dimension::Length) == Approx(3e-6));
  CHECK(parseQuantity("30deg", Dimension::Angle) == Approx(M_PI / 6));
  CHECK(parseQuantity("5arcsec", Dimension::Angle) == Approx(5 * M_PI / 180 / 3600));
  CHECK(parseQuantity("1.5s", Dimension::Time) == Approx(1.5));
  CHECK(parseQuantity("2min", Dimension::Time) == Approx(120));
  CHECK(parseQuantity("2kHz", Dimension::Frequency) == Approx(2000));
  CHECK(parseQuantity("5kN", Dimension::Force) == Approx(5000));
  CHECK(parseQuantity("1.2t", Dimension::Mass) == Approx(1200));
  CHECK(parseQuantity("5mm/s", Dimension::Length, 1) == Approx(5e-3));
  CHECK(parseQuantity("2deg/s^2", Dimension::Angle, 2) == Approx(2 * M_PI / 180));
  CHECK(parseQuantity("2mm/s3", Dimension::Length, 3) == Approx(2e-3));
  CHECK(parseQuantity("0", Dimension::Angle) == 0.0);
  CHECK(parseQuantity("-0.0", Dimension::Length) == 0.0);
}

TEST_CASE("a bare non-zero number is refused with the accepted units", "[cli][quantity]") {
  CHECK_THROWS_WITH(parseQuantity("30", Dimension::Angle, 0, "--elevation 30"),
                    Contains("'--elevation 30'") && Contains("missing unit") &&
                        Contains("rad, mrad, urad, deg, arcmin, arcsec"));
  CHECK_THROWS_WITH(parseQuantity("100", Dimension::Length),
                    Contains("missing unit") && Contains("m, mm, um, nm"));
}

TEST_CASE("a unit of another dimension or an unknown unit is named", "[cli][quantity]") {
  CHECK_THROWS_WITH(parseQuantity("1m", Dimension::Time), Contains("'m' is a length unit") &&
                                                              Contains("expected a time") &&
                                                              Contains("s, ms, us, min, h"));
  CHECK_THROWS_WITH(parseQuantity("10mmm", Dimension::Length), Contains("unknown unit 'mmm'"));
  CHECK_THROWS_WITH(parseQuantity("10deg", Dimension::Length), Contains("is an angle unit"));
  CHECK_THROWS_WITH(parseQuantity("5mm", Dimension::Length, 1), Contains("a length/s"));
  CHECK_THROWS_AS(parseQuantity("inf", Dimension::Length), QuantityError);
  CHECK_THROWS_AS(parseQuantity("nanmm", Dimension::Length), QuantityError);
  CHECK_THROWS_WITH(parseQuantity("", Dimension::Length), Contains("not a number"));
  CHECK_THROWS_WITH(parseQuantity("mm", Dimension::Length), Contains("not a number"));
  CHECK_THROWS_AS(parseQuantity("+-1mm", Dimension::Length), QuantityError);
}

TEST_CASE("a pose is three lengths then three angles", "[cli][quantity]") {
  const auto p = parsePose("100mm,0,-2um,0,0,5arcsec");
  CHECK(p[0] == Approx(0.1));
  CHECK(p[2] == Approx(-2e-6));
  CHECK(p[5] == Approx(5 * M_PI / 180 / 3600));
  CHECK_THROWS_WITH(parsePose("100,0,0,0,0,0"), Contains("'x=100'") && Contains("missing unit"));
  CHECK_THROWS_WITH(parsePose("0,0,0,1mm,0,0"), Contains("'rx=1mm'") && Contains("length unit"));
  CHECK_THROWS_WITH(parsePose("1mm,2mm"), Contains("six values"));
  CHECK_THROWS_WITH(parsePose("0,0,0,0,0,0,0"), Contains("more than six"));
}

TEST_CASE("quantities format back in a display unit", "[cli][quantity]") {
  CHECK(formatQuantity(M_PI / 6, Dimension::Angle, "deg") == "30deg");
  CHECK(formatQuantity(0.5, Dimension::Time, "s") == "0.5s");
  CHECK_THROWS_AS(formatQuantity(1, Dimension::Time, "mm"), QuantityError);
  double v = 0;
  CHECK(parseNumber("1e3", v));
  CHECK(v == 1000);
  CHECK_FALSE(parseNumber("12a", v));
  CHECK_FALSE(parseNumber("", v));
}
