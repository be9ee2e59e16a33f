// Cloth: the frame cache (positions per frame, so scrubbing is a lookup) and the bake that fills it.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "Cloth.h"

namespace isolab::animation {

namespace {

std::string mebibytes(std::uint64_t bytes) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.1f MiB", static_cast<double>(bytes) / (1024.0 * 1024.0));
    return buffer;
}

}  // namespace

ClothCache::ClothCache(double framesPerSecond, std::size_t particleCount, std::vector<std::array<std::uint32_t, 3>> triangles)
    : m_fps(framesPerSecond), m_particleCount(particleCount), m_triangles(std::move(triangles)) {}

std::span<const std::array<float, 3>> ClothCache::frame(std::size_t k) const {
    ISOLAB_CHECK(k < frameCount());
    return {m_positions.data() + k * m_particleCount, m_particleCount};
}

std::size_t ClothCache::frameIndexAt(double seconds) const {
    const std::size_t frames = frameCount();
    if (frames == 0 || !(seconds > 0)) return 0;  // NaN and negative times give the first frame
    const double k = std::round(seconds * m_fps);
    return k >= static_cast<double>(frames - 1) ? frames - 1 : static_cast<std::size_t>(k);
}

geom::TriangleMesh ClothCache::mesh(std::size_t k, double meshUnitsPerMetre) const {
    geom::TriangleMesh mesh;
    const auto positions = frame(k);
    mesh.positions.reserve(positions.size());
    const auto scale = static_cast<float>(meshUnitsPerMetre);
    for (const auto& p : positions) mesh.positions.push_back({p[0] * scale, p[1] * scale, p[2] * scale});
    mesh.triangles = m_triangles;
    return mesh;
}

std::uint64_t ClothCache::bytesFor(std::uint64_t frames, std::uint64_t particles) {
    constexpr std::uint64_t perParticle = sizeof(std::array<float, 3>);
    constexpr std::uint64_t most = std::numeric_limits<std::uint64_t>::max();
    if (particles != 0 && frames > most / perParticle / particles) return most;
    return frames * particles * perParticle;
}

void ClothCache::appendFrame(std::span<const geom::Point3> positions) {
    ISOLAB_CHECK(positions.size() == m_particleCount);
    for (const geom::Point3& p : positions)
        m_positions.push_back({static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)});
}

Result<ClothBake> bakeCloth(ParticleSystem system, ClothColliders colliders, ClothSolverOptions solver, const BakeOptions& options) {
    using R = Result<ClothBake>;
    if (options.frameCount < 1) return R::failure("a bake needs at least 1 frame, not " + std::to_string(options.frameCount));
    if (!std::isfinite(options.framesPerSecond) || options.framesPerSecond <= 0)
        return R::failure("the frame rate must be finite and > 0 frames/s");
    if (options.substepsPerFrame < 1) return R::failure("substepsPerFrame must be >= 1");
    const std::uint64_t bytes = ClothCache::bytesFor(static_cast<std::uint64_t>(options.frameCount), system.size());
    if (bytes > options.memoryBudgetBytes)
        return R::failure(std::to_string(options.frameCount) + " frames of " + std::to_string(system.size()) + " particles need " +
                          mebibytes(bytes) + ", over the budget of " + mebibytes(options.memoryBudgetBytes));
    solver.timeStep = 1.0 / (options.framesPerSecond * options.substepsPerFrame);
    auto simulation = ClothSimulation::create(std::move(system), std::move(colliders), solver);
    if (!simulation) return R::failureFrom(simulation);

    ClothBake bake;
    bake.cache = ClothCache(options.framesPerSecond, simulation->state().size(), simulation->state().triangles);
    bake.cache.reserveFrames(static_cast<std::size_t>(options.frameCount));
    bake.cache.appendFrame(simulation->state().positions);
    const auto stop = [&](BakeOutcome outcome, std::string message) {
        bake.outcome = outcome;
        bake.message = std::move(message);
        R result(std::move(bake));
        result.addWarning(result->message);
        return result;
    };
    for (int frame = 1; frame < options.frameCount; ++frame) {
        if (auto st = simulation->advance(options.substepsPerFrame); !st)
            return stop(BakeOutcome::Diverged, "frame " + std::to_string(frame) + ": " + st.errorText() + "; " +
                                                   std::to_string(frame) + " of " + std::to_string(options.frameCount) +
                                                   " frames kept");
        bake.cache.appendFrame(simulation->state().positions);
        const double fraction = static_cast<double>(frame) / (options.frameCount - 1);
        if (options.progress && !options.progress(fraction) && frame + 1 < options.frameCount)
            return stop(BakeOutcome::Cancelled, "cancelled after " + std::to_string(frame + 1) + " of " +
                                                    std::to_string(options.frameCount) + " frames");
    }
    return bake;
}

}  // namespace isolab::animation
