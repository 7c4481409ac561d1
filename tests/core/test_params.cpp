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
