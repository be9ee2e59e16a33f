// sweeps.sweep, sweeps.extrude and sweeps.revolve: parameter tables at the top, then the runs.
#include "SweepAlgorithms.h"

#include "SweepSupport.h"
#include "isolab/geom/Sweep.h"
#include "isolab/spec/SpecReader.h"
#include "isolab/spec/SweepSpec.h"

namespace isolab::sweeps {

using namespace plugin;

namespace {

std::vector<ParameterSpec> sweepParameters() {
    return {
        param::path("spec", PathRole::Input).withExtensions({".json"}).withHelp("the sweep spec (docs/sweep-spec.md)"),
        outputParameter(),
        addToSceneParameter(),
    };
}

std::vector<ParameterSpec> extrudeParameters() {
    return {
        param::doubleList("section", std::vector<double>{-5, -5, 5, -5, 5, 5, -5, 5})
            .withListShape(2)
            .withUnits("mm")
            .withHelp("the section polygon u1,v1,u2,v2,... in the plane z = 0, counter-clockwise"),
        param::real("height", 20.0).withMinimum(0, true).withUnits("mm").withHelp("extrusion length along +z"),
        param::integer("segments", 1).withRange(1, 100000).withHelp("steps along the height (more for twist and scale)"),
        param::real("twist", 0.0).withRange(-36000, 36000).withUnits("deg").withHelp("rotation of the section at the top"),
        param::real("end-scale", 1.0).withRange(0, 1000, true).withHelp("section scale at the top"),
        param::boolean("caps", true).withHelp("close both ends"),
        outputParameter(),
        addToSceneParameter(),
    };
}

std::vector<ParameterSpec> revolveParameters() {
    return {
        param::doubleList("profile", std::vector<double>{0, 0, 10, 0, 10, 20, 0, 20})
            .withListShape(2)
            .withUnits("mm")
            .withHelp("the profile r1,z1,r2,z2,... in the (r, z) half-plane (r >= 0)"),
        param::boolean("closed-profile", false).withHelp("the profile is a closed polygon off the axis (a torus-like solid)"),
        param::real("angle", 360.0).withRange(0, 360, true).withUnits("deg").withHelp("revolution angle about +z"),
        param::integer("segments", 64).withRange(3, 100000).withHelp("steps around the axis"),
        param::boolean("caps", true).withHelp("close off-axis ends of full revolutions"),
        outputParameter(),
        addToSceneParameter(),
    };
}

std::vector<geom::Point2> pairs(const std::vector<double>& list) {
    std::vector<geom::Point2> out;
    for (std::size_t i = 0; i + 1 < list.size(); i += 2) out.push_back({list[i], list[i + 1]});
    return out;
}

Result<RunOutput> runSweep(const ParameterValues& values, Context& context) {
    const std::string id = "sweeps.sweep";
    if (auto ok = checkSomethingToDo(values, id); !ok) return Result<RunOutput>::failureFrom(ok);
    const std::filesystem::path specFile = values.getString("spec");
    auto json = spec::readSpecFile(specFile);
    if (!json) return Result<RunOutput>::failureFrom(json);
    if (!context.progress(0.1, "sweeping")) return Result<RunOutput>::failure({cancelledDiagnostic(id)});
    return finishMesh(id, spec::sweepFromSpec(*json, "", specFile), values, context, specFile.stem().string());
}

Result<RunOutput> runExtrude(const ParameterValues& values, Context& context) {
    const std::string id = "sweeps.extrude";
    if (auto ok = checkSomethingToDo(values, id); !ok) return Result<RunOutput>::failureFrom(ok);
    geom::CrossSection section;
    section.points = pairs(values.getList("section"));
    if (section.points.size() < 3) return Result<RunOutput>::failure("needs at least 3 points", id + ": section");
    geom::ExtrusionSpec spec;
    spec.height = values.getDouble("height");
    spec.segments = static_cast<int>(values.getInt("segments"));
    spec.twistRadians = values.getDouble("twist") * kDegrees;
    spec.endScale = values.getDouble("end-scale");
    spec.capped = values.getBool("caps");
    return finishMesh(id, geom::extrude(section, spec), values, context, "extrusion");
}

Result<RunOutput> runRevolve(const ParameterValues& values, Context& context) {
    const std::string id = "sweeps.revolve";
    if (auto ok = checkSomethingToDo(values, id); !ok) return Result<RunOutput>::failureFrom(ok);
    geom::RevolutionSpec spec;
    spec.profile = pairs(values.getList("profile"));
    spec.closedProfile = values.getBool("closed-profile");
    if (spec.profile.size() < (spec.closedProfile ? 3u : 2u)) return Result<RunOutput>::failure("too few profile points", id + ": profile");
    spec.angleRadians = values.getDouble("angle") * kDegrees;
    spec.segments = static_cast<int>(values.getInt("segments"));
    spec.capped = values.getBool("caps");
    return finishMesh(id, geom::revolve(spec), values, context, "revolution");
}

}  // namespace

std::unique_ptr<Algorithm> makeSweepAlgorithm() {
    auto i = sweepInfo("sweeps.sweep", "Sweep from spec", "sweep",
                  "Builds an extrusion, surface of revolution or general sweep from a JSON spec (docs/sweep-spec.md).", {"spec"});
    return makeAlgorithm(std::move(i), sweepParameters(), runSweep);
}

std::unique_ptr<Algorithm> makeExtrudeAlgorithm() {
    return makeAlgorithm(sweepInfo("sweeps.extrude", "Extrusion", "extrude", "Extrudes a section polygon along +z with twist and end scale."),
                         extrudeParameters(), runExtrude);
}

std::unique_ptr<Algorithm> makeRevolveAlgorithm() {
    return makeAlgorithm(sweepInfo("sweeps.revolve", "Surface of revolution", "revolve", "Revolves an (r, z) profile about the z axis."),
                         revolveParameters(), runRevolve);
}

}  // namespace isolab::sweeps
