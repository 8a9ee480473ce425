#include "terrain/soil.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ft {
namespace {

TEST(SoilTest, NamesRoundTrip) {
  for (int i = 0; i < kSoilTypes; ++i) {
    const auto t = static_cast<SoilType>(i);
    ASSERT_TRUE(soilFromName(soilName(t)).has_value());
    EXPECT_EQ(*soilFromName(soilName(t)), t);
  }
  EXPECT_FALSE(soilFromName("gravel").has_value());
}

// The presets order as the field does: traction capacity per load falls from hard to dry to wet to
// mud, while rolling resistance and shear deformation modulus rise.
TEST(SoilTest, PresetsOrderedFromFirmToSoft) {
  const SoilParams hard = soilPreset(SoilType::kHard), dry = soilPreset(SoilType::kDryGrass),
                   wet = soilPreset(SoilType::kWetGrass), mud = soilPreset(SoilType::kMud);
  EXPECT_GT(hard.friction_coefficient, dry.friction_coefficient);
  EXPECT_GT(dry.friction_coefficient, wet.friction_coefficient);
  EXPECT_GT(wet.friction_coefficient, mud.friction_coefficient);
  EXPECT_LT(hard.rolling_resistance, dry.rolling_resistance);
  EXPECT_LT(dry.rolling_resistance, wet.rolling_resistance);
  EXPECT_LT(wet.rolling_resistance, mud.rolling_resistance);
  EXPECT_LT(hard.shear_modulus_m, dry.shear_modulus_m);
  EXPECT_LT(dry.shear_modulus_m, wet.shear_modulus_m);
  EXPECT_LT(wet.shear_modulus_m, mud.shear_modulus_m);
  // Wet grass mu_s about 0.2-0.35 (docs/design.md, section 8).
  EXPECT_GE(wet.friction_coefficient, 0.2);
  EXPECT_LE(wet.friction_coefficient, 0.35);
}

TEST(SoilTest, DefaultTableHoldsThePresets) {
  const SoilTable t = defaultSoilTable();
  for (int i = 0; i < kSoilTypes; ++i) {
    const SoilParams p = soilPreset(static_cast<SoilType>(i));
    EXPECT_EQ(t[i].cohesion_pa, p.cohesion_pa) << "soil " << i;
    EXPECT_EQ(t[i].friction_angle_rad, p.friction_angle_rad) << "soil " << i;
    EXPECT_EQ(t[i].shear_modulus_m, p.shear_modulus_m) << "soil " << i;
    EXPECT_EQ(t[i].friction_coefficient, p.friction_coefficient) << "soil " << i;
    EXPECT_EQ(t[i].rolling_resistance, p.rolling_resistance) << "soil " << i;
    EXPECT_EQ(t[i].draft_factor, p.draft_factor) << "soil " << i;
  }
}

}  // namespace
}  // namespace ft
