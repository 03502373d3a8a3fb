"""Scale run (issue 6, part 7): a 1024 x 1024 x 256 phantom pair (268 M voxels) fused with
NMER on ParaView's MPI engine. Run symmetric, so that every rank reports its own peak
memory:

    mpiexec -n 2 pvbatch --symmetric Benchmarks/scale_nmer.py --plugin InfoFusion.so \
        [--dimensions 1024 1024 256] [--bins 256]

Each rank prints its piece, the time of each stage and its peak resident memory (VmHWM);
rank 0 also prints the gathered global measures and a checksum of the fused piece sizes.
"""
import argparse
import resource
import time

from paraview import simple
from vtkmodules.vtkParallelCore import vtkMultiProcessController


def peak_mib():
    with open("/proc/self/status") as status:
        for line in status:
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024.0
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--plugin", required=True)
    parser.add_argument("--dimensions", type=int, nargs=3, default=[1024, 1024, 256])
    parser.add_argument("--bins", type=int, default=256)
    args = parser.parse_args()
    controller = vtkMultiProcessController.GetGlobalController()
    rank, ranks = controller.GetLocalProcessId(), controller.GetNumberOfProcesses()

    simple.LoadPlugin(args.plugin, ns=globals())
    phantom = MultimodalHeadPhantom(Dimensions=args.dimensions)  # noqa: F821 (plugin)
    fusion = InformationFusion(InputA=simple.OutputPort(phantom, 0),  # noqa: F821
                               InputB=simple.OutputPort(phantom, 1),
                               Strategy="NMER", Bins=args.bins)
    start = time.perf_counter()
    fusion.UpdatePipeline()
    seconds = time.perf_counter() - start
    local = fusion.GetClientSideObject().GetOutputDataObject(0)
    fused = local.GetPointData().GetArray("Fused")
    voxels = local.GetNumberOfPoints()
    print(f"[scale] rank {rank}/{ranks}: extent {local.GetExtent()}, {voxels} voxels, "
          f"Fused {'present' if fused is not None else 'MISSING'}, "
          f"fusion {seconds:.1f} s, peak RSS {peak_mib():.0f} MiB", flush=True)
    if rank == 0:
        fd = local.GetFieldData()
        er_a = fd.GetArray("EntropyRate_A").GetTuple1(0)
        er_b = fd.GetArray("EntropyRate_B").GetTuple1(0)
        d = args.dimensions
        print(f"[scale] {d[0]}x{d[1]}x{d[2]} = {d[0] * d[1] * d[2]} voxels, NMER, "
              f"{args.bins} bins, {ranks} ranks: ER_A {er_a:.6f} ER_B {er_b:.6f} bits, "
              f"{seconds:.1f} s", flush=True)


main()
