// YamlReader: typed reads, one-line errors with file, line and dotted key;
// --set overrides.
#include "dwell/scenario/yaml_reader.hpp"

#include <gtest/gtest.h>

#include "dwell/error.hpp"

namespace dwell::scenario {
namespace {

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidParameter& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(YamlReader, ReadsTypedValuesAndRejectsUnknownKeys) {
  YamlReader r(YAML::Load("a: 1.5\nb: [1, 2, 3]\nsection:\n  k: x\n  typo: 2\n"), "f.yaml");
  EXPECT_EQ(r.Number("a"), 1.5);
  EXPECT_EQ(r.Vector("b", 3)[2], 3.0);
  YamlReader section = r.Child("section");
  EXPECT_EQ(section.Choice("k", {"x", "y"}), "x");
  EXPECT_EQ(ErrorOf([&] { section.RejectUnknownKeys(); }), "f.yaml:5: unknown key section.typo; expected one of: k");
  r.RejectUnknownKeys();  // every top-level key was read
}

TEST(YamlReader, ErrorsNameFileLineKeyValueAndRule) {
  YamlReader r(YAML::Load("name: x\ngain: -1\nlist: [1, a]\nmode: z\n"), "s.yaml");
  EXPECT_EQ(ErrorOf([&] { r.Number("gain", std::nullopt, "> 0"); }), "s.yaml:2: gain = -1; expected > 0");
  EXPECT_EQ(ErrorOf([&] { r.Vector("list", 2); }), "s.yaml:3: list = [1, a]; expected a list of 2 numbers");
  EXPECT_EQ(ErrorOf([&] { r.Choice("mode", {"a", "b"}); }), "s.yaml:4: mode = z; expected one of: a, b");
  EXPECT_EQ(ErrorOf([&] { r.Number("missing"); }), "s.yaml:1: missing key missing (a number)");
  EXPECT_EQ(ErrorOf([&] { r.Number("name"); }), "s.yaml:1: name = x; expected a finite number");
}

TEST(YamlReader, DefaultsApplyOnlyWhenAbsent) {
  YamlReader r(YAML::Load("a: 2\n"), "f.yaml");
  EXPECT_EQ(r.Number("a", 7.0), 2.0);
  EXPECT_EQ(r.Number("b", 7.0), 7.0);
  YamlReader absent = r.Child("opt", /*optional=*/true);
  EXPECT_EQ(absent.Integer("n", 3), 3);
}

TEST(YamlReader, MatrixAcceptsScalarDiagonalAndRows) {
  YamlReader r(YAML::Load("s: 0.5\nd: [1, 2]\nm: [[1, 2], [3, 4]]\nbad: [[1], [2]]\n"), "f.yaml");
  EXPECT_EQ(r.Matrix("s", 2)(1, 1), 0.5);
  EXPECT_EQ(r.Matrix("s", 2)(0, 1), 0.0);
  EXPECT_EQ(r.Matrix("d", 2)(1, 1), 2.0);
  EXPECT_EQ(r.Matrix("m", 2)(1, 0), 3.0);
  EXPECT_NE(ErrorOf([&] { r.Matrix("bad", 2); }).find("f.yaml:4: bad"), std::string::npos);
}

TEST(ApplyOverride, SetsNestedKeysAndParsesYamlValues) {
  YAML::Node root = YAML::Load("dwell:\n  V_T: 1\nplanner:\n  weights: [0, 0.3, 0.4, 0.3]\n");
  ApplyOverride(root, "dwell.V_T=2e-4");
  ApplyOverride(root, "planner.weights=[0, 0.5, 0, 0.5]");
  ApplyOverride(root, "new.section.key=3");
  EXPECT_EQ(root["dwell"]["V_T"].as<double>(), 2e-4);
  EXPECT_EQ(root["planner"]["weights"][1].as<double>(), 0.5);
  EXPECT_EQ(root["new"]["section"]["key"].as<int>(), 3);
  EXPECT_NE(ErrorOf([&] { ApplyOverride(root, "no_equals_sign"); }).find("expected key=value"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { ApplyOverride(root, "dwell.V_T.x=1"); }).find("V_T is not a section"), std::string::npos);
}

}  // namespace
}  // namespace dwell::scenario
