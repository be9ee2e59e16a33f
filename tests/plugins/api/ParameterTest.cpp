// Declarative parameters: unknown names rejected, types and ranges checked, messages naming the
// parameter, defaults filled in, command-line text parsed.
#include <catch2/catch.hpp>

#include "isolab/plugin/Parameter.h"

using namespace isolab;
using namespace isolab::plugin;

namespace {
std::vector<ParameterSpec> table() {
    return {param::real("factor", 2.0).withRange(0, 10, true, false),
            param::integer("steps", 8).withRange(1, 100),
            param::choice("about", {"centroid", "origin"}, "centroid"),
            param::path("output", PathRole::Output).withExtensions({".ply", ".STL"}),
            param::vec3("offset", Vec3{0, 0, 0}).withUnits("mm"),
            param::doubleList("matrix", std::vector<double>(16, 0.0)).withListShape(1, 16),
            param::boolean("verbose", false)};
}
std::string allText(const Result<ParameterValues>& r) {
    std::string s;
    for (const auto& d : r.diagnostics()) s += d.text() + "\n";
    return s;
}
}  // namespace

TEST_CASE("validateParameters: defaults are filled and types kept", "[plugins][parameters]") {
    auto v = validateParameters(table(), {{"output", Value(std::string("a.ply"))}, {"factor", Value(std::int64_t{3})}}, "test.alg");
    REQUIRE(v);
    CHECK(v->getDouble("factor") == 3.0);
    CHECK(std::holds_alternative<double>(*v->find("factor")));  // a whole number given for a real
    CHECK(v->getInt("steps") == 8);
    CHECK(v->getString("about") == "centroid");
    CHECK(v->getVec3("offset") == Vec3{0, 0, 0});
    CHECK(v->getList("matrix").size() == 16);
    CHECK_FALSE(v->getBool("verbose"));
}

TEST_CASE("validateParameters: an unknown name is rejected and the known ones listed", "[plugins][parameters]") {
    auto v = validateParameters(table(), {{"output", Value(std::string("a.ply"))}, {"fator", Value(2.0)}}, "test.alg");
    REQUIRE_FALSE(v);
    REQUIRE(v.diagnostics().size() == 1);
    CHECK(v.diagnostics()[0].location == "test.alg");
    CHECK_THAT(v.errorText(), Catch::Contains("unknown parameter 'fator'") && Catch::Contains("known: factor, steps"));
}

TEST_CASE("validateParameters: out of range values name the parameter and the range", "[plugins][parameters]") {
    const auto value = GENERATE(Value(0.0), Value(-1.0), Value(10.5), Value(std::numeric_limits<double>::infinity()));
    CAPTURE(formatValue(value));
    auto v = validateParameters(table(), {{"output", Value(std::string("a.ply"))}, {"factor", value}}, "test.alg");
    REQUIRE_FALSE(v);
    CHECK_THAT(v.errorText(), Catch::Contains("parameter 'factor'"));
    if (std::isfinite(std::get<double>(value))) CHECK_THAT(v.errorText(), Catch::Contains("range (0, 10]"));
    // The bounds themselves: exclusive 0 refused (above), inclusive 10 accepted.
    CHECK(validateParameters(table(), {{"output", Value(std::string("a.ply"))}, {"factor", Value(10.0)}}, "t"));
}

TEST_CASE("validateParameters: wrong types, bad choices, extensions and missing required ones", "[plugins][parameters]") {
    auto v = validateParameters(table(),
                                {{"factor", Value(std::string("two"))},
                                 {"steps", Value(2.5)},
                                 {"about", Value(std::string("middle"))},
                                 {"offset", Value(std::vector<double>{1, 2})},
                                 {"matrix", Value(std::vector<double>{1, 2, 3})},
                                 {"verbose", Value(std::int64_t{1})}},
                                "test.alg");
    REQUIRE_FALSE(v);
    const std::string text = allText(v);
    CAPTURE(text);
    CHECK(v.diagnostics().size() == 7);
    CHECK_THAT(text, Catch::Contains("parameter 'factor' needs a number, not text (two)"));
    CHECK_THAT(text, Catch::Contains("parameter 'steps' needs a whole number, not a number (2.5)"));
    CHECK_THAT(text, Catch::Contains("parameter 'about' 'middle' is not one of centroid, origin"));
    CHECK_THAT(text, Catch::Contains("parameter 'offset' needs three numbers"));
    CHECK_THAT(text, Catch::Contains("parameter 'matrix' needs 16 numbers, not 3"));
    CHECK_THAT(text, Catch::Contains("parameter 'verbose' needs true or false"));
    CHECK_THAT(text, Catch::Contains("parameter 'output' is required"));

    auto ext = validateParameters(table(), {{"output", Value(std::string("mesh.vtk"))}}, "test.alg");
    REQUIRE_FALSE(ext);
    CHECK_THAT(ext.errorText(), Catch::Contains("'mesh.vtk' needs the extension .ply, .stl"));
    CHECK(validateParameters(table(), {{"output", Value(std::string("MESH.Stl"))}}, "t"));  // case-insensitive
}

TEST_CASE("parseParameterValue: command-line text for each type", "[plugins][parameters]") {
    const auto specs = table();
    auto spec = [&](const char* name) { return *findParameter(specs, name); };
    CHECK(std::get<double>(*parseParameterValue(spec("factor"), "2.5")) == 2.5);
    CHECK_FALSE(parseParameterValue(spec("factor"), "2.5mm"));
    CHECK_FALSE(parseParameterValue(spec("factor"), "11"));
    CHECK(std::get<std::int64_t>(*parseParameterValue(spec("steps"), "42")) == 42);
    CHECK_FALSE(parseParameterValue(spec("steps"), "4.2"));
    CHECK(std::get<Vec3>(*parseParameterValue(spec("offset"), "1, -2,3e1")) == Vec3{1, -2, 30});
    CHECK_FALSE(parseParameterValue(spec("offset"), "1,2"));
    CHECK_FALSE(parseParameterValue(spec("offset"), "1,2,3,"));
    CHECK(std::get<bool>(*parseParameterValue(spec("verbose"), "yes")));
    CHECK_FALSE(std::get<bool>(*parseParameterValue(spec("verbose"), "off")));
    CHECK_FALSE(parseParameterValue(spec("verbose"), "maybe"));
    CHECK(std::get<NodeRef>(*parseParameterValue(param::nodeRef("mesh", "mesh"), "7")).id == 7);
    CHECK_FALSE(parseParameterValue(param::nodeRef("mesh", "mesh"), "0"));
    // formatValue reads back.
    const Value v = Vec3{0.1, 1e-300, -2};
    CHECK(*parseParameterValue(spec("offset"), formatValue(v)) == v);
}

TEST_CASE("checkParameterTable: malformed tables are refused", "[plugins][parameters]") {
    CHECK(checkParameterTable(table(), "t"));
    auto bad = checkParameterTable({param::real("Factor", 1.0), param::real("x", 5.0).withRange(0, 1), param::real("x", 0.5),
                                    param::choice("mode", {}), param::real("help", 1.0)},
                                   "t");
    REQUIRE_FALSE(bad);
    CHECK(bad.diagnostics().size() == 5);
}
