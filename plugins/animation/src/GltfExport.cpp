// An animated figure as glTF 2.0 through tinygltf (GltfExport.h).
#include "GltfExport.h"

#include <cmath>
#include <cstring>
#include <sstream>

#include <tiny_gltf.h>

#include "isolab/geom/AtomicFile.h"

namespace isolab::animation {

namespace {

constexpr double kMetresPerMm = 0.001;

/// Appends @p data to the buffer as a new buffer view and accessor; returns the accessor's index.
template <class T>
int addAccessor(tinygltf::Model& model, const std::vector<T>& data, int componentType, int type, std::size_t count, int target = 0,
                const std::vector<double>& min = {}, const std::vector<double>& max = {}) {
    auto& buffer = model.buffers[0].data;
    while (buffer.size() % 4) buffer.push_back(0);  // every view 4-byte aligned
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = buffer.size();
    view.byteLength = data.size() * sizeof(T);
    if (target) view.target = target;
    const auto* bytes = reinterpret_cast<const unsigned char*>(data.data());
    buffer.insert(buffer.end(), bytes, bytes + view.byteLength);
    model.bufferViews.push_back(view);
    tinygltf::Accessor accessor;
    accessor.bufferView = static_cast<int>(model.bufferViews.size()) - 1;
    accessor.componentType = componentType;
    accessor.type = type;
    accessor.count = count;
    accessor.minValues = min;
    accessor.maxValues = max;
    model.accessors.push_back(accessor);
    return static_cast<int>(model.accessors.size()) - 1;
}

/// parentFromJoint's translation and rotation of joint @p j in @p pose, metres.
void jointTrs(const Skeleton& skeleton, const Pose& pose, int j, double metresPerUnit, std::array<double, 3>& t, Quaternion& q) {
    const Joint& joint = skeleton.joint(j);
    geom::Vector3 offset = joint.offset;
    if (joint.parent < 0) offset = pose.rootTranslation;
    else if (!pose.offsets.empty()) offset = pose.offsets[static_cast<std::size_t>(j)];
    t = {offset.x * metresPerUnit, offset.y * metresPerUnit, offset.z * metresPerUnit};
    q = pose.rotations[static_cast<std::size_t>(j)].normalized();
}

bool movesOffsets(const Motion& motion, int j) {
    const Joint& joint = motion.skeleton.joint(j);
    return joint.parent < 0 || (joint.hasPositionChannels() && !motion.frames.empty() && !motion.frames.front().offsets.empty());
}

}  // namespace

Status writeFigureGltf(const Motion& motion, const std::filesystem::path& path, const GltfFigureOptions& options, const GltfSkin* skin,
                       GltfSummary* summary) {
    const std::string where = path.string();
    const std::string extension = path.extension().string();
    if (extension != ".glb" && extension != ".gltf") return Status::failure("a glTF file ends in .glb (binary) or .gltf, not '" + extension + "'", where);
    const Skeleton& skeleton = motion.skeleton;
    if (auto ok = skeleton.checkHierarchy(); !ok) return ok;
    if (motion.frames.empty()) return Status::failure("the motion has no frames", where);
    if (skeleton.size() > 65535) return Status::failure("glTF skins index joints with 16 bits: at most 65535 joints", where);
    if (!(options.mmPerUnit > 0) || !std::isfinite(options.mmPerUnit)) return Status::failure("the scale must be a positive number", where);
    const double metresPerUnit = options.mmPerUnit * kMetresPerMm;

    // Key times over the span.
    const double end = options.endSeconds > 0 ? std::min(options.endSeconds, motion.durationSeconds()) : motion.durationSeconds();
    if (!(options.startSeconds >= 0) || options.startSeconds > end) return Status::failure("the time span is empty or outside the motion", where);
    const double step = options.keysPerSecond > 0 ? 1 / options.keysPerSecond : motion.frameTimeSeconds;
    std::vector<float> times;
    for (double t = options.startSeconds; t <= end + 1e-9; t += step) times.push_back(static_cast<float>(t - options.startSeconds));
    std::vector<Pose> poses;
    poses.reserve(times.size());
    for (float t : times) poses.push_back(poseAt(motion, options.startSeconds + t));

    tinygltf::Model model;
    model.asset.version = "2.0";
    model.asset.generator = "Isolab";
    model.buffers.emplace_back();
    // Joint nodes, in skeleton order, at the rest pose; the root's children hold the hierarchy.
    const Pose rest = skeleton.restPose();
    for (int j = 0; j < static_cast<int>(skeleton.size()); ++j) {
        tinygltf::Node node;
        node.name = skeleton.joint(j).name;
        std::array<double, 3> t;
        Quaternion q;
        jointTrs(skeleton, rest, j, metresPerUnit, t, q);
        node.translation = {t[0], t[1], t[2]};
        node.rotation = {q.x, q.y, q.z, q.w};
        model.nodes.push_back(node);
    }
    for (int j = 0; j < static_cast<int>(skeleton.size()); ++j)
        for (int c : skeleton.children(j)) model.nodes[static_cast<std::size_t>(j)].children.push_back(c);
    tinygltf::Scene scene;
    scene.name = options.name;
    scene.nodes.push_back(skeleton.root());

    // The animation: rotation channels for every joint with channels, translation where it moves.
    tinygltf::Animation animation;
    animation.name = options.name + " motion";
    const float maxTime = times.back();
    const int input = addAccessor(model, times, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_SCALAR, times.size(), 0, {0.0}, {static_cast<double>(maxTime)});
    std::size_t keys = 0;
    for (int j = 0; j < static_cast<int>(skeleton.size()); ++j) {
        if (skeleton.joint(j).endSite) continue;
        std::vector<float> rotations, translations;
        for (const Pose& pose : poses) {
            std::array<double, 3> t;
            Quaternion q;
            jointTrs(skeleton, pose, j, metresPerUnit, t, q);
            rotations.insert(rotations.end(), {static_cast<float>(q.x), static_cast<float>(q.y), static_cast<float>(q.z), static_cast<float>(q.w)});
            translations.insert(translations.end(), {static_cast<float>(t[0]), static_cast<float>(t[1]), static_cast<float>(t[2])});
        }
        const auto channel = [&](const std::vector<float>& values, int type, const char* pathName) {
            tinygltf::AnimationSampler sampler;
            sampler.input = input;
            sampler.output = addAccessor(model, values, TINYGLTF_COMPONENT_TYPE_FLOAT, type, times.size());
            sampler.interpolation = "LINEAR";
            animation.samplers.push_back(sampler);
            tinygltf::AnimationChannel c;
            c.sampler = static_cast<int>(animation.samplers.size()) - 1;
            c.target_node = j;
            c.target_path = pathName;
            animation.channels.push_back(c);
            keys += times.size();
        };
        channel(rotations, TINYGLTF_TYPE_VEC4, "rotation");
        if (movesOffsets(motion, j)) channel(translations, TINYGLTF_TYPE_VEC3, "translation");
    }
    model.animations.push_back(animation);

    std::size_t vertices = 0;
    if (skin && skin->mesh && skin->binding) {
        const geom::TriangleMesh& mesh = *skin->mesh;
        const SkinBinding& binding = *skin->binding;
        if (auto ok = checkBinding(binding, mesh.vertexCount()); !ok) return ok;
        if (skin->boneJoints.size() != binding.boneCount) return Status::failure("the skin's bones and joints do not match", where);
        for (int j : skin->boneJoints)
            if (j < 0 || j >= static_cast<int>(skeleton.size())) return Status::failure("the skin names a joint the skeleton does not have", where);
        // glTF frame: metres, +y up (the scene frame turned back when it is +z up).
        const auto toGltf = [&](const std::array<float, 3>& p, double scale) {
            return options.meshZUp ? std::array<float, 3>{static_cast<float>(p[0] * scale), static_cast<float>(p[2] * scale), static_cast<float>(-p[1] * scale)}
                                   : std::array<float, 3>{static_cast<float>(p[0] * scale), static_cast<float>(p[1] * scale), static_cast<float>(p[2] * scale)};
        };
        std::vector<float> positions, normals, weights;
        std::vector<std::uint16_t> jointIndices;
        std::vector<double> lo(3, 1e300), hi(3, -1e300);
        for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
            const auto p = toGltf(mesh.positions[v], kMetresPerMm);
            for (int k = 0; k < 3; ++k) {
                positions.push_back(p[static_cast<std::size_t>(k)]);
                lo[static_cast<std::size_t>(k)] = std::min(lo[static_cast<std::size_t>(k)], static_cast<double>(p[static_cast<std::size_t>(k)]));
                hi[static_cast<std::size_t>(k)] = std::max(hi[static_cast<std::size_t>(k)], static_cast<double>(p[static_cast<std::size_t>(k)]));
            }
            if (mesh.hasNormals()) {
                const auto n = toGltf(mesh.normals[v], 1);
                normals.insert(normals.end(), n.begin(), n.end());
            }
            for (int i = 0; i < kMaxInfluences; ++i) {
                const auto s = static_cast<std::size_t>(i);
                const float w = binding.weights[v][s];
                jointIndices.push_back(w > 0 ? static_cast<std::uint16_t>(skin->boneJoints[binding.bones[v][s]]) : 0);
                weights.push_back(w);
            }
        }
        std::vector<std::uint32_t> indices;
        for (const auto& t : mesh.triangles) indices.insert(indices.end(), t.begin(), t.end());
        tinygltf::Primitive primitive;
        primitive.mode = TINYGLTF_MODE_TRIANGLES;
        primitive.attributes["POSITION"] =
            addAccessor(model, positions, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, mesh.vertexCount(), TINYGLTF_TARGET_ARRAY_BUFFER, lo, hi);
        if (mesh.hasNormals())
            primitive.attributes["NORMAL"] = addAccessor(model, normals, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, mesh.vertexCount(), TINYGLTF_TARGET_ARRAY_BUFFER);
        primitive.attributes["JOINTS_0"] =
            addAccessor(model, jointIndices, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_VEC4, mesh.vertexCount(), TINYGLTF_TARGET_ARRAY_BUFFER);
        primitive.attributes["WEIGHTS_0"] = addAccessor(model, weights, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, mesh.vertexCount(), TINYGLTF_TARGET_ARRAY_BUFFER);
        primitive.indices = addAccessor(model, indices, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, indices.size(), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
        tinygltf::Mesh gltfMesh;
        gltfMesh.name = options.name + " skin";
        gltfMesh.primitives.push_back(primitive);
        model.meshes.push_back(gltfMesh);
        // The inverse bind matrices: the rest pose's worldFromJoint in metres, inverted, column-major.
        std::vector<float> inverseBind;
        const auto world = forwardKinematics(skeleton, rest);
        const geom::Transform metres = geom::Transform::scale(metresPerUnit);
        for (std::size_t j = 0; j < skeleton.size(); ++j) {
            const geom::Transform bind = metres * world[j] * geom::Transform::scale(1 / metresPerUnit);
            const auto& m = bind.inverseMatrix();
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r) inverseBind.push_back(static_cast<float>(m(r, c)));
        }
        tinygltf::Skin gltfSkin;
        gltfSkin.name = options.name;
        gltfSkin.skeleton = skeleton.root();
        for (int j = 0; j < static_cast<int>(skeleton.size()); ++j) gltfSkin.joints.push_back(j);
        gltfSkin.inverseBindMatrices = addAccessor(model, inverseBind, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_MAT4, skeleton.size());
        model.skins.push_back(gltfSkin);
        tinygltf::Node meshNode;
        meshNode.name = options.name + " skin";
        meshNode.mesh = 0;
        meshNode.skin = 0;
        model.nodes.push_back(meshNode);
        scene.nodes.push_back(static_cast<int>(model.nodes.size()) - 1);
        vertices = mesh.vertexCount();
    }
    model.scenes.push_back(scene);
    model.defaultScene = 0;

    std::ostringstream stream;
    tinygltf::TinyGLTF writer;
    if (!writer.WriteGltfSceneToStream(&model, stream, false, extension == ".glb")) return Status::failure("tinygltf could not write the figure", where);
    const std::string bytes = stream.str();
    AtomicFile file(path);
    if (auto ok = file.open(); !ok) return ok;
    file.write(bytes.data(), bytes.size());
    if (auto ok = file.commit(); !ok) return ok;
    if (summary) *summary = {model.nodes.size(), skeleton.size(), animation.channels.size(), keys, vertices};
    return Ok{};
}

}  // namespace isolab::animation
