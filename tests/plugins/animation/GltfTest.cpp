// glTF 2.0 export of a figure (GltfExport.h), read back by tinygltf's own loader and evaluated by
// the glTF specification's rules (node TRS down the hierarchy, LINEAR samplers at the keys,
// skinning as the sum of weight x jointWorld x inverseBind): the joints stand where forward
// kinematics puts them and the skinned mesh is where linear blend skinning puts it, in metres.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

#include <tiny_gltf.h>

#include "AnimationTestSupport.h"
#include "Bvh.h"
#include "FigureRig.h"
#include "GltfExport.h"
#include "TempDir.h"

using namespace isolab;
using namespace isolab::animation;
using Catch::Matchers::WithinAbs;

namespace {

/// The two-joint arm, its root moving and both joints turning between its two frames.
const std::string kArm = test::armBvh("10 0 0 0 0 0 0 0 0\n10 5 0 30 0 0 90 20 0\n");

/// A tube of radius 5 along x from 10 to 110 mm (the arm in its rest pose, +y up).
geom::TriangleMesh tube() { return test::tube(10, 100, 5, 21, 12); }

template <class T>
std::vector<T> accessorData(const tinygltf::Model& model, int index, int components) {
    const tinygltf::Accessor& a = model.accessors[static_cast<std::size_t>(index)];
    const tinygltf::BufferView& v = model.bufferViews[static_cast<std::size_t>(a.bufferView)];
    const auto* start = model.buffers[static_cast<std::size_t>(v.buffer)].data.data() + v.byteOffset + a.byteOffset;
    std::vector<T> out(a.count * static_cast<std::size_t>(components));
    std::memcpy(out.data(), start, out.size() * sizeof(T));
    return out;
}

/// worldFromNode of every node at key @p k of the first animation (column-major glTF semantics,
/// kept here as geom::Transform).
std::vector<geom::Transform> worldAtKey(const tinygltf::Model& model, std::size_t k) {
    std::vector<std::array<double, 3>> t(model.nodes.size());
    std::vector<std::array<double, 4>> r(model.nodes.size());
    for (std::size_t n = 0; n < model.nodes.size(); ++n) {
        const auto& node = model.nodes[n];
        t[n] = node.translation.empty() ? std::array<double, 3>{0, 0, 0} : std::array<double, 3>{node.translation[0], node.translation[1], node.translation[2]};
        r[n] = node.rotation.empty() ? std::array<double, 4>{0, 0, 0, 1} : std::array<double, 4>{node.rotation[0], node.rotation[1], node.rotation[2], node.rotation[3]};
    }
    for (const auto& c : model.animations[0].channels) {
        const auto& sampler = model.animations[0].samplers[static_cast<std::size_t>(c.sampler)];
        const auto n = static_cast<std::size_t>(c.target_node);
        if (c.target_path == "rotation") {
            const auto q = accessorData<float>(model, sampler.output, 4);
            r[n] = {q[4 * k], q[4 * k + 1], q[4 * k + 2], q[4 * k + 3]};
        } else if (c.target_path == "translation") {
            const auto p = accessorData<float>(model, sampler.output, 3);
            t[n] = {p[3 * k], p[3 * k + 1], p[3 * k + 2]};
        }
    }
    std::vector<geom::Transform> local(model.nodes.size()), world(model.nodes.size());
    for (std::size_t n = 0; n < model.nodes.size(); ++n) {
        const Quaternion q{r[n][3], r[n][0], r[n][1], r[n][2]};
        local[n] = geom::Transform::translate({t[n][0], t[n][1], t[n][2]}) * q.normalized().toTransform();
    }
    std::vector<int> parent(model.nodes.size(), -1);
    for (std::size_t n = 0; n < model.nodes.size(); ++n)
        for (int c : model.nodes[n].children) parent[static_cast<std::size_t>(c)] = static_cast<int>(n);
    for (std::size_t n = 0; n < model.nodes.size(); ++n) {
        geom::Transform w = local[n];
        for (int p = parent[n]; p >= 0; p = parent[static_cast<std::size_t>(p)]) w = local[static_cast<std::size_t>(p)] * w;
        world[n] = w;
    }
    return world;
}

}  // namespace

