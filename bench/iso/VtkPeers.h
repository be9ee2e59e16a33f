#pragma once
// The VTK peers of bench_iso behind a plain interface: VTK 9.1's vtkSMPTools.h does not compile as
// C++20 (a template-id constructor), so VtkPeers.cpp is built as C++17.
#include <array>
#include <cstdint>
#include <functional>

struct VtkRun {
    const int16_t* voxels = nullptr;  ///< wrapped, not copied
    std::array<int, 3> dims{};
    std::array<double, 3> spacing{}, origin{};
    double level = 0;
    int threads = 1;
    bool flyingEdges = true;             ///< vtkFlyingEdges3D, else vtkMarchingCubes
    std::function<void()> beforeUpdate;  ///< called just before Update() (memory baseline)
};

struct VtkResult {
    double seconds = 0;
    long triangles = 0, vertices = 0;
    double outputBytes = 0;
};

/// Normals on, gradients and scalars off; times Update() only.
VtkResult runVtkFilter(const VtkRun& run);

const char* vtkSmpBackend();
