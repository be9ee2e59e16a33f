// The 8-wide triangle BVH's queries (MeshBvhWalk.h with W = 8) for AVX2 (CMake adds this file on
// x86-64 only): called only where the CPU reports AVX2 (MeshBvh::wide8Available). Only the code
// defined below the target pragma is AVX2 code; the library headers are included first, so inline
// functions they define (std::vector's growth, geom's vector algebra), which the linker may merge
// with other files' copies, stay baseline code.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <immintrin.h>
#include <limits>
#include <vector>

#include "MeshBvh.h"

namespace isolab::raytracer::detail {

// Above the target pragma: it runs on every CPU, so it must be baseline code.
bool cpuRunsAvx2() {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2");
}

}  // namespace isolab::raytracer::detail

#pragma GCC push_options
#pragma GCC target("avx2")
#define ISOLAB_RT_WALK_AVX2 1
#include "MeshBvhWalk.h"

namespace isolab::raytracer::detail {

bool closestWide8(const MeshBvh::Node<8>* nodes, const MeshBvh::Packet* packets, const Ray& ray, double tMin, MeshBvh::Hit& hit) {
    return closestHit<8>(nodes, packets, ray, tMin, hit);
}

bool anyWide8(const MeshBvh::Node<8>* nodes, const MeshBvh::Packet* packets, const Ray& ray, double tMin) {
    return anyHit<8>(nodes, packets, ray, tMin);
}

void allWide8(const MeshBvh::Node<8>* nodes, const MeshBvh::Packet* packets, const Ray& ray, double tMin, std::vector<MeshBvh::Hit>& out) {
    allHits<8>(nodes, packets, ray, tMin, out);
}

}  // namespace isolab::raytracer::detail

#pragma GCC pop_options
