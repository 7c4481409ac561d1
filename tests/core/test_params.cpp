#include <gtest/gtest.h>

#include "poiplan/error.hpp"
#include "poiplan/params.hpp"

using namespace poiplan;

TEST(ParamSchema, DefaultsAndLookups) {
  ParamSchema s;
  s.addDouble("d_map", 0.5, 0.0, 5.0, "m", "band").addInt("n", 3, 1, 10, "", "count");
  const ParamSet p = ParamSet::defaults(s, "owner");
  EXPECT_DOUBLE_EQ(p.getDouble("d_map"), 0.5);
  EXPECT_EQ(p.getInt("n"), 3);
  EXPECT_DOUBLE_EQ(p.getDouble("n"), 3.0);  // ints read as doubles
  EXPECT_THROW(p.getDouble("missing"), ConfigError);
  EXPECT_THROW(p.getString("d_map"), ConfigError);
  EXPECT_EQ(s.find("n")->rangeText(), "[1, 10]");
}

TEST(ParamSchema, RejectsDuplicateAndInvalidDefault) {
  ParamSchema s;
  s.addDouble("x", 1.0, 0.0, 2.0, "", "");
  EXPECT_THROW(s.addDouble("x", 1.0, 0.0, 2.0, "", ""), std::logic_error);
  EXPECT_THROW(ParamSchema().addDouble("y", 3.0, 0.0, 2.0, "", ""), std::logic_error);
  EXPECT_THROW(ParamSchema().addString("z", "c", {"a", "b"}, ""), std::logic_error);
}

TEST(ParamSchema, CheckValueNamesTheProblem) {
  ParamSchema s;
  s.addDouble("d", 1.0, 0.0, 2.0, "m", "").addString("c", "a", {"alpha", "beta", "a"}, "");
  s.addVec3("v", Vec3::Zero(), -1.0, 1.0, "m", "").addBool("b", true, "");
  EXPECT_FALSE(ParamSchema::checkValue(*s.find("d"), 1.5));
  EXPECT_FALSE(ParamSchema::checkValue(*s.find("d"), std::int64_t{1}));
  EXPECT_NE(ParamSchema::checkValue(*s.find("d"), 2.5)->find("out of range"), std::string::npos);
  EXPECT_NE(ParamSchema::checkValue(*s.find("d"), std::nan(""))->find("finite"), std::string::npos);
  EXPECT_NE(ParamSchema::checkValue(*s.find("d"), std::string("x"))->find("number"),
            std::string::npos);
  EXPECT_NE(ParamSchema::checkValue(*s.find("c"), std::string("alpah"))->find("did you mean 'alpha'"),
            std::string::npos);
  EXPECT_NE(ParamSchema::checkValue(*s.find("v"), Vec3(0, 2, 0))->find("component 1"),
            std::string::npos);
  EXPECT_TRUE(ParamSchema::checkValue(*s.find("b"), 1.0));
}

TEST(DidYouMean, FindsTyposOnly) {
  const std::vector<std::string> names{"d_map", "resolution", "inflation_radius"};
  EXPECT_EQ(didYouMean("d_mpa", names), "d_map");
  EXPECT_EQ(didYouMean("resolutoin", names), "resolution");
  EXPECT_EQ(didYouMean("inflation", names), std::nullopt);  // too different to guess
  EXPECT_EQ(didYouMean("zzz", {}), std::nullopt);
}

TEST(FormatValue, ReadableForms) {
  EXPECT_EQ(formatValue(true), "true");
  EXPECT_EQ(formatValue(std::int64_t{42}), "42");
  EXPECT_EQ(formatValue(0.1), "0.1");
  EXPECT_EQ(formatValue(Vec3(1, 2.5, -3)), "[1, 2.5, -3]");
}

// ---- ParamTable: one statement per parameter, everything else derived -------------------

#include "poiplan/param_table.hpp"

namespace {
enum class Mode { kFast, kExact };
struct Budget {
  double budget_ms = 100.0;
};
struct Gains {
  double kp = 2.0;
  int steps = 4;
  std::int64_t pool = 1000;
  bool fast = false;
  std::string name = "pd";
  Mode mode = Mode::kExact;
  Vec3 offset = Vec3(0.0, 0.0, 1.0);
  Budget budget;
};
ParamTable<Budget> budgetTable() {
  ParamTable<Budget> t;
  t.number("budget_ms", &Budget::budget_ms, 0.0, 1e6, "ms", "wall-clock budget");
  return t;
}
ParamTable<Gains> gainsTable() {
  ParamTable<Gains> t;
  t.number("kp", &Gains::kp, 0.0, 100.0, "1/s", "gain")
      .integer("steps", &Gains::steps, 1, 8, "", "sub-steps")
      .integer("pool", &Gains::pool, 16, 1e8, "", "nodes")
      .flag("fast", &Gains::fast, "skip a pass")
      .text("name", &Gains::name, {}, "a label")
      .choice("mode", &Gains::mode, {{"fast", Mode::kFast}, {"exact", Mode::kExact}}, "how")
      .vec3("offset", &Gains::offset, -10.0, 10.0, "m", "where")
      .include(&Gains::budget, budgetTable());
  return t;
}
}  // namespace

