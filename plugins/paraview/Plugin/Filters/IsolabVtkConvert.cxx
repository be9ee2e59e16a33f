#include "IsolabVtkConvert.h"

#include <vtkCellArray.h>
#include <vtkDataObject.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkMatrix3x3.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkTypeInt64Array.h>
#include <vtkTypeUInt64Array.h>

#include <cstdio>
#include <cstring>
#include <optional>

namespace isolab::paraview {

using volume::ScalarType;
using volume::VolumeGeometry;

int vtkTypeOf(ScalarType type) {
    switch (type) {
        case ScalarType::UInt8: return VTK_UNSIGNED_CHAR;
        case ScalarType::Int16: return VTK_SHORT;
        case ScalarType::UInt16: return VTK_UNSIGNED_SHORT;
        case ScalarType::Int32: return VTK_INT;
        case ScalarType::Float32: return VTK_FLOAT;
        case ScalarType::Float64: return VTK_DOUBLE;
    }
    return VTK_VOID;
}

namespace {

std::optional<ScalarType> scalarTypeOf(int vtkType) {
    switch (vtkType) {
        case VTK_UNSIGNED_CHAR: return ScalarType::UInt8;
        case VTK_SHORT: return ScalarType::Int16;
        case VTK_UNSIGNED_SHORT: return ScalarType::UInt16;
        case VTK_INT: return ScalarType::Int32;
        case VTK_FLOAT: return ScalarType::Float32;
        case VTK_DOUBLE: return ScalarType::Float64;
        default: return std::nullopt;
    }
}

std::string vec(const double* v, int n) {
    std::string s;
    char b[40];
    for (int i = 0; i < n; ++i) {
        std::snprintf(b, sizeof b, "%s%.9g", i ? " " : "", v[i] + 0.0);  // + 0.0: -0 prints as 0
        s += b;
    }
    return s;
}

}  // namespace

void addGeometryFieldData(vtkFieldData* fieldData, const VolumeGeometry& g, const std::vector<std::string>& reportLines) {
    vtkNew<vtkDoubleArray> geometry;
    geometry->SetName("IsolabGeometry");
    geometry->SetNumberOfTuples(15);
    for (int i = 0; i < 3; ++i) geometry->SetValue(i, g.spacingMm[static_cast<std::size_t>(i)]);
    geometry->SetValue(3, g.originMm.x);
    geometry->SetValue(4, g.originMm.y);
    geometry->SetValue(5, g.originMm.z);
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) geometry->SetValue(6 + 3 * r + c, g.direction(r, c));
    fieldData->AddArray(geometry);
    if (!g.isAffine()) {
        vtkNew<vtkDoubleArray> positions;
        positions->SetName("IsolabSlicePositions");
        positions->SetNumberOfComponents(3);
        positions->SetNumberOfTuples(static_cast<vtkIdType>(g.slicePositionsMm.size()));
        for (std::size_t k = 0; k < g.slicePositionsMm.size(); ++k) {
            const auto& p = g.slicePositionsMm[k];
            const double t[3] = {p.x, p.y, p.z};
            positions->SetTypedTuple(static_cast<vtkIdType>(k), t);
        }
        fieldData->AddArray(positions);
    }
    vtkNew<vtkStringArray> report;
    report->SetName("IsolabGeometryReport");
    for (const auto& line : reportLines) report->InsertNextValue(line);
    fieldData->AddArray(report);
}

void setImageGeometry(vtkInformation* outInfo, const VolumeGeometry& g) {
    outInfo->Set(vtkDataObject::SPACING(), g.spacingMm[0], g.spacingMm[1], g.spacingMm[2]);
    outInfo->Set(vtkDataObject::ORIGIN(), g.originMm.x, g.originMm.y, g.originMm.z);
    double d[9];
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) d[3 * r + c] = g.direction(r, c);
    outInfo->Set(vtkDataObject::DIRECTION(), d, 9);
}

