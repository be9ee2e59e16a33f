// Analytic solids: signed distances and exact measures (volume, area, centroid).
#include "isolab/synth/Shapes.h"

#include <algorithm>
#include <cmath>
#include <functional>

namespace isolab::synth {

using geom::kPi;

namespace {

Vec3d localFromPatient(const Shape& s, const Vec3d& p) { return s.rotation.transposed() * (p - s.centreMm); }

/// Ellipsoid distance approximation k0(k0 − 1)/k1 (k0 = |q/r|, k1 = |q/r²|): zero exactly on the
/// surface, unit gradient there (Quilez, "ellipsoid SDF").
double ellipsoidDistance(const Vec3d& q, const Vec3d& r) {
    const Vec3d qr{q.x / r.x, q.y / r.y, q.z / r.z};
    const Vec3d qrr{qr.x / r.x, qr.y / r.y, qr.z / r.z};
    const double k0 = norm(qr);
    const double k1 = norm(qrr);
    if (k1 <= 0) return -std::min({r.x, r.y, r.z});
    return k0 * (k0 - 1.0) / k1;
}

double ellipseDistance(double x, double y, double a, double b) {
    const double ux = x / a, uy = y / b;
    const double vx = ux / a, vy = uy / b;
    const double k0 = std::sqrt(ux * ux + uy * uy);
    const double k1 = std::sqrt(vx * vx + vy * vy);
    if (k1 <= 0) return -std::min(a, b);
    return k0 * (k0 - 1.0) / k1;
}

// Adaptive Gauss–Kronrod 7/15 (QUADPACK nodes and weights).
constexpr double kXgk[8] = {0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
                            0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
                            0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
                            0.207784955007898467600689403773245, 0.0};
constexpr double kWgk[8] = {0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
                            0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
                            0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
                            0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
constexpr double kWg[4] = {0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
                           0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

template <class F>
double integrate(const F& f, double a, double b, double absTol, int depth = 0) {
    const double half = 0.5 * (b - a), mid = 0.5 * (a + b);
    double kronrod = kWgk[7] * f(mid);
    double gauss = kWg[3] * f(mid);
    for (int n = 0; n < 7; ++n) {
        const double dx = half * kXgk[n];
        const double sum = f(mid - dx) + f(mid + dx);
        kronrod += kWgk[n] * sum;
        if (n % 2 == 1) gauss += kWg[n / 2] * sum;
    }
    kronrod *= half;
    gauss *= half;
    if (std::abs(kronrod - gauss) <= absTol || depth >= 40) return kronrod;
    return integrate(f, a, mid, 0.5 * absTol, depth + 1) + integrate(f, mid, b, 0.5 * absTol, depth + 1);
}

void transformBox(const Shape& s, const Vec3d& localHalf, Vec3d& lo, Vec3d& hi) {
    for (int r = 0; r < 3; ++r) {
        double e = 0;
        for (int c = 0; c < 3; ++c) e += std::abs(s.rotation(r, c)) * localHalf[c];
        lo[r] = s.centreMm[r] - e;
        hi[r] = s.centreMm[r] + e;
    }
}

}  // namespace

const char* shapeKindName(ShapeKind kind) {
    switch (kind) {
    case ShapeKind::Sphere: return "sphere";
    case ShapeKind::Ellipsoid: return "ellipsoid";
    case ShapeKind::Torus: return "torus";
    case ShapeKind::CappedTorus: return "capped_torus";
    case ShapeKind::EllipticCylinder: return "elliptic_cylinder";
    }
    return "unknown";
}

Mat3d rotationAboutZ(double angleRad) {
    const double c = std::cos(angleRad), s = std::sin(angleRad);
    return Mat3d::fromColumns({c, s, 0}, {-s, c, 0}, {0, 0, 1});
}

Shape Shape::sphere(const Vec3d& centreMm, double radiusMm) {
    Shape s;
    s.kind = ShapeKind::Sphere;
    s.centreMm = centreMm;
    s.radiiMm = {radiusMm, radiusMm, radiusMm};
    return s;
}

Shape Shape::ellipsoid(const Vec3d& centreMm, const Vec3d& radiiMm, const Mat3d& rotation) {
    Shape s;
    s.kind = ShapeKind::Ellipsoid;
    s.centreMm = centreMm;
    s.radiiMm = radiiMm;
    s.rotation = rotation;
    return s;
}

Shape Shape::torus(const Vec3d& centreMm, double majorRadiusMm, double minorRadiusMm, const Mat3d& rotation) {
    Shape s;
    s.kind = ShapeKind::Torus;
    s.centreMm = centreMm;
    s.majorRadiusMm = majorRadiusMm;
    s.minorRadiusMm = minorRadiusMm;
    s.rotation = rotation;
    return s;
}

Shape Shape::cappedTorus(const Vec3d& centreMm, double majorRadiusMm, double minorRadiusMm, double capHalfAngleRad,
                         const Mat3d& rotation) {
    Shape s = torus(centreMm, majorRadiusMm, minorRadiusMm, rotation);
    s.kind = ShapeKind::CappedTorus;
    s.capHalfAngleRad = capHalfAngleRad;
    return s;
}

Shape Shape::ellipticCylinder(const Vec3d& centreMm, double semiAxisXMm, double semiAxisYMm, double halfLengthMm,
                              const Mat3d& rotation) {
    Shape s;
    s.kind = ShapeKind::EllipticCylinder;
    s.centreMm = centreMm;
    s.radiiMm = {semiAxisXMm, semiAxisYMm, halfLengthMm};
    s.rotation = rotation;
    return s;
}

double Shape::signedDistanceMm(const Vec3d& p) const {
    switch (kind) {
    case ShapeKind::Sphere: return norm(p - centreMm) - radiiMm.x;
    case ShapeKind::Ellipsoid: return ellipsoidDistance(localFromPatient(*this, p), radiiMm);
    case ShapeKind::Torus: {
        const Vec3d q = localFromPatient(*this, p);
        const double ring = std::sqrt(q.x * q.x + q.y * q.y) - majorRadiusMm;
        return std::sqrt(ring * ring + q.z * q.z) - minorRadiusMm;
    }
    case ShapeKind::CappedTorus: {
        // Distance to the arc {R(sin θ, cos θ, 0): |θ| ≤ α} minus the tube radius: inside the
        // wedge the nearest arc point is radial, outside it is the arc's end (Quilez).
        Vec3d q = localFromPatient(*this, p);
        q.x = std::abs(q.x);
        const double sa = std::sin(capHalfAngleRad), ca = std::cos(capHalfAngleRad);
        const double k = (ca * q.x > sa * q.y) ? q.x * sa + q.y * ca : std::sqrt(q.x * q.x + q.y * q.y);
        const double R = majorRadiusMm;
        return std::sqrt(std::max(0.0, dot(q, q) + R * R - 2.0 * R * k)) - minorRadiusMm;
    }
    case ShapeKind::EllipticCylinder: {
        const Vec3d q = localFromPatient(*this, p);
        const double dxy = ellipseDistance(q.x, q.y, radiiMm.x, radiiMm.y);
        const double dz = std::abs(q.z) - radiiMm.z;
        const double ox = std::max(dxy, 0.0), oz = std::max(dz, 0.0);
        return std::sqrt(ox * ox + oz * oz) + std::min(std::max(dxy, dz), 0.0);
    }
    }
    return 0;
}

double Shape::volumeMm3() const {
    switch (kind) {
    case ShapeKind::Sphere: return 4.0 / 3.0 * kPi * radiiMm.x * radiiMm.x * radiiMm.x;
    case ShapeKind::Ellipsoid: return 4.0 / 3.0 * kPi * radiiMm.x * radiiMm.y * radiiMm.z;
    case ShapeKind::Torus: return torusVolumeMm3(majorRadiusMm, minorRadiusMm);
    case ShapeKind::CappedTorus: {
        const double r = minorRadiusMm;
        return 2.0 * capHalfAngleRad * kPi * r * r * majorRadiusMm + 4.0 / 3.0 * kPi * r * r * r;
    }
    case ShapeKind::EllipticCylinder: return kPi * radiiMm.x * radiiMm.y * 2.0 * radiiMm.z;
    }
    return 0;
}

double Shape::areaMm2() const {
    switch (kind) {
    case ShapeKind::Sphere: return 4.0 * kPi * radiiMm.x * radiiMm.x;
    case ShapeKind::Ellipsoid: return ellipsoidAreaMm2(radiiMm.x, radiiMm.y, radiiMm.z);
    case ShapeKind::Torus: return torusAreaMm2(majorRadiusMm, minorRadiusMm);
    case ShapeKind::CappedTorus: {
        const double r = minorRadiusMm;
        return 2.0 * capHalfAngleRad * 2.0 * kPi * r * majorRadiusMm + 4.0 * kPi * r * r;
    }
    case ShapeKind::EllipticCylinder:
        return ellipsePerimeterMm(radiiMm.x, radiiMm.y) * 2.0 * radiiMm.z + 2.0 * kPi * radiiMm.x * radiiMm.y;
    }
    return 0;
}

Vec3d Shape::centroidMm() const {
    if (kind != ShapeKind::CappedTorus) return centreMm;
    // Sector of the solid torus: ȳ = (sin α / α)(R² + r²/4)/R (Pappus with ∫ρ² dA = πr²(R² + r²/4));
    // each half-ball cap has its centroid 3r/8 beyond the arc end along the outward tangent.
    const double R = majorRadiusMm, r = minorRadiusMm, a = capHalfAngleRad;
    const double vSector = 2.0 * a * kPi * r * r * R;
    const double vCaps = 4.0 / 3.0 * kPi * r * r * r;
    const double ySector = std::sin(a) / a * (R * R + r * r / 4.0) / R;
    const double yCaps = R * std::cos(a) - 3.0 * r / 8.0 * std::sin(a);
    const double y = (vSector * ySector + vCaps * yCaps) / (vSector + vCaps);
    return centreMm + rotation * Vec3d{0, y, 0};
}

void Shape::boundsMm(Vec3d& lo, Vec3d& hi) const {
    switch (kind) {
    case ShapeKind::Sphere:
        lo = centreMm - Vec3d{radiiMm.x, radiiMm.x, radiiMm.x};
        hi = centreMm + Vec3d{radiiMm.x, radiiMm.x, radiiMm.x};
        return;
    case ShapeKind::Ellipsoid:
        // Exact box of a rotated ellipsoid: half-extent along axis i is |row i of R·diag(r)|.
        for (int i = 0; i < 3; ++i) {
            double e2 = 0;
            for (int c = 0; c < 3; ++c) e2 += std::pow(rotation(i, c) * radiiMm[c], 2);
            lo[i] = centreMm[i] - std::sqrt(e2);
            hi[i] = centreMm[i] + std::sqrt(e2);
        }
        return;
    case ShapeKind::Torus:
    case ShapeKind::CappedTorus: {
        const double e = majorRadiusMm + minorRadiusMm;
        transformBox(*this, {e, e, minorRadiusMm}, lo, hi);
        return;
    }
    case ShapeKind::EllipticCylinder: transformBox(*this, radiiMm, lo, hi); return;
    }
}

double ellipsoidAreaMm2(double a, double b, double c) {
    // Area = ∫∫ sin θ · sqrt(b²c² sin²θ cos²φ + a²c² sin²θ sin²φ + a²b² cos²θ) dθ dφ; the integrand
    // is symmetric in θ about π/2 and in φ about 0 and π/2, so 8 × the first octant.
    const double bc2 = b * b * c * c, ac2 = a * a * c * c, ab2 = a * a * b * b;
    const double scale = std::max({a, b, c});
    const double tol = 1e-14 * scale * scale;
    auto inner = [&](double theta) {
        const double s = std::sin(theta), co = std::cos(theta);
        const double s2 = s * s, c2 = co * co;
        auto f = [&](double phi) {
            const double cp = std::cos(phi), sp = std::sin(phi);
            return std::sqrt(bc2 * s2 * cp * cp + ac2 * s2 * sp * sp + ab2 * c2);
        };
        return s * integrate(f, 0.0, kPi / 2, tol);
    };
    return 8.0 * integrate(inner, 0.0, kPi / 2, tol);
}

double ellipsoidAreaLegendreMm2(double a, double b, double c) {
    double r[3] = {a, b, c};
    std::sort(r, r + 3, std::greater<>());
    const double A = r[0], B = r[1], C = r[2];
    if (A - C <= 1e-15 * A) return 4.0 * kPi * A * A;
    const double phi = std::acos(C / A);
    const double sphi = std::sin(phi);
    const double k2 = (A * A * (B * B - C * C)) / (B * B * (A * A - C * C));
    const double k = std::sqrt(std::clamp(k2, 0.0, 1.0));
    const double E = std::ellint_2(k, phi), F = std::ellint_1(k, phi);
    return 2.0 * kPi * C * C + 2.0 * kPi * A * B / sphi * (E * sphi * sphi + F * (1.0 - sphi * sphi));
}

double ellipsePerimeterMm(double a, double b) {
    const double major = std::max(a, b), minor = std::min(a, b);
    if (major <= 0) return 0;
    const double e = std::sqrt(std::max(0.0, 1.0 - (minor * minor) / (major * major)));
    return 4.0 * major * std::comp_ellint_2(e);
}

double torusVolumeMm3(double R, double r) { return 2.0 * kPi * kPi * R * r * r; }
double torusAreaMm2(double R, double r) { return 4.0 * kPi * kPi * R * r; }

}  // namespace isolab::synth
