// The --vary specs (docs/design.md, section 10): what each form parses to, that every bad spec is
// an error naming the spec, and that draws stay in their law's support.
#include "experiments/vary_spec.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace ft {
namespace {

VarySpec parse(const std::string& arg) { return parseVarySpec(arg, Scenario::defaults()); }

TEST(VarySpec, UniformNormalAndChoiceAreDrawnAndKeepTheirArguments) {
  const VarySpec u = parse("kinematic.kappa=uniform(0.6, 0.9)");
  EXPECT_EQ(u.kind, VarySpec::Kind::kUniform);
  EXPECT_TRUE(u.isDrawn());
  EXPECT_EQ(u.keys, std::vector<std::string>{"kinematic.kappa"});
  EXPECT_EQ(u.a, 0.6);
  EXPECT_EQ(u.b, 0.9);
  const VarySpec n = parse("start.lateral_offset_m=normal(2,0.5)");
  EXPECT_EQ(n.kind, VarySpec::Kind::kNormal);
  EXPECT_EQ(n.a, 2.0);
  EXPECT_EQ(n.b, 0.5);
  const VarySpec c = parse("soil=choice(dry,wet,mud)");
  EXPECT_EQ(c.kind, VarySpec::Kind::kChoice);
  EXPECT_EQ(c.values, (std::vector<std::vector<std::string>>{{"dry"}, {"wet"}, {"mud"}}));
}

TEST(VarySpec, CommaListsAreAlternativesInCanonicalText) {
  const VarySpec a = parse("reference.speed_mps=1.50,2");
  EXPECT_EQ(a.kind, VarySpec::Kind::kAlternatives);
  EXPECT_FALSE(a.isDrawn());
  EXPECT_EQ(a.values, (std::vector<std::vector<std::string>>{{"1.5"}, {"2"}}));
  const VarySpec one = parse("controller=stanley");
  EXPECT_EQ(one.values.size(), 1u);
}

TEST(VarySpec, SeveralKeysJoinedByPlusSetTogether) {
  const VarySpec a = parse("estimator+controller=truth+nmpc,truth+stanley");
  EXPECT_EQ(a.keys, (std::vector<std::string>{"estimator", "controller"}));
  EXPECT_EQ(a.values,
            (std::vector<std::vector<std::string>>{{"truth", "nmpc"}, {"truth", "stanley"}}));
}

struct BadSpec {
  const char* arg;
  const char* message;  ///< a part of the error's text
};

class VarySpecError : public ::testing::TestWithParam<BadSpec> {};

TEST_P(VarySpecError, NamesTheSpecAndWhatIsWrong) {
  const BadSpec& bad = GetParam();
  try {
    parse(bad.arg);
    FAIL() << "no error for " << bad.arg;
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(std::string("--vary ") + bad.arg), std::string::npos) << what;
    EXPECT_NE(what.find(bad.message), std::string::npos) << what;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Specs, VarySpecError,
    ::testing::Values(BadSpec{"kinematic.kappa", "expected key=SPEC"},
                      BadSpec{"kinematic.kapa=uniform(0.5,0.9)", "kinematic.kappa"},
                      BadSpec{"seed=1,2", "--seed"}, BadSpec{"controller=", "no values"},
                      BadSpec{"kinematic.kappa=uniform(0.5)", "takes 2 arguments, found 1"},
                      BadSpec{"kinematic.kappa=uniform(0.9,0.5)", "a < b"},
                      BadSpec{"kinematic.kappa=uniform(0.5,abc)", "expected a number for b"},
                      BadSpec{"kinematic.kappa=uniform(0.5,0.9", "end with ')'"},
                      BadSpec{"kinematic.kappa=uniform(0.01,0.9)", "kinematic.kappa"},
                      BadSpec{"kinematic.kappa=normal(0.8,0)", "s > 0"},
                      BadSpec{"kinematic.kappa=gauss(0.8,0.1)", "unknown distribution 'gauss'"},
                      BadSpec{"controller=uniform(0,1)", "not a real-valued key"},
                      BadSpec{"controller=nmpc,lqg", "lqg"},
                      BadSpec{"nmpc.horizon=10,100", "[2, 60]"},
                      BadSpec{"controller=nmpc,nmpc", "listed twice"},
                      BadSpec{"controller=nmpc,,stanley", "empty value"},
                      BadSpec{"estimator+controller=truth+nmpc,ekf", "one per key"},
                      BadSpec{"controller+controller=nmpc+nmpc", "listed twice"},
                      BadSpec{"estimator+controller=choice(truth,ekf)", "varies one key"}));

TEST(VarySpec, UniformDrawsStayInTheirInterval) {
  const VarySpec u = parse("kinematic.kappa=uniform(0.6,0.9)");
  RandomStream stream(7, "test");
  for (int i = 0; i < 1000; ++i) {
    const double v = std::stod(drawVaryValue(u, stream));
    EXPECT_GE(v, 0.6);
    EXPECT_LT(v, 0.9);
  }
}

TEST(VarySpec, NormalDrawsAreTruncatedToTheKeysRange) {
  // kinematic.kappa is in [0.05, 1.5]: a third of N(1.4, 0.3) lies above it.
  const VarySpec n = parse("kinematic.kappa=normal(1.4,0.3)");
  RandomStream stream(7, "test");
  for (int i = 0; i < 1000; ++i) {
    const double v = std::stod(drawVaryValue(n, stream));
    EXPECT_GE(v, 0.05);
    EXPECT_LE(v, 1.5);
  }
}

TEST(VarySpec, ChoiceDrawsEveryValueAndNothingElse) {
  const VarySpec c = parse("soil=choice(dry,wet,mud)");
  RandomStream stream(7, "test");
  std::set<std::string> seen;
  for (int i = 0; i < 300; ++i) seen.insert(drawVaryValue(c, stream));
  EXPECT_EQ(seen, (std::set<std::string>{"dry", "wet", "mud"}));
}

TEST(VarySpec, DrawsAreAFunctionOfTheStreamSeed) {
  const VarySpec u = parse("kinematic.kappa=uniform(0.6,0.9)");
  RandomStream a(11, "x"), b(11, "x"), c(12, "x");
  const std::string va = drawVaryValue(u, a);
  EXPECT_EQ(va, drawVaryValue(u, b));
  EXPECT_NE(va, drawVaryValue(u, c));
}

}  // namespace
}  // namespace ft