Result<VolumeGeometry> wholeGeometryOf(vtkImageData* image, const int wholeExtent[6]) {
    using R = Result<VolumeGeometry>;
    VolumeGeometry g;
    auto* fd = image->GetFieldData();
    if (auto* a = vtkDoubleArray::SafeDownCast(fd->GetAbstractArray("IsolabGeometry"))) {
        if (a->GetNumberOfValues() != 15) return R::failure("IsolabGeometry field data holds " + std::to_string(a->GetNumberOfValues()) + " values, not 15");
        for (int i = 0; i < 3; ++i) g.spacingMm[static_cast<std::size_t>(i)] = a->GetValue(i);
        g.originMm = {a->GetValue(3), a->GetValue(4), a->GetValue(5)};
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) g.direction(r, c) = a->GetValue(6 + 3 * r + c);
        if (auto* p = vtkDoubleArray::SafeDownCast(fd->GetAbstractArray("IsolabSlicePositions"))) {
            const vtkIdType slices = wholeExtent[5] - wholeExtent[4] + 1;
            if (p->GetNumberOfComponents() != 3 || p->GetNumberOfTuples() != slices)
                return R::failure("IsolabSlicePositions holds " + std::to_string(p->GetNumberOfTuples()) + " positions for " + std::to_string(slices) + " slices");
            for (vtkIdType k = 0; k < slices; ++k) {
                double t[3];
                p->GetTypedTuple(k, t);
                g.slicePositionsMm.push_back({t[0], t[1], t[2]});
            }
        }
        return g;
    }
    const double* s = image->GetSpacing();
    const double* o = image->GetOrigin();
    const double* d = image->GetDirectionMatrix()->GetData();
    g.spacingMm = {s[0], s[1], s[2]};
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) g.direction(r, c) = d[3 * r + c];
    // Voxel 0 of the volume is index wholeExtent's minimum.
    double origin[3];
    for (int r = 0; r < 3; ++r) {
        origin[r] = o[r];
        for (int c = 0; c < 3; ++c) origin[r] += d[3 * r + c] * s[c] * wholeExtent[2 * c];
    }
    g.originMm = {origin[0], origin[1], origin[2]};
    return g;
}

Result<HeldSlices> heldSlicesOf(vtkImageData* image, const int wholeExtent[6]) {
    using R = Result<HeldSlices>;
    auto* scalars = image->GetPointData()->GetScalars();
    if (!scalars && image->GetPointData()->GetNumberOfArrays() > 0) scalars = image->GetPointData()->GetArray(0);
    if (!scalars) return R::failure("the image has no point scalars to contour");
    if (scalars->GetNumberOfComponents() != 1)
        return R::failure(std::string("the scalars '") + (scalars->GetName() ? scalars->GetName() : "") + "' have " +
                          std::to_string(scalars->GetNumberOfComponents()) + " components; the isosurface needs one");
    const auto type = scalarTypeOf(scalars->GetDataType());
    if (!type) return R::failure(std::string("scalars of type ") + scalars->GetDataTypeAsString() + " (uint8, int16, uint16, int32, float32 and float64 are contoured)");
    int e[6];
    image->GetExtent(e);
    if (e[0] != wholeExtent[0] || e[1] != wholeExtent[1] || e[2] != wholeExtent[2] || e[3] != wholeExtent[3] || e[4] > e[5])
        return R::failure("the input holds extent " + std::to_string(e[0]) + ".." + std::to_string(e[1]) + " " + std::to_string(e[2]) + ".." +
                          std::to_string(e[3]) + " " + std::to_string(e[4]) + ".." + std::to_string(e[5]) + ", not whole rows and slices of the whole extent");
    const uint64_t points = uint64_t(e[1] - e[0] + 1) * uint64_t(e[3] - e[2] + 1) * uint64_t(e[5] - e[4] + 1);
    if (static_cast<uint64_t>(scalars->GetNumberOfValues()) != points)
        return R::failure("the scalars hold " + std::to_string(scalars->GetNumberOfValues()) + " values for " + std::to_string(points) + " points");
    return HeldSlices{scalars->GetVoidPointer(0), *type, e[4] - wholeExtent[4], e[5] - e[4] + 1};
}

