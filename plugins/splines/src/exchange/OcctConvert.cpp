#include "OcctConvert.h"

#include <cmath>
#include <limits>

#include <GeomConvert.hxx>
#include <Geom_BezierCurve.hxx>
#include <Geom_BezierSurface.hxx>
#include <Geom_OffsetCurve.hxx>
#include <Geom_OffsetSurface.hxx>
#include <Geom_RectangularTrimmedSurface.hxx>
#include <Geom_TrimmedCurve.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_PrinterOStream.hxx>
#include <Precision.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColStd_Array2OfReal.hxx>
#include <TColgp_Array1OfPnt.hxx>
#include <TColgp_Array2OfPnt.hxx>

namespace isolab::splines::detail {

namespace {

/// Distinct knots and their multiplicities of a full knot vector. Knots within OCCT's own
/// distinctness tolerance (Epsilon of the value, a few ulps) are one knot: OCCT refuses closer ones.
struct GroupedKnots {
    TColStd_Array1OfReal knots;
    TColStd_Array1OfInteger mults;
};

GroupedKnots groupKnots(const std::vector<double>& full) {
    std::vector<double> values;
    std::vector<int> counts;
    for (double k : full) {
        if (!values.empty() && k - values.back() <= Epsilon(std::abs(values.back())))
            ++counts.back();
        else {
            values.push_back(k);
            counts.push_back(1);
        }
    }
    GroupedKnots g{TColStd_Array1OfReal(1, static_cast<int>(values.size())), TColStd_Array1OfInteger(1, static_cast<int>(values.size()))};
    for (std::size_t i = 0; i < values.size(); ++i) {
        g.knots.SetValue(static_cast<int>(i) + 1, values[i]);
        g.mults.SetValue(static_cast<int>(i) + 1, counts[i]);
    }
    return g;
}

std::vector<double> toVector(const TColStd_Array1OfReal& array) {
    std::vector<double> v;
    v.reserve(static_cast<std::size_t>(array.Length()));
    for (int i = array.Lower(); i <= array.Upper(); ++i) v.push_back(array.Value(i));
    return v;
}

gp_Pnt toGp(const geom::Point3& p) { return {p.x, p.y, p.z}; }
geom::Point3 fromGp(const gp_Pnt& p) { return {p.X(), p.Y(), p.Z()}; }

bool bounded(double a, double b) { return !Precision::IsInfinite(a) && !Precision::IsInfinite(b) && a < b; }

/// Unperiodising (SetNotPeriodic) leaves one knot outside the domain at each end, which has no
/// influence on the spline there when the domain's end knot occurs degree times: clamps it (the
/// first knot's only basis function is the same on the domain either way, Piegl & Tiller 2.5), so
/// a closed curve from a file reads as the clamped NURBS it was written as.
void clampPhantomKnots(std::vector<double>& knots, int degree) {
    const std::size_t p = static_cast<std::size_t>(degree), m = knots.size() - 1;
    if (knots.size() < 2 * p + 2) return;
    if (knots[1] == knots[p]) knots[0] = knots[1];
    if (knots[m - 1] == knots[m - p]) knots[m] = knots[m - 1];
}

/// A range [a, b] of a periodic parameter that spans a whole period (within rounding) as exactly
/// one period, starting at a multiple of it when @p a is that close to one.
void wholePeriod(double& a, double& b, double period) {
    if (b - a < period - Precision::PConfusion()) return;
    const double k = std::round(a / period) * period;
    if (std::abs(a - k) <= Precision::PConfusion()) a = k;
    b = a + period;
}

bool sameRange(double a, double b, double first, double last) {
    return std::abs(a - first) <= Precision::PConfusion() && std::abs(b - last) <= Precision::PConfusion();
}

}  // namespace

Handle(Geom_BSplineCurve) toOcct(const geom::NurbsCurve& curve) {
    const int n = static_cast<int>(curve.points.size());
    TColgp_Array1OfPnt poles(1, n);
    TColStd_Array1OfReal weights(1, n);
    for (int i = 0; i < n; ++i) {
        poles.SetValue(i + 1, toGp(curve.points[i]));
        weights.SetValue(i + 1, curve.weights[i]);
    }
    const GroupedKnots g = groupKnots(curve.knots);
    if (!curve.rational()) return new Geom_BSplineCurve(poles, g.knots, g.mults, curve.degree);
    return new Geom_BSplineCurve(poles, weights, g.knots, g.mults, curve.degree);
}

Handle(Geom_BSplineSurface) toOcct(const geom::NurbsSurface& surface) {
    TColgp_Array2OfPnt poles(1, surface.countU, 1, surface.countV);
    TColStd_Array2OfReal weights(1, surface.countU, 1, surface.countV);
    for (int i = 0; i < surface.countU; ++i)
        for (int j = 0; j < surface.countV; ++j) {
            poles.SetValue(i + 1, j + 1, toGp(surface.point(i, j)));
            weights.SetValue(i + 1, j + 1, surface.weight(i, j));
        }
    const GroupedKnots gu = groupKnots(surface.knotsU);
    const GroupedKnots gv = groupKnots(surface.knotsV);
    if (!surface.rational())
        return new Geom_BSplineSurface(poles, gu.knots, gv.knots, gu.mults, gv.mults, surface.degreeU, surface.degreeV);
    return new Geom_BSplineSurface(poles, weights, gu.knots, gv.knots, gu.mults, gv.mults, surface.degreeU, surface.degreeV);
}

geom::NurbsCurve fromOcct(const Handle(Geom_BSplineCurve)& source) {
    Handle(Geom_BSplineCurve) c = source;
    const bool periodic = c->IsPeriodic();
    if (periodic) {
        c = Handle(Geom_BSplineCurve)::DownCast(source->Copy());
        c->SetNotPeriodic();
    }
    geom::NurbsCurve out;
    out.degree = c->Degree();
    out.knots = toVector(c->KnotSequence());
    if (periodic) clampPhantomKnots(out.knots, out.degree);
    for (int i = 1; i <= c->NbPoles(); ++i) {
        out.points.push_back(fromGp(c->Pole(i)));
        out.weights.push_back(c->Weight(i));
    }
    return out;
}

geom::NurbsSurface fromOcct(const Handle(Geom_BSplineSurface)& source) {
    Handle(Geom_BSplineSurface) s = source;
    const bool periodicU = s->IsUPeriodic(), periodicV = s->IsVPeriodic();
    if (periodicU || periodicV) {
        s = Handle(Geom_BSplineSurface)::DownCast(source->Copy());
        if (periodicU) s->SetUNotPeriodic();
        if (periodicV) s->SetVNotPeriodic();
    }
    geom::NurbsSurface out;
    out.degreeU = s->UDegree();
    out.degreeV = s->VDegree();
    out.countU = s->NbUPoles();
    out.countV = s->NbVPoles();
    out.knotsU = toVector(s->UKnotSequence());
    out.knotsV = toVector(s->VKnotSequence());
    if (periodicU) clampPhantomKnots(out.knotsU, out.degreeU);
    if (periodicV) clampPhantomKnots(out.knotsV, out.degreeV);
    out.points.reserve(static_cast<std::size_t>(out.countU) * out.countV);
    out.weights.reserve(out.points.capacity());
    for (int i = 1; i <= out.countU; ++i)
        for (int j = 1; j <= out.countV; ++j) {
            out.points.push_back(fromGp(s->Pole(i, j)));
            out.weights.push_back(s->Weight(i, j));
        }
    return out;
}

Handle(Geom_BSplineCurve) curveToBSpline(const Handle(Geom_Curve)& curve, double first, double last, std::string& why) {
    if (curve.IsNull()) {
        why = "edge without a 3-D curve";
        return {};
    }
    if (!bounded(first, last)) {
        why = std::string("unbounded ") + curve->DynamicType()->Name();
        return {};
    }
    if (auto trimmed = Handle(Geom_TrimmedCurve)::DownCast(curve)) return curveToBSpline(trimmed->BasisCurve(), first, last, why);
    if (curve->IsKind(STANDARD_TYPE(Geom_OffsetCurve))) {
        why = "offset curve (no exact NURBS form)";
        return {};
    }
    Handle(Geom_BSplineCurve) spline;
    if (auto b = Handle(Geom_BSplineCurve)::DownCast(curve))
        spline = b;
    else if (auto bezier = Handle(Geom_BezierCurve)::DownCast(curve))
        spline = GeomConvert::CurveToBSplineCurve(bezier);
    else  // conics and lines: exact rational forms over the edge's range (Convert_TgtThetaOver2)
        return GeomConvert::CurveToBSplineCurve(new Geom_TrimmedCurve(curve, first, last));

    if (sameRange(spline->FirstParameter(), spline->LastParameter(), first, last)) return spline;
    Handle(Geom_BSplineCurve) copy = Handle(Geom_BSplineCurve)::DownCast(spline->Copy());
    copy->Segment(first, last);
    return copy;
}

Handle(Geom_BSplineSurface) surfaceToBSpline(const Handle(Geom_Surface)& surface, double u1, double u2, double v1, double v2,
                                             std::string& why) {
    if (surface.IsNull()) {
        why = "face without a surface";
        return {};
    }
    if (auto trimmed = Handle(Geom_RectangularTrimmedSurface)::DownCast(surface)) {
        const Handle(Geom_Surface)& basis = trimmed->BasisSurface();
        if (basis->IsKind(STANDARD_TYPE(Geom_BSplineSurface)) || basis->IsKind(STANDARD_TYPE(Geom_BezierSurface)))
            return surfaceToBSpline(basis, u1, u2, v1, v2, why);
    }
    if (surface->IsKind(STANDARD_TYPE(Geom_OffsetSurface))) {
        why = "offset surface (no exact NURBS form)";
        return {};
    }
    if (auto b = Handle(Geom_BSplineSurface)::DownCast(surface)) return b;
    if (auto bezier = Handle(Geom_BezierSurface)::DownCast(surface)) return GeomConvert::SurfaceToBSplineSurface(bezier);
    if (!bounded(u1, u2) || !bounded(v1, v2)) {
        why = std::string("unbounded ") + surface->DynamicType()->Name();
        return {};
    }
    // A face's parameter bounds come from its trimming curves and may exceed a period by a
    // rounding error, which OCCT's converters refuse (Convert_TorusToBSplineSurface: domain error;
    // a cone on [-4e-13, 2 pi]: NCollection_Array2::Allocate): a whole period, from a multiple of it
    // where the bound is that close to one.
    if (surface->IsUPeriodic()) wholePeriod(u1, u2, surface->UPeriod());
    if (surface->IsVPeriodic()) wholePeriod(v1, v2, surface->VPeriod());
    // Planes, quadrics, tori, swept surfaces: exact rational forms over the face's bounds.
    return GeomConvert::SurfaceToBSplineSurface(new Geom_RectangularTrimmedSurface(surface, u1, u2, v1, v2));
}

std::string failureText(const Standard_Failure& failure) {
    std::string text = failure.DynamicType()->Name();
    const char* message = failure.GetMessageString();
    if (message && *message) text += std::string(": ") + message;
    return text;
}

std::mutex& exchangeMutex() {
    static std::mutex mutex;
    return mutex;
}

void silenceOcctMessages() {
    static std::once_flag once;
    std::call_once(once, [] { Message::DefaultMessenger()->RemovePrinters(STANDARD_TYPE(Message_PrinterOStream)); });
}

}  // namespace isolab::splines::detail
