// The wide triangle BVH's queries (see MeshBvh.h): the 4-wide walk in the x86-64 baseline (SSE2)
// or NEON, and the dispatch to the 8-wide AVX2 one (MeshBvhTraversalAvx2.cpp) where the BVH was
// built 8-wide. Compiled without floating-point contraction (MeshBvhWalk.h).
#include "MeshBvhWalk.h"

namespace isolab::raytracer {

bool MeshBvh::wide8Available() {
#if ISOLAB_RT_AVX2
    static const bool available = detail::cpuRunsAvx2();
    return available;
#else
    return false;
#endif
}

// m_width is 8 only where wide8Available(), so the AVX2 code is reached only on CPUs that run it.
bool MeshBvh::closest(const Ray& ray, double tMin, Hit& hit) const {
#if ISOLAB_RT_AVX2
    if (m_width == 8) return !m_nodes8.empty() && detail::closestWide8(m_nodes8.data(), m_packets.data(), ray, tMin, hit);
#endif
    return !m_nodes4.empty() && closestHit<4>(m_nodes4.data(), m_packets.data(), ray, tMin, hit);
}

bool MeshBvh::any(const Ray& ray, double tMin) const {
#if ISOLAB_RT_AVX2
    if (m_width == 8) return !m_nodes8.empty() && detail::anyWide8(m_nodes8.data(), m_packets.data(), ray, tMin);
#endif
    return !m_nodes4.empty() && anyHit<4>(m_nodes4.data(), m_packets.data(), ray, tMin);
}

void MeshBvh::all(const Ray& ray, double tMin, std::vector<Hit>& out) const {
#if ISOLAB_RT_AVX2
    if (m_width == 8) {
        if (!m_nodes8.empty()) detail::allWide8(m_nodes8.data(), m_packets.data(), ray, tMin, out);
        return;
    }
#endif
    if (!m_nodes4.empty()) allHits<4>(m_nodes4.data(), m_packets.data(), ray, tMin, out);
}

}  // namespace isolab::raytracer