void meshToPolyData(const geom::TriangleMesh& mesh, vtkPolyData* out) {
    vtkNew<vtkFloatArray> xyz;
    xyz->SetNumberOfComponents(3);
    xyz->SetNumberOfTuples(static_cast<vtkIdType>(mesh.positions.size()));
    if (!mesh.positions.empty()) std::memcpy(xyz->GetPointer(0), mesh.positions.data(), mesh.positions.size() * sizeof mesh.positions[0]);
    vtkNew<vtkPoints> points;
    points->SetData(xyz);
    out->SetPoints(points);
    vtkNew<vtkIdTypeArray> connectivity, offsets;
    connectivity->SetNumberOfValues(static_cast<vtkIdType>(3 * mesh.triangles.size()));
    offsets->SetNumberOfValues(static_cast<vtkIdType>(mesh.triangles.size() + 1));
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        for (int c = 0; c < 3; ++c) connectivity->SetValue(static_cast<vtkIdType>(3 * t + c), mesh.triangles[t][static_cast<std::size_t>(c)]);
        offsets->SetValue(static_cast<vtkIdType>(t), static_cast<vtkIdType>(3 * t));
    }
    offsets->SetValue(static_cast<vtkIdType>(mesh.triangles.size()), static_cast<vtkIdType>(3 * mesh.triangles.size()));
    vtkNew<vtkCellArray> polys;
    polys->SetData(offsets, connectivity);
    out->SetPolys(polys);
    if (mesh.hasNormals()) {
        vtkNew<vtkFloatArray> normals;
        normals->SetName("Normals");
        normals->SetNumberOfComponents(3);
        normals->SetNumberOfTuples(static_cast<vtkIdType>(mesh.normals.size()));
        std::memcpy(normals->GetPointer(0), mesh.normals.data(), mesh.normals.size() * sizeof mesh.normals[0]);
        out->GetPointData()->SetNormals(normals);
    }
}

void pieceToPolyData(const volume::IsoPiece& piece, vtkPolyData* out) {
    meshToPolyData(piece.mesh, out);
    vtkNew<vtkTypeUInt64Array> keys;
    keys->SetName("IsolabEdgeKey");
    keys->SetNumberOfValues(static_cast<vtkIdType>(piece.keys.size()));
    for (std::size_t v = 0; v < piece.keys.size(); ++v) keys->SetValue(static_cast<vtkIdType>(v), piece.keys[v]);
    out->GetPointData()->AddArray(keys);
    const auto& i = piece.info;
    vtkNew<vtkTypeInt64Array> info;
    info->SetName("IsolabPiece");
    for (int64_t x : {i.index, i.count, i.dims[0], i.dims[1], i.dims[2], i.extent.firstLayer, i.extent.endLayer,
                      static_cast<int64_t>(i.method), static_cast<int64_t>(i.normals)})
        info->InsertNextValue(x);
    out->GetFieldData()->AddArray(info);
    vtkNew<vtkDoubleArray> level;
    level->SetName("IsolabPieceLevel");
    for (double x : {i.level, i.range[0], i.range[1]}) level->InsertNextValue(x);
    out->GetFieldData()->AddArray(level);
    vtkNew<vtkTypeUInt64Array> hash;
    hash->SetName("IsolabGeometryHash");
    hash->InsertNextValue(i.geometryHash);
    out->GetFieldData()->AddArray(hash);
}

bool isPiece(vtkPolyData* data) { return data && data->GetFieldData()->GetAbstractArray("IsolabPiece"); }

Result<volume::IsoPiece> pieceFromPolyData(vtkPolyData* data) {
    using R = Result<volume::IsoPiece>;
    auto* fd = data->GetFieldData();
    auto* info = vtkTypeInt64Array::SafeDownCast(fd->GetAbstractArray("IsolabPiece"));
    auto* level = vtkDoubleArray::SafeDownCast(fd->GetAbstractArray("IsolabPieceLevel"));
    auto* hash = vtkTypeUInt64Array::SafeDownCast(fd->GetAbstractArray("IsolabGeometryHash"));
    auto* keys = vtkTypeUInt64Array::SafeDownCast(data->GetPointData()->GetAbstractArray("IsolabEdgeKey"));
    // An empty piece may lose its empty point arrays on the way between ranks.
    const bool keysMissing = !keys && data->GetNumberOfPoints() > 0;
    if (!info || info->GetNumberOfValues() != 9 || !level || level->GetNumberOfValues() != 3 || !hash || hash->GetNumberOfValues() != 1 || keysMissing)
        return R::failure("not an Isolab isosurface piece (IsolabPiece, IsolabPieceLevel, IsolabGeometryHash field data and IsolabEdgeKey point data)");
    auto mesh = meshFromPolyData(data);
    if (!mesh) return R::failureFrom(mesh);
    if (keys && keys->GetNumberOfValues() != static_cast<vtkIdType>(mesh->positions.size()))
        return R::failure("a piece with " + std::to_string(mesh->positions.size()) + " points has " + std::to_string(keys->GetNumberOfValues()) + " edge keys");
    volume::IsoPiece piece;
    auto& i = piece.info;
    i.index = info->GetValue(0);
    i.count = info->GetValue(1);
    i.dims = {info->GetValue(2), info->GetValue(3), info->GetValue(4)};
    i.extent = {info->GetValue(5), info->GetValue(6)};
    i.method = static_cast<volume::IsoMethod>(info->GetValue(7));
    i.normals = info->GetValue(8) != 0;
    i.level = level->GetValue(0);
    i.range = {level->GetValue(1), level->GetValue(2)};
    i.geometryHash = hash->GetValue(0);
    i.vertices = mesh->positions.size();
    i.triangles = mesh->triangles.size();
    piece.keys.resize(mesh->positions.size());
    for (std::size_t v = 0; v < piece.keys.size(); ++v) piece.keys[v] = keys->GetValue(static_cast<vtkIdType>(v));
    piece.mesh = std::move(*mesh);
    piece.source = "piece " + std::to_string(i.index) + " of " + std::to_string(i.count);
    return piece;
}

