// The built-in step "session VOLUME DATAPATH OUT RADIUS_MM": the session the app would save after
// opening VOLUME (a sphere phantom of RADIUS_MM about the grid centre), written by the app's own
// session writer (app/isolab/core/Session.cpp). What the app derives from the data comes from the app's
// code: window/level and the iso level from displayDefaults; the rest is what a user sets: the
// crosshair on the centre, a 1×3 layout, an oblique view, the 3-D camera, one surface and two
// measurements (the diameter along x and a right angle). DATAPATH is stored as given (relative to
// tests/data for the golden file). Without the app (ISOLAB_BUILD_APP=OFF) the step fails.
#include <filesystem>
#include <string>
#include <vector>

#include "Golden.h"

#ifdef ISOLAB_GOLDEN_SESSION
#include <QString>

#include "core/DisplayDefaults.h"
#include "core/Session.h"
#include "isolab/volume/VolumeIO.h"
#endif

namespace isolab::golden {

#ifdef ISOLAB_GOLDEN_SESSION
bool canWriteSessions() { return true; }

Status writeSessionStep(const std::vector<std::string>& args) {
    if (args.size() != 4) return Status::failure("session needs VOLUME DATAPATH OUT RADIUS_MM");
    auto loaded = volume::readVolume(args[0]);
    if (!loaded) return Status::failureFrom(loaded);
    const volume::Volume& v = loaded->volume;
    const double radius = std::stod(args[3]);
    const auto defaults = app::displayDefaults(v);
    const auto& d = v.geometry;
    const auto& dims = v.dims();
    const geom::Vec3d centre = d.patientFromVoxel(0.5 * double(dims[0] - 1), 0.5 * double(dims[1] - 1), 0.5 * double(dims[2] - 1));

    app::SessionState s;
    s.dataPath = args[1];
    s.windowLevel = {defaults.window, defaults.level};
    s.crosshairMm = centre;
    s.layout = app::ViewLayout::OneByThree;
    s.focusView = 3;
    s.oblique = true;
    s.obliqueAnglesDegrees = {15, -10};
    s.camera.valid = true;
    s.camera.position = centre + geom::Vec3d{0, -8 * radius, 2 * radius};
    s.camera.focalPoint = centre;
    s.camera.viewUp = {0, 0, 1};
    s.camera.viewAngleDegrees = 30;
    s.camera.parallelScale = 1.5 * radius;
    app::SurfaceLayer surface;
    surface.name = "Sphere";
    surface.level = defaults.isoLevel;
    surface.colour = {0.9, 0.3, 0.2};
    surface.opacity = 0.8;
    surface.post.smoothIterations = 2;
    s.surfaces.push_back(surface);
    app::Measurement diameter;
    diameter.kind = app::Measurement::Kind::Distance;
    diameter.pointsMm = {centre - geom::Vec3d{radius, 0, 0}, centre + geom::Vec3d{radius, 0, 0}};
    app::Measurement angle;
    angle.kind = app::Measurement::Kind::Angle;
    angle.pointsMm = {centre + geom::Vec3d{radius, 0, 0}, centre, centre + geom::Vec3d{0, radius, 0}};
    s.measurements = {diameter, angle};
    return app::writeSessionV1File(s, QString::fromStdString(args[2]));
}
#else
bool canWriteSessions() { return false; }

Status writeSessionStep(const std::vector<std::string>&) {
    return Status::failure("session files need the app's session writer (configure with ISOLAB_BUILD_APP=ON)");
}
#endif

}  // namespace isolab::golden
