// Marching squares (course notes 8.3.3, exercise 3): the 2-D marching cubes.
//
// Each square's corners are visited clockwise on screen (y down): c0 = (x, y), c1 = (x+1, y),
// c2 = (x+1, y+1), c3 = (x, y+1); edge e_i joins c_i and c_(i+1). An edge whose corners differ is
// "entering" when c_i is outside and c_(i+1) inside, "leaving" otherwise. Walking from an entering
// to a leaving edge keeps the inside on the left, so every segment is oriented as the header
// promises, and a crossing shared by two squares is entering in one and leaving in the other: the
// segments chain into polylines without searching. Saddles (inside corners on one diagonal) pair
// the four crossings either around the outside corners (inside joined) or around the inside ones.
//
// Crossings are interpolated along each grid edge from its lower-index corner and kept 1e-3 pixel
// off the corners with the 3-D engines' own formula (iso/GridVertex.h), and AsymptoticDecider
// saddles use MC33's face rule itself (iso/Mc33Topology.h), so contours of a slice through voxel
// centres land on the same points and pair them as the mesh does.
#include "isolab/volume/MarchingSquares.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "iso/GridVertex.h"
#include "iso/Mc33Topology.h"

namespace isolab::volume {
namespace {

class Contourer {
public:
    Contourer(const float* values, int width, int height, double level, SaddleRule rule)
        : m_values(values), m_w(width), m_h(height), m_level(level), m_rule(rule),
          m_horizontalCount(static_cast<int64_t>(std::max(width - 1, 0)) * height) {}

    Contours run() {
        Contours out;
        if (m_w < 2 || m_h < 2 || !m_values) return out;
        const int64_t edgeCount = m_horizontalCount + static_cast<int64_t>(m_w) * (m_h - 1);
        m_next.assign(static_cast<std::size_t>(edgeCount), -1);
        m_incoming.assign(static_cast<std::size_t>(edgeCount), 0);
        for (int y = 0; y + 1 < m_h; ++y)
            for (int x = 0; x + 1 < m_w; ++x) square(x, y);

        // Open polylines start where a crossing has no predecessor (they end at the image border);
        // what remains are closed loops.
        for (int64_t e = 0; e < edgeCount; ++e)
            if (m_next[static_cast<std::size_t>(e)] >= 0 && !m_incoming[static_cast<std::size_t>(e)]) out.polylines.push_back(trace(e, false));
        for (int64_t e = 0; e < edgeCount; ++e)
            if (m_next[static_cast<std::size_t>(e)] >= 0) out.polylines.push_back(trace(e, true));
        return out;
    }

private:
    double at(int x, int y) const { return static_cast<double>(m_values[static_cast<std::size_t>(y) * static_cast<std::size_t>(m_w) + static_cast<std::size_t>(x)]); }
    bool inside(double v) const { return v >= m_level; }  // NaN is outside

    int64_t horizontalEdge(int x, int y) const { return static_cast<int64_t>(y) * (m_w - 1) + x; }
    int64_t verticalEdge(int x, int y) const { return m_horizontalCount + static_cast<int64_t>(y) * m_w + x; }

    /// The crossing of grid edge e (pixel coordinates).
    std::array<double, 2> crossing(int64_t e) const {
        int x0, y0, x1, y1;
        if (e < m_horizontalCount) {
            y0 = y1 = static_cast<int>(e / (m_w - 1));
            x0 = static_cast<int>(e % (m_w - 1));
            x1 = x0 + 1;
        } else {
            const int64_t v = e - m_horizontalCount;
            y0 = static_cast<int>(v / m_w);
            x0 = x1 = static_cast<int>(v % m_w);
            y1 = y0 + 1;
        }
        const double t = detail::edgeParameter(m_level, at(x0, y0), at(x1, y1));
        return {x0 + (x1 - x0) * t, y0 + (y1 - y0) * t};
    }

    void segment(int64_t from, int64_t to) {
        m_next[static_cast<std::size_t>(from)] = to;
        m_incoming[static_cast<std::size_t>(to)] = 1;
    }

    void square(int x, int y) {
        const std::array<double, 4> v{at(x, y), at(x + 1, y), at(x + 1, y + 1), at(x, y + 1)};
        const std::array<bool, 4> in{inside(v[0]), inside(v[1]), inside(v[2]), inside(v[3])};
        const int count = in[0] + in[1] + in[2] + in[3];
        if (count == 0 || count == 4) return;
        const std::array<int64_t, 4> edge{horizontalEdge(x, y), verticalEdge(x + 1, y), horizontalEdge(x, y + 1), verticalEdge(x, y)};
        auto prev = [](int i) { return (i + 3) % 4; };

        const bool saddle = count == 2 && in[0] == in[2];
        if (!saddle) {
            int entering = -1, leaving = -1;
            for (int i = 0; i < 4; ++i) {
                if (!in[static_cast<std::size_t>(i)] && in[static_cast<std::size_t>((i + 1) % 4)]) entering = i;
                if (in[static_cast<std::size_t>(i)] && !in[static_cast<std::size_t>((i + 1) % 4)]) leaving = i;
            }
            segment(edge[static_cast<std::size_t>(entering)], edge[static_cast<std::size_t>(leaving)]);
            return;
        }
        bool joinInside = true;
        if (m_rule == SaddleRule::AsymptoticDecider) {
            // MC33's face rule on level-relative values: the inside corners are connected when the
            // bilinear interpolant's saddle is inside (ties join; an outside NaN corner separates).
            std::array<double, 4> f{};
            for (std::size_t i = 0; i < 4; ++i) f[i] = detail::mc33RelativeValue(v[i], m_level);
            joinInside = in[0] ? detail::mc33FaceJoined(f[0], f[2], f[1], f[3]) : detail::mc33FaceJoined(f[1], f[3], f[0], f[2]);
        }
        for (int i = 0; i < 4; ++i) {
            const auto si = static_cast<std::size_t>(i), sp = static_cast<std::size_t>(prev(i));
            if (joinInside && !in[si]) segment(edge[si], edge[sp]);  // around outside corner i
            if (!joinInside && in[si]) segment(edge[sp], edge[si]);  // around inside corner i
        }
    }

    std::vector<std::array<double, 2>> trace(int64_t start, bool closed) {
        std::vector<std::array<double, 2>> line;
        int64_t e = start;
        while (true) {
            line.push_back(crossing(e));
            const int64_t n = m_next[static_cast<std::size_t>(e)];
            m_next[static_cast<std::size_t>(e)] = -1;
            if (n < 0) break;
            if (n == start && closed) {
                line.push_back(line.front());
                break;
            }
            e = n;
        }
        return line;
    }

    const float* m_values;
    int m_w, m_h;
    double m_level;
    SaddleRule m_rule;
    int64_t m_horizontalCount;
    std::vector<int64_t> m_next;   // the crossing each crossing's segment leads to, or -1
    std::vector<char> m_incoming;  // a segment leads to this crossing
};

}  // namespace

Contours marchingSquares(const float* values, int width, int height, double level, SaddleRule rule) {
    return Contourer(values, width, height, level, rule).run();
}

Contours marchingSquares(const SliceImage& image, double level, SaddleRule rule) {
    if (image.values.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(std::max(image.height, 0))) return {};
    return marchingSquares(image.values.data(), image.width, image.height, level, rule);
}

}  // namespace isolab::volume
