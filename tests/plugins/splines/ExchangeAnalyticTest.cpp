// Files written by OCCT itself, with analytic geometry (spheres, tori, cylinders, cones, circles,
// ellipses) and in other units: what readStep/readIges return lies on the analytic surface or
// curve, in millimetres.
#include <catch2/catch.hpp>

#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepPrimAPI_MakeCone.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepPrimAPI_MakeSphere.hxx>
#include <BRepPrimAPI_MakeTorus.hxx>
#include <BRep_Builder.hxx>
#include <IGESControl_Controller.hxx>
#include <IGESControl_Writer.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_PrinterOStream.hxx>
#include <STEPControl_Controller.hxx>
#include <STEPControl_Writer.hxx>
#include <TopoDS_Compound.hxx>
#include <gp_Circ.hxx>
#include <gp_Elips.hxx>

#include "ExchangeSupport.h"
#include "TempDir.h"

using namespace isolab;
using namespace isolab::test;

namespace {

/// OCCT's writers print statistics to stdout; the test's output is Catch's.
void quietOcct() { Message::DefaultMessenger()->RemovePrinters(STANDARD_TYPE(Message_PrinterOStream)); }

/// Writes @p shape as OCCT's own STEPControl_Writer does, in @p unit ("MM", "M", "INCH").
void writeOcctStep(const TopoDS_Shape& shape, const std::filesystem::path& path, const char* unit = "MM") {
    quietOcct();
    STEPControl_Controller::Init();
    REQUIRE(Interface_Static::SetCVal("write.step.unit", unit));
    STEPControl_Writer writer;
    REQUIRE(writer.Transfer(shape, STEPControl_AsIs) == IFSelect_RetDone);
    REQUIRE(writer.Write(path.c_str()) == IFSelect_RetDone);
    Interface_Static::SetCVal("write.step.unit", "MM");
}

void writeOcctIges(const TopoDS_Shape& shape, const std::filesystem::path& path, const char* unit = "MM") {
    quietOcct();
    IGESControl_Controller::Init();
    IGESControl_Writer writer(unit, 1);  // BRep mode: faces in a shell (186/510/514)
    REQUIRE(writer.AddShape(shape));
    writer.ComputeModel();
    REQUIRE(writer.Write(path.c_str()));
}

/// The surface's values on a 21 x 21 grid over its domain.
std::vector<Point3> surfaceGrid(const NurbsSurface& s) {
    std::vector<double> u, v;
    const double u0 = s.knotsU[s.degreeU], u1 = s.knotsU[s.knotsU.size() - s.degreeU - 1];
    const double v0 = s.knotsV[s.degreeV], v1 = s.knotsV[s.knotsV.size() - s.degreeV - 1];
    for (double a : samples(u0, u1, 20))
        for (double b : samples(v0, v1, 20)) {
            u.push_back(a);
            v.push_back(b);
        }
    return splines::occtSurfacePoints(s, u, v);
}

template <class F>
double maxOf(const std::vector<Point3>& points, F f) {
    double e = 0;
    for (const Point3& p : points) e = std::max(e, std::abs(f(p)));
    return e;
}

std::vector<SplineShape> readBack(const Format& format, const std::filesystem::path& path) {
    auto read = format.read(path, {});
    INFO(read.errorText());
    REQUIRE(read);
    for (const SplineShape& s : *read) CHECK((s.isCurve() ? geom::checkNurbsCurve(s.curve()) : geom::checkNurbsSurface(s.surface())));
    return std::move(*read);
}

}  // namespace

TEST_CASE("readStep/readIges: OCCT's sphere, torus, cylinder and cone read as NURBS on the analytic surfaces", "[splines][step][iges]") {
    const Format& format = GENERATE(std::cref(kStep), std::cref(kIges));
    CAPTURE(format.name);
    TempDir dir;
    const auto path = dir / (std::string("analytic") + format.extension);
    const gp_Pnt centre(10, -5, 3);
    const double radius = 25, major = 40, minor = 10, cylR = 15, height = 50;
    TopoDS_Compound all;
    BRep_Builder builder;
    builder.MakeCompound(all);
    builder.Add(all, BRepPrimAPI_MakeSphere(centre, radius).Shape());
    builder.Add(all, BRepPrimAPI_MakeTorus(gp_Ax2(gp_Pnt(200, 0, 0), gp_Dir(0, 0, 1)), major, minor).Shape());
    builder.Add(all, BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(0, 200, 0), gp_Dir(0, 0, 1)), cylR, height).Shape());
    if (format.name == kStep.name) writeOcctStep(all, path);
    else writeOcctIges(all, path);

    const auto shapes = readBack(format, path);
    int spheres = 0, tori = 0, lateral = 0, caps = 0;
    double sphereError = 0, torusError = 0, cylinderError = 0;
    for (const SplineShape& s : shapes) {
        REQUIRE(s.isSurface());
        const auto points = surfaceGrid(s.surface());
        const double onSphere = maxOf(points, [&](const Point3& p) { return geom::distance(p, {centre.X(), centre.Y(), centre.Z()}) - radius; });
        const double onTorus = maxOf(points, [&](const Point3& p) {
            const double ring = std::hypot(p.x - 200, p.y) - major;
            return std::sqrt(ring * ring + p.z * p.z) - minor;
        });
        const double onCylinder = maxOf(points, [&](const Point3& p) { return std::hypot(p.x, p.y - 200) - cylR; });
        const double onCap = std::min(maxOf(points, [](const Point3& p) { return p.z; }), maxOf(points, [&](const Point3& p) { return p.z - height; }));
        if (onSphere < 1e-6) {
            ++spheres;
            sphereError = std::max(sphereError, onSphere);
            CHECK(s.surface().rational());
        } else if (onTorus < 1e-6) {
            ++tori;
            torusError = std::max(torusError, onTorus);
            CHECK(s.surface().rational());
        } else if (onCylinder < 1e-6) {
            ++lateral;
            cylinderError = std::max(cylinderError, onCylinder);
        } else if (onCap < 1e-9) {
            ++caps;
        } else {
            FAIL_CHECK("surface '" << s.name << "' is on none of the solids");
        }
    }
    CHECK(spheres == 1);
    CHECK(tori == 1);
    CHECK(lateral == 1);
    CHECK(caps == 2);
    CHECK(sphereError < 1e-9);
    CHECK(torusError < 1e-9);
    CHECK(cylinderError < 1e-9);
}

