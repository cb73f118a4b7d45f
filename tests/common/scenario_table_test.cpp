#include "demfdm/common/scenario_table.hpp"

#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "demfdm/common/text_hash.hpp"

namespace demfdm {
namespace {

// The message of the ScenarioError thrown by `f`; fails the test when nothing (or something else) is thrown.
template <typename F>
std::string scenario_error_of(F&& f) {
  try {
    f();
  } catch (const ScenarioError& error) {
    return error.what();
  }
  ADD_FAILURE() << "no ScenarioError thrown";
  return "";
}

ScenarioTable parse(const std::string& text) { return ScenarioTable::from_string(text, "scenarios/x.toml"); }

TEST(ScenarioTable, ReadsTypedValuesAndNestedKeys) {
  const auto scenario = parse(R"(
[dem]
gravity = -9.81
cycles = 10
dense = true
[dem.damping]
local = 0.7
[fdm]
model = "mcc"
)");
  const auto dem = scenario.table("dem");
  EXPECT_EQ(dem.real("gravity", RealRange::any()), -9.81);
  EXPECT_EQ(dem.integer("cycles", IntegerRange::positive()), 10);
  EXPECT_TRUE(dem.boolean("dense"));
  EXPECT_EQ(dem.real("damping.local", RealRange::closed_open(0, 1)), 0.7);
  EXPECT_EQ(dem.table("damping").path(), "dem.damping");
  EXPECT_EQ(scenario.string("fdm.model", {"elastic", "mohr_coulomb", "mcc"}), "mcc");
  EXPECT_NO_THROW(scenario.finish());
}

TEST(ScenarioTable, IntegersAreAcceptedAsNumbers) {
  const auto scenario = parse("g = 10\n");
  const double g = scenario.real("g", RealRange::positive());
  EXPECT_EQ(g, 10.0);
}

TEST(ScenarioTable, IntegralFloatsAreAcceptedAsIntegers) {
  const auto scenario = parse("cycles = 1e6\nbad = 2.5\n");
  EXPECT_EQ(scenario.integer("cycles", IntegerRange::positive()), 1000000);
  EXPECT_EQ(scenario_error_of([&] { scenario.integer("bad", IntegerRange::any()); }),
            "scenario error: scenarios/x.toml: key 'bad' = 2.5 is not an integer");
}

TEST(ScenarioTable, DefaultsApplyOnlyWhenAbsent) {
  const auto scenario = parse("[dem]\nseed = 7\n");
  const auto dem = scenario.table("dem");
  EXPECT_EQ(dem.integer("seed", 1, IntegerRange::non_negative()), 7);
  EXPECT_EQ(dem.integer("threads", 1, IntegerRange::positive()), 1);
  EXPECT_EQ(dem.real("friction", 0.5, RealRange::non_negative()), 0.5);
  EXPECT_FALSE(dem.boolean("verbose", false));
  EXPECT_EQ(dem.string("contact", "linear", {"linear", "hertz"}), "linear");
  EXPECT_EQ(dem.real_array("gravity", {0.0, -9.81}, ArraySize::exactly(2), RealRange::any()),
            (std::vector<double>{0.0, -9.81}));
  EXPECT_FALSE(dem.optional_table("walls").has_value());
  EXPECT_TRUE(dem.table_array("layers").empty());
  EXPECT_NO_THROW(scenario.finish());
}

TEST(ScenarioTable, DefaultOutsideAllowedIsAProgrammingError) {
  const auto scenario = parse("");
  EXPECT_THROW(scenario.real("x", 2.0, RealRange::closed(0, 1)), std::invalid_argument);
  EXPECT_THROW(scenario.integer("n", 0, IntegerRange::positive()), std::invalid_argument);
  EXPECT_THROW(scenario.string("s", "z", {"a", "b"}), std::invalid_argument);
}

TEST(ScenarioTable, OutOfRangeNamesFileKeyValueAndRange) {
  const auto scenario = parse("[dem.damping]\nlocal = 1.5\n");
  EXPECT_EQ(scenario_error_of([&] { scenario.table("dem").real("damping.local", RealRange::closed_open(0, 1)); }),
            "scenario error: scenarios/x.toml: key 'dem.damping.local' = 1.5 is out of range; allowed 0 <= value < 1");
}

TEST(ScenarioTable, IntegerOutOfRange) {
  const auto scenario = parse("[fdm]\nzones = 0\n");
  EXPECT_EQ(scenario_error_of([&] { scenario.integer("fdm.zones", IntegerRange::positive()); }),
            "scenario error: scenarios/x.toml: key 'fdm.zones' = 0 is out of range; allowed value > 0");
}

TEST(ScenarioTable, StringNotInAllowedSet) {
  const auto scenario = parse("[fdm]\nmodel = \"camclay\"\n");
  EXPECT_EQ(scenario_error_of([&] { scenario.string("fdm.model", {"elastic", "mohr_coulomb", "mcc"}); }),
            "scenario error: scenarios/x.toml: key 'fdm.model' = \"camclay\" is not allowed; allowed one of "
            "\"elastic\", \"mohr_coulomb\", \"mcc\"");
}

TEST(ScenarioTable, EmptyAllowedSetAcceptsAnyString) {
  const auto scenario = parse("name = \"anything\"\n");
  EXPECT_EQ(scenario.string("name", std::vector<std::string>{}), "anything");
}

TEST(ScenarioTable, WrongTypeNamesFoundAndExpected) {
  const auto scenario = parse("[dem]\ngravity = \"down\"\nflag = 1\nname = 3\n");
  EXPECT_EQ(scenario_error_of([&] { scenario.real("dem.gravity", RealRange::any()); }),
            "scenario error: scenarios/x.toml: key 'dem.gravity' has type string; expected number");
  EXPECT_EQ(scenario_error_of([&] { scenario.boolean("dem.flag"); }),
            "scenario error: scenarios/x.toml: key 'dem.flag' has type integer; expected boolean");
  EXPECT_EQ(scenario_error_of([&] { scenario.string("dem.name", {}); }),
            "scenario error: scenarios/x.toml: key 'dem.name' has type integer; expected string");
  EXPECT_EQ(scenario_error_of([&] { scenario.table("dem.gravity"); }),
            "scenario error: scenarios/x.toml: key 'dem.gravity' has type string; expected table");
  EXPECT_EQ(scenario_error_of([&] { scenario.real("dem.gravity.x", RealRange::any()); }),
            "scenario error: scenarios/x.toml: key 'dem.gravity' has type string; expected table");
}

TEST(ScenarioTable, NonFiniteNumbersAreRejected) {
  const auto scenario = parse("a = nan\nb = inf\n");
  EXPECT_EQ(scenario_error_of([&] { scenario.real("a", RealRange::any()); }),
            "scenario error: scenarios/x.toml: key 'a' = nan is not a finite number");
  EXPECT_EQ(scenario_error_of([&] { scenario.real("b", RealRange::any()); }),
            "scenario error: scenarios/x.toml: key 'b' = inf is not a finite number");
}

TEST(ScenarioTable, MissingRequiredKey) {
  const auto scenario = parse("[fdm.grid]\nwidth = 0.15\n");
  EXPECT_EQ(scenario_error_of([&] { scenario.table("fdm").real("grid.height", RealRange::positive()); }),
            "scenario error: scenarios/x.toml: missing required key 'fdm.grid.height'");
  EXPECT_EQ(scenario_error_of([&] { scenario.table("dem"); }),
            "scenario error: scenarios/x.toml: missing required key 'dem'");
  EXPECT_EQ(scenario_error_of([&] { scenario.table_array("fdm.layers", ArraySize::at_least(1)); }),
            "scenario error: scenarios/x.toml: missing required key 'fdm.layers'");
}

TEST(ScenarioTable, UnknownKeyWithSuggestion) {
  const auto scenario = parse("[dem]\ndampign = 0.7\n");
  EXPECT_EQ(scenario.table("dem").real("damping", 0.0, RealRange::closed_open(0, 1)), 0.0);
  EXPECT_EQ(scenario_error_of([&] { scenario.finish(); }),
            "scenario error: scenarios/x.toml: unknown key 'dem.dampign' (did you mean 'dem.damping'?)");
}

TEST(ScenarioTable, UnknownTableWithSuggestion) {
  const auto scenario = parse("[dme]\nx = 1\n");
  EXPECT_FALSE(scenario.optional_table("dem").has_value());
  EXPECT_EQ(scenario_error_of([&] { scenario.finish(); }),
            "scenario error: scenarios/x.toml: unknown key 'dme' (did you mean 'dem'?)");
}

TEST(ScenarioTable, UnknownKeyWithoutPlausibleSuggestion) {
  const auto scenario = parse("[dem]\nradius = 1\ncompletely_different = 2\n");
  EXPECT_EQ(scenario.real("dem.radius", RealRange::positive()), 1.0);
  EXPECT_EQ(scenario_error_of([&] { scenario.finish(); }),
            "scenario error: scenarios/x.toml: unknown key 'dem.completely_different'");
}

TEST(ScenarioTable, SeveralUnknownKeysInFileOrder) {
  const auto scenario = parse("zeta = 1\nalpha = 2\n[dem]\nradiuss = 3\n");
  scenario.real("dem.radius", 1.0, RealRange::positive());
  EXPECT_EQ(scenario_error_of([&] { scenario.finish(); }),
            "scenario error: scenarios/x.toml: unknown key 'zeta'; also unknown: 'alpha', 'dem.radiuss' (did you "
            "mean 'dem.radius'?)");
}

TEST(ScenarioTable, UnknownKeysInsideArrayOfTables) {
  const auto scenario = parse(R"(
[[fdm.layers]]
thickness = 0.2
[[fdm.layers]]
thiknes = 0.3
)");
  const auto layers = scenario.table_array("fdm.layers", ArraySize::at_least(1));
  ASSERT_EQ(layers.size(), 2u);
  EXPECT_EQ(layers[0].path(), "fdm.layers[0]");
  EXPECT_EQ(layers[0].real("thickness", RealRange::positive()), 0.2);
  EXPECT_EQ(scenario_error_of([&] { layers[1].real("thickness", RealRange::positive()); }),
            "scenario error: scenarios/x.toml: missing required key 'fdm.layers[1].thickness'");
  EXPECT_EQ(scenario_error_of([&] { scenario.finish(); }),
            "scenario error: scenarios/x.toml: unknown key 'fdm.layers[1].thiknes' (did you mean "
            "'fdm.layers[1].thickness'?)");
}

TEST(ScenarioTable, ArrayOfTablesCountAndElementType) {
  const auto scenario = parse("walls = [{x = 1}, 2]\n[[layer]]\nx = 1\n");
  EXPECT_EQ(scenario_error_of([&] { scenario.table_array("walls"); }),
            "scenario error: scenarios/x.toml: key 'walls[1]' has type integer; expected table");
  EXPECT_EQ(scenario_error_of([&] { scenario.table_array("layer", ArraySize::at_least(2)); }),
            "scenario error: scenarios/x.toml: key 'layer' has 1 element; allowed at least 2 elements");
}

TEST(ScenarioTable, RealArrays) {
  const auto scenario = parse("g = [0, -9.81]\nthree = [1.0, 2.0, 3.0]\nmixed = [1.0, \"a\"]\nneg = [1.0, -1.0]\n");
  EXPECT_EQ(scenario.real_array("g", ArraySize::exactly(2), RealRange::any()), (std::vector<double>{0.0, -9.81}));
  EXPECT_EQ(scenario_error_of([&] { scenario.real_array("three", ArraySize::exactly(2), RealRange::any()); }),
            "scenario error: scenarios/x.toml: key 'three' has 3 elements; allowed exactly 2 elements");
  EXPECT_EQ(scenario_error_of([&] { scenario.real_array("mixed", ArraySize::any(), RealRange::any()); }),
            "scenario error: scenarios/x.toml: key 'mixed[1]' has type string; expected number");
  EXPECT_EQ(scenario_error_of([&] { scenario.real_array("neg", ArraySize::any(), RealRange::positive()); }),
            "scenario error: scenarios/x.toml: key 'neg[1]' = -1 is out of range; allowed value > 0");
  EXPECT_EQ(scenario_error_of([&] { scenario.real_array("g.x", ArraySize::any(), RealRange::any()); }),
            "scenario error: scenarios/x.toml: key 'g' has type array; expected table");
}

TEST(ScenarioTable, StringArrays) {
  const auto scenario = parse("fields = [\"radius\", \"velocity\"]\nbad = [\"radius\", \"colour\"]\n");
  const std::vector<std::string> allowed = {"radius", "velocity", "force"};
  EXPECT_EQ(scenario.string_array("fields", ArraySize::at_least(1), allowed),
            (std::vector<std::string>{"radius", "velocity"}));
  EXPECT_EQ(scenario.string_array("missing", {"force"}, ArraySize::any(), allowed), std::vector<std::string>{"force"});
  EXPECT_EQ(scenario_error_of([&] { scenario.string_array("bad", ArraySize::any(), allowed); }),
            "scenario error: scenarios/x.toml: key 'bad[1]' = \"colour\" is not allowed; allowed one of \"radius\", "
            "\"velocity\", \"force\"");
  EXPECT_THROW(scenario.string_array("other", {"mass"}, ArraySize::any(), allowed), std::invalid_argument);
}

TEST(ScenarioTable, ParseErrorCarriesLineAndColumn) {
  const std::string message = scenario_error_of([] { parse("a = 1\nb = 2\nc = = 3\n"); });
  EXPECT_EQ(message.rfind("scenario error: scenarios/x.toml:3:", 0), 0u) << message;
  EXPECT_NE(message.find(": TOML parse error: "), std::string::npos) << message;
  // The column is a positive number between the line and the description.
  const std::size_t line_end = std::string("scenario error: scenarios/x.toml:3:").size();
  EXPECT_GT(std::stoi(message.substr(line_end)), 0);
}

TEST(ScenarioTable, DuplicateKeyIsAParseError) {
  const std::string message = scenario_error_of([] { parse("[dem]\nx = 1\nx = 2\n"); });
  EXPECT_EQ(message.rfind("scenario error: scenarios/x.toml:3:", 0), 0u) << message;
}

TEST(ScenarioTable, CannotOpenMissingFile) {
  EXPECT_EQ(scenario_error_of([] { ScenarioTable::from_file("nope.toml"); }),
            "scenario error: cannot open scenario file 'nope.toml': No such file or directory");
  EXPECT_EQ(scenario_error_of([] { ScenarioTable::from_file("."); }),
            "scenario error: cannot open scenario file '.': Is a directory");
}

TEST(ScenarioTable, FromFileKeepsTextAndHash) {
  const std::string text = "# a scene\n[dem]\nradius = 0.01\n";
  {
    std::ofstream out("scenario_table_from_file.toml", std::ios::binary);
    out << text;
  }
  const auto scenario = ScenarioTable::from_file("scenario_table_from_file.toml");
  EXPECT_EQ(scenario.text(), text);
  EXPECT_EQ(scenario.text_hash(), fnv1a_64(text));
  EXPECT_EQ(scenario.source_name(), "scenario_table_from_file.toml");
  EXPECT_EQ(scenario.real("dem.radius", RealRange::positive()), 0.01);
  scenario.finish();
  std::remove("scenario_table_from_file.toml");
}

TEST(ScenarioTable, OversizedTextIsRejectedBeforeParsing) {
  const std::string big(ScenarioTable::kMaxTextBytes + 1, ' ');
  const std::string message = scenario_error_of([&] { ScenarioTable::from_string(big, "big.toml"); });
  EXPECT_NE(message.find("allowed at most"), std::string::npos) << message;
}

TEST(ScenarioTable, IgnoredSectionsAreNotUnknown) {
  const auto scenario = parse("[plot]\nstyle = 1\ncolour = 2\n[dem]\nx = 1\n");
  scenario.ignore("plot");
  scenario.real("dem.x", RealRange::any());
  EXPECT_NO_THROW(scenario.finish());
}

TEST(ScenarioTable, ContainsDoesNotCountAsRead) {
  const auto scenario = parse("[dem]\nx = 1\n");
  EXPECT_TRUE(scenario.contains("dem.x"));
  EXPECT_FALSE(scenario.contains("dem.y"));
  EXPECT_FALSE(scenario.contains("fdm.x"));
  EXPECT_THROW(scenario.finish(), ScenarioError);
}

TEST(ScenarioTable, SubTableFinishChecksOnlyThatTable) {
  const auto scenario = parse("[dem]\nx = 1\n[fdm]\ny = 2\n");
  const auto dem = scenario.table("dem");
  dem.real("x", RealRange::any());
  EXPECT_NO_THROW(dem.finish());
  EXPECT_EQ(scenario_error_of([&] { scenario.finish(); }), "scenario error: scenarios/x.toml: unknown key 'fdm'");
}

TEST(ScenarioTable, CopiesShareTheReadRecord) {
  const auto scenario = parse("[dem]\nx = 1\n");
  const ScenarioTable copy = scenario;  // NOLINT(performance-unnecessary-copy-initialization)
  copy.real("dem.x", RealRange::any());
  EXPECT_NO_THROW(scenario.finish());
  EXPECT_EQ(copy.text_hash(), scenario.text_hash());
}

TEST(ScenarioTable, CrossKeyErrorsUseTheStandardForm) {
  const auto scenario = parse("[dem]\nradius_min = 0.02\nradius_max = 0.01\n");
  const auto dem = scenario.table("dem");
  const double lo = dem.real("radius_min", RealRange::positive());
  const double hi = dem.real("radius_max", RealRange::positive());
  ASSERT_LT(hi, lo);
  const ScenarioError error = dem.error("radius_max", "= 0.01 must exceed 'dem.radius_min' = 0.02");
  EXPECT_STREQ(error.what(),
               "scenario error: scenarios/x.toml: key 'dem.radius_max' = 0.01 must exceed 'dem.radius_min' = 0.02");
}

TEST(ValueRange, DescribesEveryKind) {
  EXPECT_EQ(RealRange::closed(0, 1).describe(), "0 <= value <= 1");
  EXPECT_EQ(RealRange::open(0, 1).describe(), "0 < value < 1");
  EXPECT_EQ(RealRange::closed_open(0, 1).describe(), "0 <= value < 1");
  EXPECT_EQ(RealRange::open_closed(0, 0.5).describe(), "0 < value <= 0.5");
  EXPECT_EQ(RealRange::positive().describe(), "value > 0");
  EXPECT_EQ(RealRange::non_negative().describe(), "value >= 0");
  EXPECT_EQ(RealRange::at_most(3).describe(), "value <= 3");
  EXPECT_EQ(RealRange::less_than(-1.5).describe(), "value < -1.5");
  EXPECT_EQ(RealRange::any().describe(), "any number");
  EXPECT_EQ(IntegerRange::any().describe(), "any integer");
}

TEST(ValueRange, ContainsHonoursOpenAndClosedEnds) {
  EXPECT_TRUE(RealRange::closed_open(0, 1).contains(0.0));
  EXPECT_FALSE(RealRange::closed_open(0, 1).contains(1.0));
  EXPECT_FALSE(RealRange::open(0, 1).contains(0.0));
  EXPECT_TRUE(RealRange::closed(0, 1).contains(1.0));
  EXPECT_FALSE(RealRange::positive().contains(0.0));
  EXPECT_TRUE(RealRange::non_negative().contains(0.0));
  EXPECT_FALSE(RealRange::any().contains(std::nan("")));
  EXPECT_TRUE(IntegerRange::at_least(3).contains(3));
  EXPECT_FALSE(IntegerRange::greater_than(3).contains(3));
}

TEST(TextHash, MatchesPublishedFnv1aVectors) {
  // Test vectors of the FNV reference (Fowler/Noll/Vo), 64-bit FNV-1a.
  EXPECT_EQ(fnv1a_64(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(fnv1a_64("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(fnv1a_64("foobar"), 0x85944171f73967e8ull);
  EXPECT_EQ(hash_hex(0xaf63dc4c8601ec8cull), "af63dc4c8601ec8c");
  EXPECT_EQ(hash_hex(1), "0000000000000001");
}

}  // namespace
}  // namespace demfdm

namespace demfdm {
namespace {

// Hostile input: mutated versions of a valid scenario either parse or throw ScenarioError, and the getters
// on whatever parsed throw nothing but ScenarioError. Deterministic (fixed seed), a few thousand cases.
TEST(ScenarioTable, MutatedInputOnlyEverThrowsScenarioError) {
  const std::string valid = R"([dem]
gravity = [0.0, -9.81]
cycles = 1000
[dem.damping]
local = 0.7
[fdm]
model = "mcc"
[[fdm.layers]]
thickness = 0.2
)";
  const std::string alphabet = "[]{}=\".,#\n\t 0123456789eE+-_abcxyz'\\\x01\x7f\xc3\xa9";
  std::uint64_t state = 0x9e3779b97f4a7c15ull;
  auto next = [&state] {  // splitmix64
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  };
  int parsed = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::string text = valid;
    const int edits = 1 + static_cast<int>(next() % 4);
    for (int e = 0; e < edits; ++e) {
      const std::size_t at = next() % (text.size() + 1);
      const char c = alphabet[next() % alphabet.size()];
      switch (next() % 3) {
        case 0: text.insert(at, 1, c); break;
        case 1: if (at < text.size()) text[at] = c; break;
        default: if (at < text.size()) text.erase(at, 1); break;
      }
    }
    try {
      const auto scenario = ScenarioTable::from_string(text, "fuzz.toml");
      ++parsed;
      try {
        scenario.real_array("dem.gravity", ArraySize::exactly(2), RealRange::any());
        scenario.integer("dem.cycles", IntegerRange::positive());
        scenario.real("dem.damping.local", RealRange::closed_open(0, 1));
        scenario.string("fdm.model", {"elastic", "mohr_coulomb", "mcc"});
        for (const auto& layer : scenario.table_array("fdm.layers", ArraySize::at_least(1))) {
          layer.real("thickness", RealRange::positive());
        }
        scenario.finish();
      } catch (const ScenarioError& error) {
        ASSERT_EQ(std::string(error.what()).rfind("scenario error: fuzz.toml", 0), 0u) << error.what();
      }
    } catch (const ScenarioError& error) {
      ASSERT_EQ(std::string(error.what()).rfind("scenario error: fuzz.toml:", 0), 0u) << error.what();
    }
  }
  // The mutations must leave a fair share parseable, or the getters above were never exercised.
  EXPECT_GT(parsed, 300);
}

}  // namespace
}  // namespace demfdm