namespace {
constexpr std::size_t kPackedWords = 16;  // packPiece's header, 8 bytes each
}

std::vector<char> packPiece(const volume::IsoPiece& piece) {
    const auto& i = piece.info;
    const auto& m = piece.mesh;
    const bool normals = m.hasNormals();
    auto bits = [](double x) { uint64_t b; std::memcpy(&b, &x, 8); return b; };
    const uint64_t header[kPackedWords] = {uint64_t(i.index), uint64_t(i.count), uint64_t(i.dims[0]), uint64_t(i.dims[1]), uint64_t(i.dims[2]),
                                           uint64_t(i.extent.firstLayer), uint64_t(i.extent.endLayer), uint64_t(i.method), uint64_t(i.normals),
                                           bits(i.level), bits(i.range[0]), bits(i.range[1]), i.geometryHash, m.positions.size(),
                                           m.triangles.size(), uint64_t(normals)};
    const std::size_t v = m.positions.size(), t = m.triangles.size();
    std::vector<char> out(sizeof header + v * 12 * (normals ? 2 : 1) + t * 12 + v * 8);
    char* at = out.data();
    auto put = [&](const void* data, std::size_t n) { if (n) std::memcpy(at, data, n); at += n; };
    put(header, sizeof header);
    put(m.positions.data(), v * 12);
    if (normals) put(m.normals.data(), v * 12);
    put(m.triangles.data(), t * 12);
    put(piece.keys.data(), v * 8);
    return out;
}

Result<volume::IsoPiece> unpackPiece(const char* bytes, std::size_t size, const std::string& source) {
    using R = Result<volume::IsoPiece>;
    uint64_t h[kPackedWords];
    if (size < sizeof h) return R::failure(source + ": " + std::to_string(size) + " bytes, not a piece");
    std::memcpy(h, bytes, sizeof h);
    const uint64_t v = h[13], t = h[14];
    const bool normals = h[15] != 0;
    // The counts first, against the size (no allocation from an unchecked count).
    if (v >= (uint64_t(1) << 32) || t >= (uint64_t(1) << 34) || size != sizeof h + v * 12 * (normals ? 2 : 1) + t * 12 + v * 8)
        return R::failure(source + ": " + std::to_string(size) + " bytes do not hold " + std::to_string(v) + " vertices and " + std::to_string(t) + " triangles");
    volume::IsoPiece piece;
    auto& i = piece.info;
    auto real = [](uint64_t b) { double x; std::memcpy(&x, &b, 8); return x; };
    i.index = int64_t(h[0]);
    i.count = int64_t(h[1]);
    i.dims = {int64_t(h[2]), int64_t(h[3]), int64_t(h[4])};
    i.extent = {int64_t(h[5]), int64_t(h[6])};
    i.method = static_cast<volume::IsoMethod>(h[7]);
    i.normals = h[8] != 0;
    i.level = real(h[9]);
    i.range = {real(h[10]), real(h[11])};
    i.geometryHash = h[12];
    i.vertices = v;
    i.triangles = t;
    const char* at = bytes + sizeof h;
    auto get = [&](void* data, std::size_t n) { if (n) std::memcpy(data, at, n); at += n; };
    piece.mesh.positions.resize(v);
    get(piece.mesh.positions.data(), v * 12);
    if (normals) {
        piece.mesh.normals.resize(v);
        get(piece.mesh.normals.data(), v * 12);
    }
    piece.mesh.triangles.resize(t);
    get(piece.mesh.triangles.data(), t * 12);
    piece.keys.resize(v);
    get(piece.keys.data(), v * 8);
    for (const auto& tri : piece.mesh.triangles)
        for (uint32_t c : tri)
            if (c >= v) return R::failure(source + ": a triangle names vertex " + std::to_string(c) + " of " + std::to_string(v));
    piece.source = source;
    return piece;
}

