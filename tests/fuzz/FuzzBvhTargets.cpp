// The BVH fuzz target (fuzz_bvh): the animation plugin's motion capture reader (plugins/animation,
// isolab_animation_core), and what reads a motion after it: forward kinematics, playback at a
// time t, the writer (read back again) and a few IK steps. The first byte picks the read limits
// (so the depth and memory refusals are reached with small inputs too); the rest is the file.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string_view>
#include <vector>

#include "Bvh.h"
#include "FuzzTargets.h"
#include "Ik.h"

namespace isolab::fuzz {
namespace fs = std::filesystem;

namespace {

[[noreturn]] void violation(const std::string& detail) {
    std::fprintf(stderr, "fuzz contract violation: readBvh: %s\n", detail.c_str());
    std::abort();
}

bool finite(const geom::Vector3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

animation::BvhReadOptions optionsFor(uint8_t selector) {
    animation::BvhReadOptions options;
    if (selector & 1) options.maxDepth = 4;
    if (selector & 2) options.maxFrameBytes = 64u << 10;
    return options;
}

/// The invariants of a motion the reader accepted.
void checkMotion(const animation::Motion& m) {
    const auto& s = m.skeleton;
    if (s.empty()) violation("success without joints");
    if (!s.checkHierarchy()) violation("success with an invalid hierarchy: " + s.checkHierarchy().errorText());
    std::vector<std::size_t> childCount(s.size(), 0);
    for (const auto& j : s.joints())
        if (j.parent >= 0 && static_cast<std::size_t>(j.parent) < s.size()) ++childCount[static_cast<std::size_t>(j.parent)];
    for (std::size_t i = 0; i < s.size(); ++i) {
        const auto& j = s.joints()[i];
        // Depth-first file order: every parent comes before its children; exactly one root, first.
        if ((i == 0) != (j.parent < 0) || (i > 0 && static_cast<std::size_t>(j.parent) >= i)) violation("parent index out of file order");
        if (j.name.empty()) violation("a joint without a name");
        if (!finite(j.offset)) violation("non-finite offset");
        if (j.endSite ? !j.channels.empty() : (j.channels.size() != 3 && j.channels.size() != 6)) violation("channel count not 0, 3 or 6");
        if (j.endSite && childCount[i] != 0) violation("an end site with children");
    }
    if (!(m.frameTimeSeconds > 0) || !std::isfinite(m.frameTimeSeconds)) violation("frame time not positive");
    for (const auto& pose : m.frames) {
        if (pose.rotations.size() != s.size()) violation("a frame without one rotation per joint");
        if (!pose.offsets.empty() && pose.offsets.size() != s.size()) violation("a frame's offsets do not match the joints");
        if (!finite(pose.rootTranslation)) violation("non-finite root translation");
        for (const auto& q : pose.rotations)
            if (!q.isFinite() || std::abs(q.norm() - 1) > 1e-9) violation("a rotation that is not a finite unit quaternion");
        for (const auto& o : pose.offsets)
            if (!finite(o)) violation("non-finite offset in a frame");
    }
}

/// Whether every length in the motion is modest, so that sums in FK and IK cannot overflow.
bool modest(const animation::Motion& m) {
    const auto small = [](const geom::Vector3& v) { return std::abs(v.x) < 1e6 && std::abs(v.y) < 1e6 && std::abs(v.z) < 1e6; };
    for (const auto& j : m.skeleton.joints())
        if (!small(j.offset)) return false;
    for (const auto& p : m.frames) {
        if (!small(p.rootTranslation)) return false;
        for (const auto& o : p.offsets)
            if (!small(o)) return false;
    }
    return m.skeleton.size() <= 256;
}

/// Playback, FK, the writer and IK on a motion that passed checkMotion.
void exercise(const animation::Motion& m) {
    const auto& s = m.skeleton;
    for (double t : {0.0, 0.5 * m.durationSeconds() + 0.3 * m.frameTimeSeconds, 1e9, -1.0}) {
        const auto pose = animation::poseAt(m, t);
        if (pose.rotations.size() != s.size()) violation("poseAt gave a pose that does not fit the skeleton");
        const auto p = animation::jointWorldPositions(s, pose);
        if (modest(m))
            for (const auto& q : p)
                if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z)) violation("non-finite joint position of modest input");
    }
    const auto text = animation::writeBvhText(m);
    if (!text) violation("writer refused a motion the reader accepted: " + text.errorText());
    const auto back = animation::parseBvh(*text, {}, "written.bvh");
    if (!back) violation("reader refused the writer's text: " + back.errorText());
    if (back->skeleton.size() != s.size() || back->frames.size() != m.frames.size()) violation("written motion read back with other sizes");
    for (std::size_t i = 0; i < s.size(); ++i)
        if (back->skeleton.joints()[i].name != s.joints()[i].name) violation("written motion read back with other names");

    if (!modest(m) || s.size() < 2) return;
    // IK from the root to the last joint (a leaf in depth-first order), a few steps of each solver.
    const auto chain = s.chain(0, static_cast<int>(s.size() - 1));
    if (chain.size() < 2) violation("no chain from the root to the last joint");
    const auto start = m.frames.empty() ? s.restPose() : m.frames.front();
    const geom::Point3 target{1, 2, 3};
    animation::IkOptions options;
    options.maxIterations = 8;
    for (const auto solve : {animation::solveIkCcd, animation::solveIkDls}) {
        const auto result = solve(s, start, chain, target, options);
        if (!result) violation("IK refused a valid chain: " + result.errorText());
        if (!std::isfinite(result->error)) violation("IK error is not finite");
        for (const auto& q : result->pose.rotations)
            if (!q.isFinite()) violation("IK gave a non-finite rotation");
    }
}

}  // namespace

std::string bvhFileNameFor(uint8_t) { return "in.bvh"; }

int runBvhOne(const uint8_t* data, std::size_t size, const fs::path& scratchDir) {
    if (size == 0) return 0;
    const auto options = optionsFor(data[0]);
    const fs::path path = writeFuzzInput(data, size, scratchDir, bvhFileNameFor(data[0]));
    const auto result = animation::readBvh(path, options);
    // The file reader and the text reader agree.
    const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
    const auto inMemory = animation::parseBvh(text, options, "in.bvh");
    if (static_cast<bool>(result) != static_cast<bool>(inMemory)) violation("readBvh and parseBvh disagree");
    if (!result) {
        if (result.errorText().find(path.filename().string()) == std::string::npos) violation("message does not name the file: " + result.errorText());
        if (result.errorText() == path.string() + ": " || result.diagnostics().front().message.empty()) violation("failure without a message");
        return 0;
    }
    for (const auto& d : result.diagnostics())
        if (d.severity == Severity::Error) violation("a success with an error diagnostic");
    checkMotion(*result);
    exercise(*result);
    return 0;
}

}  // namespace isolab::fuzz