TEST(ParamTable, TheSchemaTakesEachDefaultFromTheStruct) {
  const ParamSchema s = gainsTable().schema();
  ASSERT_EQ(s.names(), (std::vector<std::string>{"kp", "steps", "pool", "fast", "name", "mode",
                                                 "offset", "budget_ms"}));
  const Gains d;
  EXPECT_EQ(std::get<double>(s.find("kp")->default_value), d.kp);
  EXPECT_EQ(std::get<std::int64_t>(s.find("steps")->default_value), d.steps);
  EXPECT_EQ(std::get<std::int64_t>(s.find("pool")->default_value), d.pool);
  EXPECT_EQ(std::get<bool>(s.find("fast")->default_value), d.fast);
  EXPECT_EQ(std::get<std::string>(s.find("mode")->default_value), "exact");
  EXPECT_EQ(s.find("mode")->choices, (std::vector<std::string>{"fast", "exact"}));
  EXPECT_EQ(std::get<Vec3>(s.find("offset")->default_value), d.offset);
  EXPECT_EQ(std::get<double>(s.find("budget_ms")->default_value), d.budget.budget_ms);
  EXPECT_EQ(s.find("kp")->rangeText(), "[0, 100]");
  EXPECT_EQ(s.find("kp")->unit, "1/s");
  // Another struct's defaults give another schema from the same table (a plugin whose budget
  // differs from the group's).
  Gains other;
  other.budget.budget_ms = 7.0;
  EXPECT_EQ(std::get<double>(gainsTable().schema(other).find("budget_ms")->default_value), 7.0);
}

TEST(ParamTable, ReadSetsEveryBoundMember) {
  const auto t = gainsTable();
  ParamSet p = ParamSet::defaults(t.schema(), "controller 'pd'");
  p.set("kp", 3.5);
  p.set("steps", std::int64_t{7});
  p.set("pool", std::int64_t{64});
  p.set("fast", true);
  p.set("name", std::string("mine"));
  p.set("mode", std::string("fast"));
  p.set("offset", Vec3(1.0, 2.0, 3.0));
  p.set("budget_ms", std::int64_t{250});  // an integer written where a number goes
  const Gains g = t.read(p);
  EXPECT_EQ(g.kp, 3.5);
  EXPECT_EQ(g.steps, 7);
  EXPECT_EQ(g.pool, 64);
  EXPECT_TRUE(g.fast);
  EXPECT_EQ(g.name, "mine");
  EXPECT_EQ(g.mode, Mode::kFast);
  EXPECT_EQ(g.offset, Vec3(1.0, 2.0, 3.0));
  EXPECT_EQ(g.budget.budget_ms, 250.0);
  // And the defaults read back as the struct's defaults.
  const Gains d = t.read(ParamSet::defaults(t.schema(), "x"));
  EXPECT_EQ(d.kp, Gains().kp);
  EXPECT_EQ(d.mode, Gains().mode);
}

TEST(ParamTable, ReadAndCheckNameTheKeyTheValueAndTheRange) {
  const auto t = gainsTable();
  ParamSet p = ParamSet::defaults(t.schema(), "controller 'pd'");
  p.set("steps", std::int64_t{9});
  try {
    (void)t.read(p);
    FAIL() << "steps = 9 was read";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "controller 'pd': steps = 9 is out of range: allowed [1, 8]");
  }
  Gains g;
  g.kp = -1.0;
  try {
    t.check(g, "controller 'pd'");
    FAIL() << "kp = -1 passed";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "controller 'pd': kp = -1 is out of range: allowed [0, 100] 1/s");
  }
  g = Gains();
  g.budget.budget_ms = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(t.check(g, "c"), ConfigError);
  g = Gains();
  g.offset.z() = 11.0;
  EXPECT_THROW(t.check(g, "c"), ConfigError);
  EXPECT_NO_THROW(t.check(Gains(), "c"));
  ParamSet missing;
  EXPECT_THROW((void)t.read(missing), ConfigError);
}

TEST(ParamTable, ABindingStatedTwiceIsABug) {
  ParamTable<Gains> t;
  t.number("kp", &Gains::kp, 0.0, 1.0, "", "");
  EXPECT_THROW(t.number("kp", &Gains::kp, 0.0, 1.0, "", ""), std::logic_error);
  // A default outside its own range is refused when the schema is made.
  ParamTable<Gains> bad;
  bad.number("kp", &Gains::kp, 5.0, 10.0, "", "");
  EXPECT_THROW((void)bad.schema(), std::logic_error);
}
