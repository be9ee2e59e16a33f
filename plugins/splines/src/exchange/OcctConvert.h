#pragma once
// Private to isolab::splines_exchange (never installed, never included by a public header): the
// conversions between libgeom's one spline form (geom/Nurbs.h) and OCCT's Geom_BSpline*, and the
// exact conversion of OCCT's other curves and surfaces to B-splines.
#include <mutex>
#include <string>

#include <Geom_BSplineCurve.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Geom_Curve.hxx>
#include <Geom_Surface.hxx>
#include <Standard_Failure.hxx>

#include "isolab/geom/Nurbs.h"

namespace isolab::splines::detail {

/// The OCCT curve of a valid @p curve (checkNurbsCurve passed): full knots grouped into distinct
/// knots and multiplicities, non-periodic. Throws Standard_Failure where OCCT's own rules are
/// stricter than Nurbs.h's (an interior knot of multiplicity degree + 1).
Handle(Geom_BSplineCurve) toOcct(const geom::NurbsCurve& curve);
Handle(Geom_BSplineSurface) toOcct(const geom::NurbsSurface& surface);

/// The Nurbs.h form of an OCCT B-spline: a periodic one is unperiodised first (on a copy), the
/// knots expanded by their multiplicities, the weights 1 where OCCT holds none.
geom::NurbsCurve fromOcct(const Handle(Geom_BSplineCurve)& curve);
geom::NurbsSurface fromOcct(const Handle(Geom_BSplineSurface)& surface);

/// @p curve on [first, last] as a B-spline (periodic ones stay so: fromOcct unperiodises), exactly: B-splines segmented to the range
/// (untouched when it is the whole domain), Bezier curves and conics converted by GeomConvert,
/// trimmed curves through their basis. Null with @p why set for what has no exact B-spline form
/// (offset curves) or an unbounded range.
Handle(Geom_BSplineCurve) curveToBSpline(const Handle(Geom_Curve)& curve, double first, double last, std::string& why);

/// @p surface as a B-spline (periodic ones stay so: fromOcct unperiodises): B-spline and Bezier surfaces whole (a trimmed one's basis
/// surface), every other kind GeomConvert converts exactly over [u1, u2] x [v1, v2] (the face's
/// parameter bounds). Null with @p why set for offset surfaces and unbounded ranges.
Handle(Geom_BSplineSurface) surfaceToBSpline(const Handle(Geom_Surface)& surface, double u1, double u2, double v1, double v2,
                                             std::string& why);

/// "Standard_ConstructionError: <message>" for an OCCT exception.
std::string failureText(const Standard_Failure& failure);

/// OCCT's data exchange keeps its settings (units, modes) and its message printers in process-wide
/// state: every reader and writer call holds this lock.
std::mutex& exchangeMutex();

/// Once per process: OCCT's default messenger prints to stdout, which is isolab-cli's JSON channel;
/// its printers are removed (what fails is reported through the Result instead).
void silenceOcctMessages();

}  // namespace isolab::splines::detail
