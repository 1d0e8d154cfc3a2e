#include "geometry/ejection_fraction.h"
#include <gtest/gtest.h>
#include <stdexcept>

using namespace heart;

TEST(EjectionFraction, EndDiastoleAndEndSystoleAreTheCurvesLargestAndSmallestVolumes)
{
  // A curve that starts mid-filling: its end-diastole is not its first value.
  const EjectionFraction ef = EjectionFraction::of({100, 120, 90, 48, 70, 110});
  EXPECT_EQ(ef.edv, 120);
  EXPECT_EQ(ef.esv, 48);
  EXPECT_EQ(ef.ed_index, 1u);
  EXPECT_EQ(ef.es_index, 3u);
  EXPECT_DOUBLE_EQ(ef.percent(), 60); // (120 - 48) / 120
}

TEST(EjectionFraction, AnEmptyCurveIsAnError)
{
  EXPECT_THROW(EjectionFraction::of({}), std::invalid_argument);
}
