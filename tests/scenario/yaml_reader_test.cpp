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

TEST(LoadYaml, ADuplicateKeyNamesTheFileBothLinesAndTheKey) {
  // yaml-cpp keeps both entries: node["k"] finds the first, a dump read back the last.
  EXPECT_EQ(ErrorOf([] { LoadYaml("name: a\nseed: 1\nname: b\n", "s.yaml"); }),
            "s.yaml:3: duplicate key name (lines 1 and 3); give each key once");
  EXPECT_EQ(ErrorOf([] { LoadYaml("dwell:\n  V_T: 1\n  V_M: 2\n  V_T: 3\n", "s.yaml"); }),
            "s.yaml:4: duplicate key dwell.V_T (lines 2 and 4); give each key once");
  EXPECT_EQ(ErrorOf([] { LoadYaml("list:\n  - {a: 1, a: 2}\n", "s.yaml"); }),
            "s.yaml:2: duplicate key list[0].a (twice on line 2); give each key once");
  try {
    LoadYaml("a: 1\na: 2\n", "s.yaml");
    ADD_FAILURE() << "no error";
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.parameter(), "a");
  }
  // The same key in different mappings, and an alias of a checked mapping, are fine.
  const YAML::Node root = LoadYaml("a: &A {k: 1}\nb: *A\nc: {k: 2}\n", "s.yaml");
  EXPECT_EQ(root["b"]["k"].as<int>(), 1);
}

TEST(LoadYaml, NonScalarKeysDepthAndSyntaxGetTheirOwnMessage) {
  EXPECT_EQ(ErrorOf([] { LoadYaml("name: x\n[a, b]: 1\n", "s.yaml"); }),
            "s.yaml:2: a key is a list ([a, b]); expected a plain name such as duration_s");
  EXPECT_EQ(ErrorOf([] { LoadYaml("plant:\n  {a: 1}: 2\n", "s.yaml"); }),
            "s.yaml:2: a key of plant is a mapping ({a: 1}); expected a plain name such as duration_s");
  const std::string deep = "a: " + std::string(600, '[') + std::string(600, ']') + "\n";
  const std::string depth = ErrorOf([&] { LoadYaml(deep, "s.yaml"); });
  EXPECT_EQ(depth.rfind("s.yaml:1: nesting reaches yaml-cpp's depth limit", 0), 0u) << depth;
  EXPECT_EQ(depth.find("bad file"), std::string::npos) << depth;
  EXPECT_EQ(ErrorOf([] { LoadYaml("a: [1, 2\n", "s.yaml"); }).rfind("s.yaml:2: not valid YAML: ", 0), 0u);
}

// GIVEN YAML whose error echoes a control character (a bad escape naming a
// raw byte 0x01, a quoted key holding a newline) THEN the message is still one
// line, the character written as its escape (found by fuzz/scenario_fuzz).
TEST(LoadYaml, AMessageEchoingAControlCharacterIsOneLine) {
  const std::string escape = ErrorOf([] { LoadYaml("a: \"\\\x01\"\n", "s.yaml"); });
  EXPECT_EQ(escape.rfind("s.yaml:1: not valid YAML: unknown escape character: \\x01", 0), 0u) << escape;
  const std::string key = ErrorOf([] {
    const YAML::Node root = LoadYaml("\"a\\nb\": 1\n", "s.yaml");
    YamlReader reader(root, "s.yaml");
    reader.RejectUnknownKeys();
  });
  EXPECT_NE(key.find("a\\nb"), std::string::npos) << key;
  for (const std::string& message : {escape, key}) EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  EXPECT_EQ(OneLine("x\ty\r\x7f"), "x\\ty\\r\\x7f");
}

TEST(ParseDecimalUint64, DecimalDigitsOnlyInRange) {
  EXPECT_EQ(ParseDecimalUint64("0"), 0u);
  EXPECT_EQ(ParseDecimalUint64("010"), 10u);  // not octal
  EXPECT_EQ(ParseDecimalUint64("18446744073709551615"), 18446744073709551615u);
  for (const char* bad : {"", "-1", "+1", "0x10", "1e3", " 1", "1.0", "18446744073709551616", "99999999999999999999999"}) {
    EXPECT_FALSE(ParseDecimalUint64(bad).has_value()) << bad;
  }
}

TEST(YamlReader, SeedsAreDecimalAndNamesStayInsideTheOutputDirectory) {
  YamlReader r(YAML::Load("a: 010\nb: 0x10\nc: -1\nok: run-1\nup: ../x\nsub: a/b\nback: a\\b\ndots: a..b\n"), "f.yaml");
  EXPECT_EQ(r.Seed("a", 1), 10u);
  EXPECT_EQ(ErrorOf([&] { r.Seed("b", 1); }), "f.yaml:2: b = 0x10; expected a decimal integer in 0..18446744073709551615");
  EXPECT_NE(ErrorOf([&] { r.Seed("c", 1); }).find("f.yaml:3: c = -1"), std::string::npos);
  EXPECT_EQ(r.FileName("ok"), "run-1");
  for (const char* key : {"up", "sub", "back", "dots"}) {
    const std::string error = ErrorOf([&] { r.FileName(key); });
    EXPECT_NE(error.find(std::string(key) + " = "), std::string::npos) << error;
    EXPECT_NE(error.find("expected a name usable as a directory name"), std::string::npos) << error;
  }
}

TEST(ApplyOverride, AnEmptyValueOrDuplicateKeysAreRefused) {
  YAML::Node root = YAML::Load("planner:\n  blend: linear\n");
  EXPECT_EQ(ErrorOf([&] { ApplyOverride(root, "planner.blend="); }),
            "--set planner.blend=: no value; expected key=value (leave the key out for its default)");
  EXPECT_NE(ErrorOf([&] { ApplyOverride(root, "planner.blend= "); }).find("no value"), std::string::npos);
  EXPECT_EQ(root["planner"]["blend"].as<std::string>(), "linear");
  EXPECT_EQ(ErrorOf([&] { ApplyOverride(root, "planner={a: 1, a: 2}"); }),
            "--set planner: duplicate key planner.a; give each key once");
  EXPECT_NE(ErrorOf([&] { ApplyOverride(root, "planner={[1]: 2}"); }).find("expected a plain name"), std::string::npos);
}

}  // namespace
}  // namespace dwell::scenario
