# pvbatch script of the ParaView test and benchmark (tests/paraview, bench/iso_mpi): on every rank
# (pvbatch --mpi --symmetric) the Isolab plugin reads VOLUME, extracts its piece of the MC33
# isosurface at LEVEL, the pieces are welded on rank 0 (Isolab Merge Pieces), which writes the merged
# mesh as binary PLY to OUT and its mesh report as JSON to OUT.json.
#   pvbatch [--mpi --symmetric] iso_mpi.py PLUGIN VOLUME LEVEL OUT
import json
import sys

from paraview.simple import LoadPlugin, OpenDataFile, UpdatePipeline
from paraview import servermanager
from vtkmodules.vtkIOPLY import vtkPLYWriter
from vtkmodules.vtkParallelCore import vtkMultiProcessController

plugin, volume, level, out = sys.argv[1], sys.argv[2], float(sys.argv[3]), sys.argv[4]
LoadPlugin(plugin, remote=False, ns=globals())
controller = vtkMultiProcessController.GetGlobalController()
rank = controller.GetLocalProcessId() if controller else 0
ranks = controller.GetNumberOfProcesses() if controller else 1

reader = IsolabVolumeReader(FileName=volume)
iso = IsolabIsosurface(Input=reader, Level=level, Threads=1)
merged = IsolabMergePieces(Input=iso)
report = IsolabMeshReport(Input=merged)
report.UpdatePipeline()

piece = iso.GetClientSideObject().GetOutputDataObject(0)
print("rank %d of %d: piece of %d triangles" % (rank, ranks, piece.GetNumberOfCells()), flush=True)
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
    with open(out + ".json", "w") as f:
        json.dump(row, f)
    print(json.dumps(row), flush=True)
