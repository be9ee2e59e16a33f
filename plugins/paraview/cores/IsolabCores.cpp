// libisolab_cores.so: the parts of libvolume and libgeom that the ParaView plugin calls, and what
// they need. Taking the address of each entry point here makes the linker pull exactly those
// objects (and their dependencies) out of the static archives, and --as-needed drops the shared
// libraries nothing pulled in (DICOM networking, SEG export, sparse volumes), so a ParaView process
// loads and relocates no more than it uses. A function the plugin starts to call goes in this list;
// the plugin links with --no-undefined, so a missing one fails its build, not its loading.
#include "isolab/geom/MeshMetrics.h"
#include "isolab/volume/IsoPieces.h"
#include "isolab/volume/MemoryBudget.h"
#include "isolab/volume/RawVolumeFile.h"
#include "isolab/volume/VolumeIO.h"

namespace iv = isolab::volume;
namespace ig = isolab::geom;

namespace {

template <class F> const void* entry(F* f) { return reinterpret_cast<const void*>(f); }

/// MemoryBudget::check is a member: called through a free function so that its object is pulled too.
isolab::Status checkBudget(const iv::MemoryBudget& budget, uint64_t count, uint64_t elementBytes, const std::string& what) {
    return budget.check(count, elementBytes, what);
}

}  // namespace

extern "C" __attribute__((visibility("default"), used)) const void* const isolab_cores_entry_points[] = {
    entry(&iv::readVolume),
    entry(&iv::volumeFormatFromPath),
    entry(&iv::readRawVolumeLayout),
    entry(&iv::readRawSlab),
    entry(&iv::readRawSlices),
    entry(&iv::Volume::allocate),
    entry(&iv::scalarTypeName),
    entry(&iv::bytesPerVoxel),
    entry(&iv::pieceExtent),
    entry(static_cast<isolab::Result<iv::IsoPiece> (*)(const void*, iv::ScalarType, int64_t, int64_t, const iv::VolumeGeometry&, const iv::Dims&,
                                                        const iv::IsoOptions&, int64_t, int64_t)>(&iv::extractPiece)),
    entry(&iv::mergePieces),
    entry(&ig::analyseTopology),
    entry(&ig::surfaceAreaMm2),
    entry(&ig::enclosedVolumeMm3),
    entry(&checkBudget),
};

extern "C" __attribute__((visibility("default"))) const char* isolab_cores_version() { return ISOLAB_CORES_VERSION; }
