# pvbatch script of the ParaView test and benchmark (tests/paraview, bench/iso_mpi): on every rank
# (pvbatch --mpi --symmetric) the Isolab plugin reads VOLUME, extracts its piece of the MC33
# isosurface at LEVEL, the pieces are welded on rank 0 (Isolab Merge Pieces), which writes the merged
# mesh as binary PLY to OUT and its mesh report as JSON to OUT.json. Each rank prints its piece's
# triangles, its seconds from the reader to the merge and its peak resident memory (VmHWM), which
# bench/iso_mpi reads.
#   pvbatch [--mpi --symmetric] iso_mpi.py PLUGIN VOLUME LEVEL OUT [THREADS]   (threads per rank, default 1)
import json
import sys
import time

from paraview.simple import LoadPlugin, OpenDataFile, UpdatePipeline
from paraview import servermanager
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline
from vtkmodules.vtkIOPLY import vtkPLYWriter
from vtkmodules.vtkParallelCore import vtkMultiProcessController

plugin, volume, level, out = sys.argv[1], sys.argv[2], float(sys.argv[3]), sys.argv[4]
threads = int(sys.argv[5]) if len(sys.argv) > 5 else 1
LoadPlugin(plugin, remote=False, ns=globals())
controller = vtkMultiProcessController.GetGlobalController()
rank = controller.GetLocalProcessId() if controller else 0
ranks = controller.GetNumberOfProcesses() if controller else 1


def status_bytes(key):
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith(key):
                return int(line.split()[1]) * 1024
    return 0


base = status_bytes("VmRSS:")  # pvbatch, Python and the plugin loaded, before any data
start = time.monotonic()
reader = IsolabVolumeReader(FileName=volume)
iso = IsolabIsosurface(Input=reader, Level=level, Threads=threads)
merged = IsolabMergePieces(Input=iso)
report = IsolabMeshReport(Input=merged)
report.UpdatePipeline()

piece = iso.GetClientSideObject().GetOutputDataObject(0)
print("rank %d of %d: piece of %d triangles, %.3f s, peak %d bytes, base %d bytes"
      % (rank, ranks, piece.GetNumberOfCells(), time.monotonic() - start, status_bytes("VmHWM:"), base), flush=True)
if rank == 0:
    mesh = merged.GetClientSideObject().GetOutputDataObject(0)
    if mesh is None or mesh.GetNumberOfCells() == 0:
        sys.exit("iso_mpi.py: no merged surface of %s at level %g (see the errors above)" % (volume, level))
    writer = vtkPLYWriter()
    writer.SetFileName(out)
    writer.SetFileTypeToBinary()
    writer.SetInputData(mesh)
    if not writer.Write():
        sys.exit("iso_mpi.py: cannot write " + out)
    table = report.GetClientSideObject().GetOutputDataObject(0)
    row = {table.GetColumnName(c): table.GetValue(0, c).ToDouble() for c in range(table.GetNumberOfColumns())}
    row["ranks"] = ranks
    # What the reader said about the geometry (rank 0's slab carries the whole volume's).
    image = reader.GetClientSideObject().GetOutputDataObject(0)
    fd = image.GetFieldData()
    g = fd.GetArray("IsolabGeometry")
    lines = fd.GetAbstractArray("IsolabGeometryReport")
    row["geometry"] = {
        "isolab": [g.GetValue(i) for i in range(g.GetNumberOfValues())],
        "image_spacing": list(image.GetSpacing()), "image_origin": list(image.GetOrigin()),
        "image_direction": [image.GetDirectionMatrix().GetElement(r, c) for r in range(3) for c in range(3)],
        "whole_extent": list(reader.GetClientSideObject().GetOutputInformation(0).Get(vtkStreamingDemandDrivenPipeline.WHOLE_EXTENT())),
        "slice_positions": fd.GetArray("IsolabSlicePositions") is not None,
        "report": [lines.GetValue(i) for i in range(lines.GetNumberOfValues())]}
    with open(out + ".json", "w") as f:
        json.dump(row, f)
    print(json.dumps(row), flush=True)
