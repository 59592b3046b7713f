// Strict config intake: every user error names file:line:column and the key path, before anything runs.
#include "engine/config.hpp"
#include "engine/experiment.hpp"
#include "fake_app.hpp"

#include <gtest/gtest.h>

using engine::ConfigError;
using engine::ConfigNode;

namespace {

engine::Experiment load(const std::string& yaml, const std::vector<std::string>& sets = {}) {
  static const auto p = fake::pipeline();
  return engine::load_experiment(ConfigNode::load_string(yaml, "test.yaml"), fake::schema(p), sets);
}

std::string error_of(const std::string& yaml) {
  try {
    load(yaml);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

const char* kGood = R"(name: t
seed: 7
output: out
pipeline: fake
datasets:
  - {name: a, value: 1}
  - {name: b, value: 2}
attacks:
  - {type: none}
  - {type: add, amount: [0.5, 1, 2]}
parameters:
  score: {scale: [1, 2]}
)";

}  // namespace

TEST(Config, GoodConfigExpandsToTheCartesianProduct) {
  const auto x = load(kGood);
  EXPECT_EQ(x.datasets.size(), 2u);
  EXPECT_EQ(x.attacks.size(), 4u);  // none + 3 sweep values
  ASSERT_EQ(x.swept_parameters.size(), 1u);
  EXPECT_EQ(x.swept_parameters[0], "score.scale");
  EXPECT_EQ(x.cells.size(), 2u * 4u * 2u);
  // Order: dataset outer, then attack, then parameters (last fastest).
  EXPECT_EQ(x.cells[0].dataset, 0u);
  EXPECT_EQ(x.cells[1].attack, 0u);
  EXPECT_EQ(x.cells[2].attack, 1u);
  EXPECT_EQ(x.attacks[2].param, "amount");
  EXPECT_EQ(x.attacks[2].strength, "1");
  EXPECT_EQ(engine::format_value(x.cells[1].parameters.at("score.scale")), "2");
}

TEST(Config, UnknownTopLevelKeyHasLineAndColumn) {
  const std::string e = error_of(std::string(kGood) + "bogus: 3\n");
  EXPECT_NE(e.find("test.yaml:13:1"), std::string::npos) << e;
  EXPECT_NE(e.find("bogus"), std::string::npos) << e;
}

TEST(Config, UnknownKeyInsideAnAttackNamesItsPath) {
  std::string y = kGood;
  y.replace(y.find("{type: none}"), 12, "{type: none, strenght: 3}");
  const std::string e = error_of(y);
  EXPECT_NE(e.find("test.yaml:9:18"), std::string::npos) << e;
  EXPECT_NE(e.find("attacks[0].strenght"), std::string::npos) << e;
}

TEST(Config, WrongTypeAndImpossibleValues) {
  std::string y = kGood;
  y.replace(y.find("[0.5, 1, 2]"), 11, "[0.5, abc]");
  std::string e = error_of(y);
  EXPECT_NE(e.find("expected a number"), std::string::npos) << e;
  EXPECT_NE(e.find("test.yaml:10:"), std::string::npos) << e;
  y = kGood;
  y.replace(y.find("[0.5, 1, 2]"), 11, "-3");
  e = error_of(y);
  EXPECT_NE(e.find("must be >= 0"), std::string::npos) << e;
  y = kGood;
  y.replace(y.find("pipeline: fake"), 14, "pipeline: nope");
  e = error_of(y);
  EXPECT_NE(e.find("unknown pipeline 'nope'"), std::string::npos) << e;
  EXPECT_NE(e.find("test.yaml:4:11"), std::string::npos) << e;
}

TEST(Config, UnknownParameterAndUnknownAttackType) {
  std::string y = kGood;
  y.replace(y.find("score: {scale: [1, 2]}"), 22, "score: {scael: 2}");
  std::string e = error_of(y);
  EXPECT_NE(e.find("parameters.score.scael"), std::string::npos) << e;
  EXPECT_NE(e.find("test.yaml:12:11"), std::string::npos) << e;
  y = kGood;
  y.replace(y.find("{type: none}"), 12, "{type: melt}");
  e = error_of(y);
  EXPECT_NE(e.find("unknown attack type 'melt'"), std::string::npos) << e;
}

TEST(Config, SyntaxErrorAndDuplicateNamesAndMissingKeys) {
  EXPECT_NE(error_of("name: [unclosed\n").find("YAML syntax error"), std::string::npos);
  std::string y = kGood;
  y.replace(y.find("{name: b, value: 2}"), 19, "{name: a, value: 2}");
  EXPECT_NE(error_of(y).find("duplicate dataset name 'a'"), std::string::npos);
  y = kGood;
  y.replace(y.find("{name: b, value: 2}"), 19, "{name: b}");
  const std::string e = error_of(y);
  EXPECT_NE(e.find("missing required key 'value'"), std::string::npos) << e;
  EXPECT_NE(e.find("datasets[1]"), std::string::npos) << e;
}

TEST(Config, RangesValuesAndOverrides) {
  std::string y = kGood;
  y.replace(y.find("[0.5, 1, 2]"), 11, "{from: 0, to: 1, steps: 5}");
  auto x = load(y);
  EXPECT_EQ(x.attacks.size(), 6u);
  EXPECT_EQ(x.attacks[1].strength, "0");
  EXPECT_EQ(x.attacks[3].strength, "0.5");
  EXPECT_EQ(x.attacks[5].strength, "1");
  y = kGood;
  y.replace(y.find("score: {scale: [1, 2]}"), 22, "score.scale: {values: [3, 4, 5]}");
  x = load(y);
  EXPECT_EQ(x.cells.size(), 2u * 4u * 3u);
  x = load(kGood, {"score.scale=9"});
  EXPECT_TRUE(x.swept_parameters.empty());
  EXPECT_EQ(x.cells.size(), 8u);
  EXPECT_THROW(load(kGood, {"score.nope=1"}), ConfigError);
  EXPECT_THROW(load(kGood, {"reps=0"}), ConfigError);  // below its minimum
}

TEST(Config, IdsAndSeedsDependOnIdentityNotPosition) {
  const auto x = load(kGood);
  std::string y = kGood;
  y.replace(y.find("  - {name: a, value: 1}"), 0, "  - {name: z, value: 5}\n");
  const auto x2 = load(y);
  ASSERT_EQ(x2.cells.size(), x.cells.size() * 3 / 2);
  // Cell 0 of the first grid is now at a later index, with the same id and seed.
  const auto& c = x.cells[0];
  bool found = false;
  for (const auto& c2 : x2.cells)
    if (c2.id == c.id) {
      found = true;
      EXPECT_EQ(c2.seed, c.seed);
      EXPECT_NE(c2.index, c.index);
    }
  EXPECT_TRUE(found);
  // Seeds differ between attacks, and not between values of a swept stage parameter (same attack draw).
  EXPECT_NE(x.cells[2].seed, x.cells[4].seed);
  EXPECT_EQ(x.cells[2].seed, x.cells[3].seed);
  std::set<std::string> ids;
  for (const auto& cc : x.cells) ids.insert(cc.id);
  EXPECT_EQ(ids.size(), x.cells.size());
}
