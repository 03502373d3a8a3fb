"""Time and peak resident memory of one rank's half of a large phantom pair: piece
`--piece` of `--pieces` of a Dimensions phantom, made the way a distributed run makes it
(CAN_PRODUCE_SUB_EXTENT). Not a ctest entry (it needs ~2 GB and minutes); run as
  pvpython Testing/Python/measure_phantom_half.py --plugin <InfoFusion.so> [--dimensions 1024 1024 256]
"""
import argparse
import resource
import time

parser = argparse.ArgumentParser()
parser.add_argument("--plugin", required=True)
parser.add_argument("--dimensions", type=int, nargs=3, default=[1024, 1024, 256])
parser.add_argument("--piece", type=int, default=0)
parser.add_argument("--pieces", type=int, default=2)
args = parser.parse_args()

from paraview import simple  # noqa: E402
from vtkmodules.vtkCommonCore import vtkInformation, vtkInformationVector  # noqa: E402
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as sddp  # noqa: E402

simple.LoadPlugin(args.plugin, ns=globals())
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
phantom = MultimodalHeadPhantom(Dimensions=args.dimensions)  # noqa: F821
alg = phantom.GetClientSideObject()
alg.UpdateInformation()
requests = vtkInformationVector()
info = vtkInformation()
info.Set(sddp.UPDATE_PIECE_NUMBER(), args.piece)
info.Set(sddp.UPDATE_NUMBER_OF_PIECES(), args.pieces)
info.Set(sddp.UPDATE_NUMBER_OF_GHOST_LEVELS(), 0)
requests.Append(info)
requests.Append(vtkInformation())
start = time.perf_counter()
alg.Update(0, requests)
seconds = time.perf_counter() - start
ct = alg.GetOutputDataObject(0)
mr = alg.GetOutputDataObject(1)
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(f"phantom {args.dimensions}, piece {args.piece} of {args.pieces}: CT extent {ct.GetExtent()}, "
      f"MR extent {mr.GetExtent()}, {ct.GetNumberOfPoints()} voxels per port")
print(f"time {seconds:.1f} s; peak RSS {peak / 1024:.0f} MiB (before the phantom {before / 1024:.0f} MiB); "
      f"arrays {(ct.GetActualMemorySize() + mr.GetActualMemorySize()) / 1024:.0f} MiB as VTK counts them "
      f"(Label and LabelFraction, shared by the two ports, counted twice)")
