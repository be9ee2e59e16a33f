#include "isolab/splines/OcctPeer.h"

#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepMesh_IncrementalMesh.hxx>
#include <BRep_Tool.hxx>
#include <Poly_Triangulation.hxx>
#include <Precision.hxx>
#include <TopLoc_Location.hxx>
#include <TopoDS_Face.hxx>

#include "OcctConvert.h"

namespace isolab::splines {

namespace {

geom::Point3 point(const gp_Pnt& p) { return {p.X(), p.Y(), p.Z()}; }
geom::Vector3 vector(const gp_Vec& v) { return {v.X(), v.Y(), v.Z()}; }

bool valid(const geom::NurbsCurve& c) { return geom::checkNurbsCurve(c).ok(); }
bool valid(const geom::NurbsSurface& s) { return geom::checkNurbsSurface(s).ok(); }

/// The OCCT spline of a valid one (the header's contract: a failed check aborts).
template <class Spline>
auto build(const Spline& spline) {
    ISOLAB_CHECK(valid(spline));
    try {
        return detail::toOcct(spline);
    } catch (const Standard_Failure&) {
        ISOLAB_CHECK(!"OCCT refuses the spline (an interior knot of multiplicity degree + 1)");
        throw;
    }
}

}  // namespace

std::vector<geom::Point3> occtCurvePoints(const geom::NurbsCurve& curve, const std::vector<double>& u) {
    const Handle(Geom_BSplineCurve) c = build(curve);
    std::vector<geom::Point3> out(u.size());
    gp_Pnt p;
    for (std::size_t k = 0; k < u.size(); ++k) {
        c->D0(u[k], p);
        out[k] = point(p);
    }
    return out;
}

void occtCurveD1(const geom::NurbsCurve& curve, const std::vector<double>& u, std::vector<geom::Point3>& p,
                 std::vector<geom::Vector3>& du) {
    const Handle(Geom_BSplineCurve) c = build(curve);
    p.resize(u.size());
    du.resize(u.size());
    gp_Pnt pk;
    gp_Vec dk;
    for (std::size_t k = 0; k < u.size(); ++k) {
        c->D1(u[k], pk, dk);
        p[k] = point(pk);
        du[k] = vector(dk);
    }
}

std::vector<geom::Point3> occtSurfacePoints(const geom::NurbsSurface& surface, const std::vector<double>& u,
                                            const std::vector<double>& v) {
    ISOLAB_CHECK(u.size() == v.size());
    const Handle(Geom_BSplineSurface) s = build(surface);
    std::vector<geom::Point3> out(u.size());
    gp_Pnt p;
    for (std::size_t k = 0; k < u.size(); ++k) {
        s->D0(u[k], v[k], p);
        out[k] = point(p);
    }
    return out;
}

void occtSurfaceD1(const geom::NurbsSurface& surface, const std::vector<double>& u, const std::vector<double>& v,
                   std::vector<geom::Point3>& p, std::vector<geom::Vector3>& du, std::vector<geom::Vector3>& dv) {
    ISOLAB_CHECK(u.size() == v.size());
    const Handle(Geom_BSplineSurface) s = build(surface);
    p.resize(u.size());
    du.resize(u.size());
    dv.resize(u.size());
    gp_Pnt pk;
    gp_Vec dUk, dVk;
    for (std::size_t k = 0; k < u.size(); ++k) {
        s->D1(u[k], v[k], pk, dUk, dVk);
        p[k] = point(pk);
        du[k] = vector(dUk);
        dv[k] = vector(dVk);
    }
}

std::size_t occtMeshTriangles(const geom::NurbsSurface& surface, double deflectionMm, double angularRadians) {
    const Handle(Geom_BSplineSurface) s = build(surface);
    try {
        BRepBuilderAPI_MakeFace face(s, Precision::Confusion());
        if (!face.IsDone()) return 0;
        BRepMesh_IncrementalMesh mesh(face.Face(), deflectionMm, false, angularRadians, false);
        TopLoc_Location location;
        const Handle(Poly_Triangulation) t = BRep_Tool::Triangulation(face.Face(), location);
        return t.IsNull() ? 0 : static_cast<std::size_t>(t->NbTriangles());
    } catch (const Standard_Failure&) {
        return 0;
    }
}

}  // namespace isolab::splines