TEST_CASE("glTF export: tinygltf reads the figure back, its joints and skinned mesh where FK and linear blend skinning put them", "[animation][gltf]") {
    auto motion = parseBvh(kArm);
    REQUIRE(motion);
    const geom::TriangleMesh mesh = tube();
    const FigureRig rig = figureRig(motion->skeleton, sceneFromSkeleton(1, false));
    auto binding = automaticWeights(mesh, rig.segments, {.method = WeightMethod::Distance, .maxInfluences = 2});
    REQUIRE(binding);
    test::TempDir dir;
    for (const char* name : {"arm.glb", "arm.gltf"}) {
        const auto path = dir.path() / name;
        const GltfSkin skin{&mesh, &*binding, rig.joints};
        GltfSummary summary;
        REQUIRE(writeFigureGltf(*motion, path, {.name = "arm", .mmPerUnit = 1, .meshZUp = false, .keysPerSecond = 4}, &skin, &summary));
        tinygltf::Model model;
        tinygltf::TinyGLTF loader;
        std::string err, warn;
        const bool loaded = std::string(name).ends_with(".glb") ? loader.LoadBinaryFromFile(&model, &err, &warn, path.string())
                                                                 : loader.LoadASCIIFromFile(&model, &err, &warn, path.string());
        INFO(err << warn);
        REQUIRE(loaded);
        REQUIRE(model.nodes.size() == 4);  // Shoulder, Elbow, Elbow_End and the mesh
        REQUIRE(model.skins.size() == 1);
        CHECK(model.skins[0].joints.size() == 3);
        REQUIRE(model.animations.size() == 1);
        CHECK(model.animations[0].channels.size() == 3);  // rotations of Shoulder and Elbow, the root's translation
        const auto times = accessorData<float>(model, model.animations[0].samplers[0].input, 1);
        REQUIRE(times == std::vector<float>{0, 0.25f, 0.5f, 0.75f, 1});
        CHECK(summary.vertices == mesh.vertexCount());

        // At each key: joints where FK puts them (metres), the mesh where LBS puts it.
        const auto inverseBind = accessorData<float>(model, model.skins[0].inverseBindMatrices, 16);
        const auto& primitive = model.meshes[0].primitives[0];
        const auto positions = accessorData<float>(model, primitive.attributes.at("POSITION"), 3);
        const auto joints = accessorData<std::uint16_t>(model, primitive.attributes.at("JOINTS_0"), 4);
        const auto weights = accessorData<float>(model, primitive.attributes.at("WEIGHTS_0"), 4);
        for (std::size_t k = 0; k < times.size(); ++k) {
            const auto world = worldAtKey(model, k);
            const Pose pose = poseAt(*motion, times[k]);
            const auto fk = jointWorldPositions(motion->skeleton, pose);
            for (std::size_t j = 0; j < 3; ++j) {
                const geom::Point3 p = world[j](geom::Point3{0, 0, 0});
                CHECK_THAT(p.x, WithinAbs(fk[j].x / 1000, 1e-6));
                CHECK_THAT(p.y, WithinAbs(fk[j].y / 1000, 1e-6));
                CHECK_THAT(p.z, WithinAbs(fk[j].z / 1000, 1e-6));
            }
            // Our LBS of the same pose, in mm.
            const auto bind = sceneJointTransforms(motion->skeleton, motion->skeleton.restPose(), sceneFromSkeleton(1, false));
            const auto now = sceneJointTransforms(motion->skeleton, pose, sceneFromSkeleton(1, false));
            std::vector<geom::Transform> perBone;
            for (int j : rig.joints) perBone.push_back(now[static_cast<std::size_t>(j)] * bind[static_cast<std::size_t>(j)].inverse());
            auto lbs = skinMesh(mesh, *binding, perBone, {.method = SkinningMethod::LinearBlend});
            REQUIRE(lbs);
            for (std::size_t v = 0; v < mesh.vertexCount(); v += 7) {
                double q[3] = {0, 0, 0};
                for (int i = 0; i < 4; ++i) {
                    const double w = weights[4 * v + static_cast<std::size_t>(i)];
                    if (w == 0) continue;
                    const std::size_t j = joints[4 * v + static_cast<std::size_t>(i)];
                    geom::Matrix4 ibm;
                    for (int c = 0; c < 4; ++c)
                        for (int r = 0; r < 4; ++r) ibm(r, c) = inverseBind[16 * j + static_cast<std::size_t>(4 * c + r)];
                    const geom::Transform skinning = world[j] * *geom::Transform::fromMatrix(ibm);
                    const geom::Point3 moved = skinning(geom::Point3{positions[3 * v], positions[3 * v + 1], positions[3 * v + 2]});
                    q[0] += w * moved.x, q[1] += w * moved.y, q[2] += w * moved.z;
                }
                CHECK_THAT(q[0], WithinAbs(lbs->positions[v][0] / 1000, 2e-6));
                CHECK_THAT(q[1], WithinAbs(lbs->positions[v][1] / 1000, 2e-6));
                CHECK_THAT(q[2], WithinAbs(lbs->positions[v][2] / 1000, 2e-6));
            }
        }
    }
}

TEST_CASE("glTF export: a mesh in the z-up scene frame is turned onto glTF's +y, and bad requests write nothing", "[animation][gltf]") {
    auto motion = parseBvh(kArm);
    REQUIRE(motion);
    test::TempDir dir;
    geom::TriangleMesh zUp;
    zUp.positions = {{0, 0, 1000}, {1000, 0, 0}, {0, -1000, 0}};  // 1 m up (+z), along x, toward -y
    zUp.triangles = {{0, 1, 2}};
    SkinBinding b;
    b.boneCount = 1;
    b.bones.assign(3, {0, 0, 0, 0});
    b.weights.assign(3, {1, 0, 0, 0});
    const GltfSkin skin{&zUp, &b, {0}};
    const auto path = dir.path() / "turned.glb";
    REQUIRE(writeFigureGltf(*motion, path, {.meshZUp = true}, &skin));
    tinygltf::Model model;
    tinygltf::TinyGLTF loader;
    std::string err, warn;
    REQUIRE(loader.LoadBinaryFromFile(&model, &err, &warn, path.string()));
    const auto positions = accessorData<float>(model, model.meshes[0].primitives[0].attributes.at("POSITION"), 3);
    CHECK(positions == std::vector<float>{0, 1, 0, 1, 0, 0, 0, 0, 1});  // +z up -> +y up; -y (anterior) -> +z

    CHECK_FALSE(writeFigureGltf(*motion, dir.path() / "a.obj", {}));
    Motion empty = *motion;
    empty.frames.clear();
    CHECK_FALSE(writeFigureGltf(empty, dir.path() / "b.glb", {}));
    SkinBinding wrong = b;
    wrong.weights.pop_back();
    const GltfSkin badSkin{&zUp, &wrong, {0}};
    CHECK_FALSE(writeFigureGltf(*motion, dir.path() / "c.glb", {}, &badSkin));
    CHECK_FALSE(std::filesystem::exists(dir.path() / "a.obj"));
    CHECK_FALSE(std::filesystem::exists(dir.path() / "b.glb"));
    CHECK_FALSE(std::filesystem::exists(dir.path() / "c.glb"));
}
