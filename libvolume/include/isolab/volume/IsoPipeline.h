#pragma once
/// @file IsoPipeline.h
/// @brief The one isosurface pipeline behind `isolab-cli iso`, `isolab-cli run isolab.isosurface`
/// and the application's surfaces: extract (Marching Cubes 33 by default, streamed from disk in
/// slabs when a file's volume is over the memory budget, else on the dense engine or the sparse
/// OpenVDB path as IsoPipelineOptions::path says), then keep the largest connected component,
/// smooth (Taubin) and decimate (quadric), in that order. Every front end calls these functions,
/// so the same options give the same triangles everywhere.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "isolab/geom/Result.h"
#include "isolab/geom/TriangleMesh.h"
#include "isolab/volume/MarchingCubes.h"
#include "isolab/volume/RawVolumeFile.h"
#include "isolab/volume/VolumeIO.h"

namespace isolab::volume {

/// Smoothing, decimation and component selection after extraction.
struct MeshPostOptions {
    int smoothIterations = 0;     ///< Taubin λ|μ pairs, 0 to 10000; 0: none
    double decimateFraction = 1;  ///< triangles kept, (0, 1]; 1: none
    bool largest = false;         ///< keep only the largest connected component (by triangles), first
    bool any() const { return largest || smoothIterations > 0 || decimateFraction < 1; }
    bool operator==(const MeshPostOptions&) const = default;
};

/// What each post-processing step did (absent: the step did not run).
struct MeshPostReport {
    struct Largest {
        std::size_t trianglesBefore = 0, trianglesAfter = 0;
    };
    struct Smooth {
        int iterations = 0;
        double volumeBeforeMm3 = 0, volumeAfterMm3 = 0;
    };
    struct Decimate {
        double fraction = 1;
        std::size_t trianglesBefore = 0, trianglesAfter = 0;
    };
    std::optional<Largest> largest;
    std::optional<Smooth> smooth;
    std::optional<Decimate> decimate;
};

/// Which engine extracts a volume held in memory: the dense MC33 engine (extractIsosurface) or the
/// sparse path (the volume copied into an OpenVDB grid, toSparse, then sparseIsosurface: Sparse.h).
/// Both give the same triangles (float32 samples: a float64 volume, or int32 beyond ±2^24, is
/// held as float32 on the sparse path).
enum class IsoPath { Auto, Dense, Sparse };

const char* isoPathName(IsoPath path);  ///< "auto", "dense", "sparse"

/// What the path choice saw and took.
struct IsoPathReport {
    IsoPath taken = IsoPath::Dense;
    bool forced = false;               ///< chosen by the caller, not by Auto
    double activeBrickFraction = 0;    ///< estimated share of 8³ bricks whose samples straddle the level
    uint64_t sampledBricks = 0;        ///< bricks the estimate read (a regular subset, at most 4096)
    uint64_t gridBytes = 0;            ///< sparse: the OpenVDB grid's memory
    std::string line;                  ///< for the user: "isosurface path: dense (...)"
};

/// Estimates the share of 8³ bricks (cells [8b, 8b + 8), their 9³ samples) whose samples lie on
/// both sides of @p level, from a regular subset of at most @p maxBricks bricks; @p sampled gets
/// how many were read.
double estimateActiveBrickFraction(const Volume& volume, double level, uint64_t* sampled = nullptr, uint64_t maxBricks = 4096);

/// Extracts with the path asked for, and says which it took and why in @p report. Auto takes the
/// dense engine for a volume in memory: copying it into a grid costs more than the dense engine's
/// whole pass (bench_iso_sparse: about 3x), however few bricks are active; the estimate is
/// reported. Fails like extractIsosurface (the dense engine's checks run first on every path).
Result<geom::TriangleMesh> extractIsosurfaceAlong(const Volume& volume, const IsoOptions& options, IsoPath path, IsoPathReport* report = nullptr);

struct IsoPipelineOptions {
    IsoOptions iso;  ///< level, method, threads, normals, budget (its progress is set by the pipeline)
    IsoPath path = IsoPath::Auto;  ///< a volume in memory: dense or sparse engine (streamed: always dense)
    MeshPostOptions post;
    /// Fraction done of the whole pipeline and the stage ("reading", "extracting", "largest
    /// component", "smoothing", "decimating"); return false to cancel.
    std::function<bool(double, const char* stage)> progress;
};

struct IsoPipelineResult {
    geom::TriangleMesh mesh;
    bool streamed = false;              ///< extracted slab by slab from the file
    IsoPathReport path;                 ///< the engine that extracted it and why
    std::vector<std::string> warnings;  ///< the reader's and the geometry report's
    MeshPostReport post;
    double loadSeconds = 0, extractSeconds = 0;  ///< extractSeconds includes post-processing
};

/// Checks the post-processing options (the message names the option as the CLI spells it).
Status checkMeshPostOptions(const MeshPostOptions& post);

/// Largest component, smoothing and decimation, in that order; @p report (optional) is filled.
/// @p progress gets the fraction of the post-processing done and the stage.
Result<geom::TriangleMesh> postProcessMesh(geom::TriangleMesh mesh, const MeshPostOptions& post, MeshPostReport* report = nullptr,
                                           const std::function<bool(double, const char*)>& progress = {});

/// The pipeline on a volume in memory (the application's path).
Result<IsoPipelineResult> isosurfacePipeline(const Volume& volume, const IsoPipelineOptions& options);

/// Whether isosurfacePipeline(path, read, ...) streams the file: its layout (one volume of a 4-D
/// file: read.volumeIndex) when the file can be streamed and its volume is over read.budget (a 4-D
/// file's one volume; a 3-D file's volume with the engine's working memory, needsStreaming);
/// nullopt when the pipeline reads it whole (it fits, or it cannot be streamed).
std::optional<RawVolumeLayout> streamingLayout(const std::filesystem::path& path, const ReadOptions& read);

/// The pipeline on a file or DICOM folder: streamed when the file can be streamed (uncompressed
/// NIfTI, NRRD raw, MetaImage raw; one volume of a 4-D file) and its volume is over the budget,
/// else read whole with @p read (whose budget, threads, series and volume index apply). Failures name
/// the path. A 2-D image not placed in patient space is refused.
Result<IsoPipelineResult> isosurfacePipeline(const std::filesystem::path& path, const ReadOptions& read, const IsoPipelineOptions& options);

}  // namespace isolab::volume