TEST_CASE("readStep: a cone, circles and an ellipse arc read as exact rational NURBS", "[splines][step]") {
    TempDir dir;
    const double r = 12, a = 30, b = 10;
    TopoDS_Compound all;
    BRep_Builder builder;
    builder.MakeCompound(all);
    builder.Add(all, BRepPrimAPI_MakeCone(20, 5, 40).Shape());
    builder.Add(all, BRepBuilderAPI_MakeEdge(gp_Circ(gp_Ax2(gp_Pnt(0, 0, 100), gp_Dir(0, 0, 1)), r)).Edge());
    builder.Add(all, BRepBuilderAPI_MakeEdge(gp_Elips(gp_Ax2(gp_Pnt(0, 0, 200), gp_Dir(0, 0, 1)), a, b), 0.3, 2.5).Edge());
    writeOcctStep(all, dir / "conics.step");
    const auto shapes = readBack(kStep, dir / "conics.step");
    int circles = 0, ellipses = 0, cones = 0;
    for (const SplineShape& s : shapes) {
        if (s.isSurface()) {
            const auto points = surfaceGrid(s.surface());
            // The cone's side: radius 20 at z = 0 to 5 at z = 40; the caps are planes z = 0, 40.
            const double side = maxOf(points, [](const Point3& p) { return std::hypot(p.x, p.y) - (20 - 15 * p.z / 40); });
            const double cap = std::min(maxOf(points, [](const Point3& p) { return p.z; }), maxOf(points, [](const Point3& p) { return p.z - 40; }));
            CHECK(std::min(side, cap) < 1e-9);
            cones += side < 1e-9;
            continue;
        }
        const NurbsCurve& c = s.curve();
        const auto points = splines::occtCurvePoints(c, samples(c.uMin(), c.uMax(), 100));
        if (std::abs(points.front().z - 100) < 1e-9) {
            ++circles;
            CHECK(c.rational());
            CHECK(distance(points.front(), points.back()) < 1e-9);  // closed
            CHECK(maxOf(points, [&](const Point3& p) { return std::hypot(p.x, p.y) - r; }) < 1e-9);
        } else {
            ++ellipses;
            CHECK(maxOf(points, [&](const Point3& p) { return std::hypot(p.x / a, p.y / b) - 1; }) < 1e-9);
            CHECK(points.front().x == Approx(a * std::cos(0.3)).margin(1e-9));  // the arc's own range
            CHECK(points.back().y == Approx(b * std::sin(2.5)).margin(1e-9));
        }
    }
    CHECK(cones == 1);
    CHECK(circles == 1);
    CHECK(ellipses == 1);
}

TEST_CASE("readStep/readIges: files in metres and inches read in millimetres", "[splines][step][iges]") {
    struct Case {
        const Format* format;
        const char* unit;
        const char* marker;  ///< how the file states its unit
    };
    const Case c = GENERATE(Case{&kStep, "M", "SI_UNIT($,.METRE.)"}, Case{&kStep, "INCH", "'INCH'"}, Case{&kIges, "M", "1HM,"},
                            Case{&kIges, "IN", "4HINCH,"});
    CAPTURE(c.format->name, c.unit);
    TempDir dir;
    const auto path = dir / (std::string("units") + c.format->extension);
    const double radius = 25;  // mm
    const auto sphere = BRepPrimAPI_MakeSphere(gp_Pnt(100, 0, 0), radius).Shape();
    if (c.format == &kStep) writeOcctStep(sphere, path, c.unit);
    else writeOcctIges(sphere, path, c.unit);
    CHECK_THAT(fileText(path), Catch::Contains(c.marker));

    const auto shapes = readBack(*c.format, path);
    REQUIRE(shapes.size() == 1);
    const auto points = surfaceGrid(shapes.front().surface());
    // OCCT's own IGES writer prints 10 significant digits: 25 mm is 0.984251969 in, 1.3e-8 mm off.
    const double tolerance = c.format == &kIges ? 1e-7 : 1e-9;
    CHECK(maxOf(points, [&](const Point3& p) { return geom::distance(p, {100, 0, 0}) - radius; }) < tolerance);
}