Result<geom::TriangleMesh> meshFromPolyData(vtkPolyData* data) {
    using R = Result<geom::TriangleMesh>;
    geom::TriangleMesh mesh;
    if (data->GetNumberOfStrips() > 0) return R::failure("triangle strips: run Triangulate first");
    const vtkIdType n = data->GetNumberOfPoints();
    if (static_cast<uint64_t>(n) >= (uint64_t(1) << 32)) return R::failure("over 2^32 points");
    mesh.positions.resize(static_cast<std::size_t>(n));
    for (vtkIdType p = 0; p < n; ++p) {
        double x[3];
        data->GetPoint(p, x);
        mesh.positions[static_cast<std::size_t>(p)] = {static_cast<float>(x[0]), static_cast<float>(x[1]), static_cast<float>(x[2])};
    }
    if (auto* normals = vtkFloatArray::SafeDownCast(data->GetPointData()->GetNormals()); normals && normals->GetNumberOfComponents() == 3) {
        mesh.normals.resize(static_cast<std::size_t>(n));
        for (vtkIdType p = 0; p < n; ++p)
            for (int c = 0; c < 3; ++c) mesh.normals[static_cast<std::size_t>(p)][static_cast<std::size_t>(c)] = normals->GetTypedComponent(p, c);
    }
    auto* polys = data->GetPolys();
    if (!polys) return mesh;
    mesh.triangles.reserve(static_cast<std::size_t>(polys->GetNumberOfCells()));
    vtkIdType count = 0;
    const vtkIdType* ids = nullptr;
    for (polys->InitTraversal(); polys->GetNextCell(count, ids);) {
        if (count != 3) return R::failure("a polygon of " + std::to_string(count) + " points: the mesh report needs triangles (run Triangulate first)");
        mesh.triangles.push_back({static_cast<uint32_t>(ids[0]), static_cast<uint32_t>(ids[1]), static_cast<uint32_t>(ids[2])});
    }
    return mesh;
}

std::vector<std::string> geometryReportLines(const volume::Volume& v) {
    std::vector<std::string> lines;
    const auto& g = v.geometry;
    const auto& r = v.report;
    const auto& d = v.dims();
    lines.push_back("dims " + std::to_string(d[0]) + " " + std::to_string(d[1]) + " " + std::to_string(d[2]) + " (" + volume::scalarTypeName(v.scalarType()) + ")");
    lines.push_back("spacing_mm " + vec(g.spacingMm.data(), 3));
    const double o[3] = {g.originMm.x, g.originMm.y, g.originMm.z};
    lines.push_back("origin_lps_mm " + vec(o, 3));
    double dir[9];
    for (int i = 0; i < 9; ++i) dir[i] = g.direction(i / 3, i % 3);
    lines.push_back("direction (rows) " + vec(dir, 9));
    // The nominal (median) slice spacing comes from slice positions (DICOM); a file with one affine
    // grid has none beyond spacing_mm.
    const std::string nominal = r.nominalSliceSpacingMm > 0 ? ", nominal slice spacing " + vec(&r.nominalSliceSpacingMm, 1) + " mm" : "";
    lines.push_back(std::string("uniform ") + (r.uniform ? "yes" : "no") + nominal + ", tilt " + vec(&r.tiltDegrees, 1) + " degrees");
    lines.push_back(g.isAffine() ? std::string("slices on one affine grid") : "per-slice positions: " + std::to_string(g.slicePositionsMm.size()));
    if (!r.gaps.empty()) lines.push_back("gaps " + std::to_string(r.gaps.size()));
    if (!r.orientationSource.empty()) lines.push_back("orientation from " + r.orientationSource);
    for (const auto& w : r.warnings) lines.push_back("warning: " + w);
    return lines;
}

}  // namespace isolab::paraview
