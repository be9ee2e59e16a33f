#include "isolab/geom/Curve.h"

#include <algorithm>
#include <cmath>

namespace isolab::geom {

std::vector<double> Curve::sampleParameters(int minimumSamples) const {
    const int n = minimumSamples > 0 ? std::max(2, minimumSamples) : kDefaultSamples;
    std::vector<double> t;
    const int count = closed() ? n : n - 1;
    for (int i = 0; i <= count; ++i) {
        if (closed() && i == count) break;
        t.push_back(tMin() + (tMax() - tMin()) * i / count);
    }
    return t;
}

std::size_t PolylineCurve::segmentCount() const {
    if (m_points.size() < 2) return 0;
    return m_closed ? m_points.size() : m_points.size() - 1;
}

double PolylineCurve::tMax() const { return static_cast<double>(segmentCount()); }

Point3 PolylineCurve::evaluate(double t) const {
    if (m_points.empty()) return {};
    const std::size_t segments = segmentCount();
    if (segments == 0) return m_points.front();
    t = std::clamp(t, 0.0, static_cast<double>(segments));
    const std::size_t i = std::min(static_cast<std::size_t>(t), segments - 1);
    const Point3& a = m_points[i];
    const Point3& b = m_points[(i + 1) % m_points.size()];
    return lerp(a, b, t - static_cast<double>(i));
}

Vector3 PolylineCurve::tangent(double t) const {
    const std::size_t segments = segmentCount();
    if (segments == 0) return {};
    t = std::clamp(t, 0.0, static_cast<double>(segments));
    const std::size_t i = std::min(static_cast<std::size_t>(t), segments - 1);
    return m_points[(i + 1) % m_points.size()] - m_points[i];
}

bool PolylineCurve::smoothAt(double t) const {
    const double r = std::round(t);
    if (std::abs(t - r) > 1e-12) return true;
    // Interior vertices are corners; the ends of an open polyline are not (one segment only).
    if (!m_closed && (r <= 0 || r >= tMax())) return true;
    return false;
}

std::vector<double> PolylineCurve::sampleParameters(int minimumSamples) const {
    const std::size_t segments = segmentCount();
    std::vector<double> t;
    if (segments == 0) return {0.0};
    const std::size_t needed = static_cast<std::size_t>(std::max(2, minimumSamples));
    // Only subdivide when there are fewer samples than asked for: an open polyline of k segments
    // split into p parts each has k·p + 1 samples, a closed one k·p.
    const std::size_t wanted = m_closed ? needed : needed - 1;
    const std::size_t parts = std::max<std::size_t>(1, (wanted + segments - 1) / segments);
    for (std::size_t i = 0; i < segments; ++i)
        for (std::size_t k = 0; k < parts; ++k)
            t.push_back(static_cast<double>(i) + static_cast<double>(k) / static_cast<double>(parts));
    if (!m_closed) t.push_back(static_cast<double>(segments));
    return t;
}

}  // namespace isolab::geom
