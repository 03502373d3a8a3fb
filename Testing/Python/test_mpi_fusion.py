"""Distributed execution on ParaView's MPI engine (issue 6, part 5).

`mpiexec -n N pvbatch` runs the fusion with each of the 20 rule strategies (SPEC 6's 16 and
SPEC 11's MI2 NMI2 MI3 NMI3), each rank computing
its own piece (histograms, ranges and collapse quantiles reduced over the ranks, the block
measures reading 2 ghost voxels), and writes the pieces as one parallel .pvti. This
driver, in serial pvpython, computes the same fusions in one process and checks that the
gathered output equals the serial one exactly: every point array byte for byte, and the
global measures in field data.

Configurations: the stroke T1/FLAIR pair and a 128 x 128 x 96 phantom on 2 ranks (all 20
strategies); a phantom of 3 slices on 4 ranks, and a 2 x 2 x 3 image on 3 ranks, where a
rank owns no voxel (10 strategies: every measure and threshold rule).

    pvpython test_mpi_fusion.py --plugin InfoFusion.so --data ../shared/data --output out/
The same file is the worker: pvbatch test_mpi_fusion.py --worker <config> ...
"""
import hashlib
import os
import subprocess
import sys
import time

from infofusion_testing import Checker, check_same_hashes, fetch_image, parse_args
import infofusion_rules as rules

# (label, ranks, dataset): dataset is "stroke", "wavelet" or phantom dimensions.
CONFIGS = [
    ("stroke", 2, "stroke"),
    ("phantom", 2, [128, 128, 96]),
    ("slab", 4, [24, 24, 3]),      # 3 slices, 4 ranks
    ("tiny", 3, "wavelet"),        # 2 x 2 x 3 voxels, 2 cells: a rank owns no voxel
]
# All 20 strategies on the stroke pair and the phantom; on the small edge cases one of
# each measure (CE, MI, ER, EE, I2, I3), normalized or not, with each threshold rule.
EDGE_STRATEGIES = ["MCE", "NMMI", "NMER", "MEE", "CELTT", "MIMTT", "ERMTT", "EELTT", "MI2", "NMI3"]


def strategies_of(label):
    # AUTO (the default) last, with the default automatic foreground of every run: its
    # background fill spans the ranks.
    return (rules.STRATEGIES if label in ("stroke", "phantom") else EDGE_STRATEGIES) + ["AUTO"]
SETTINGS = {"Bins": 64, "AutomaticThreshold": 1}
FIELDS = ["H_A", "H_B", "H_AB", "MI_AB", "H_B_given_A", "H_A_given_B", "EntropyRate_A",
          "EntropyRate_B", "ErasureEntropy_A", "ErasureEntropy_B", "ThresholdUsed",
          "OverlapFraction", "ForegroundFraction"]


def extra(parser):
    parser.add_argument("--worker", help="run as the pvbatch worker of this configuration")
    parser.add_argument("--mpiexec", default="mpiexec")
    parser.add_argument("--pvbatch", default="pvbatch")
    parser.add_argument("--only", help="run only this configuration")
    parser.add_argument("--reuse", action="store_true",
                        help="compare the .pvti files already written (no mpiexec)")


def pipeline(simple, ns, args, dataset):
    if dataset == "stroke":
        a = simple.OpenDataFile(os.path.join(args.data, "stroke_T1.nii.gz"))
        b = simple.OpenDataFile(os.path.join(args.data, "stroke_FLAIR.nii.gz"))
        return a, b
    if dataset == "wavelet":
        # ParaView's own source (the phantom needs 3 voxels a side), and a function of it.
        a = simple.Wavelet(WholeExtent=[0, 1, 0, 1, 0, 2])
        b = simple.Calculator(Input=a, ResultArrayName="B", Function="sin(RTData/10)")
        return a, b
    phantom = ns["MultimodalHeadPhantom"](Dimensions=dataset)
    return simple.OutputPort(phantom, 0), simple.OutputPort(phantom, 1)


# (CollapseMinA, CollapseMaxA, CollapseMinB, CollapseMaxB), by strategy: consecutive
# strategies of one measure (MCE then NMCE, ...) change only the collapse, which reuses the
# raw maps' kept statistics (range and radix histogram, global over the ranks).
COLLAPSES = [(5.0, 2.0, 1.0, 10.0), (0.0, 0.0, 0.0, 3.0), (12.0, 0.0, 4.0, 0.0)]


def configure(fusion, strategy):
    fusion.Strategy = strategy
    fusion.ReferenceModel = "B" if strategy.endswith("LTT") else "A"
    collapse = COLLAPSES[(rules.STRATEGIES + ["AUTO"]).index(strategy) % len(COLLAPSES)]
    fusion.CollapseMinA, fusion.CollapseMaxA, fusion.CollapseMinB, fusion.CollapseMaxB = collapse


def worker(args, label):
    from paraview import simple

    simple.LoadPlugin(args.plugin, ns=globals())
    if label == "bad":
        # A refusal under MPI: every rank reports it and the job ends (no rank hangs in a
        # reduction the others never reach).
        phantom = MultimodalHeadPhantom(Dimensions=[32, 32, 24])  # noqa: F821
        fusion = InformationFusion(InputA=simple.OutputPort(phantom, 0),  # noqa: F821
                                   InputB=simple.OutputPort(phantom, 1), Bins=1)
        simple.SaveData(os.path.join(args.output, "bad.pvti"), proxy=fusion, DataMode="Binary")
        print("[mpi] bad: finished", flush=True)
        return
    dataset = {c[0]: c[2] for c in CONFIGS}[label]
    a, b = pipeline(simple, globals(), args, dataset)
    fusion = InformationFusion(InputA=a, InputB=b, **SETTINGS)  # noqa: F821 (plugin)
    for strategy in strategies_of(label):
        configure(fusion, strategy)
        start = time.perf_counter()
        simple.SaveData(os.path.join(args.output, f"{label}_{strategy}.pvti"), proxy=fusion,
                        DataMode="Binary")
        print(f"[mpi] {label} {strategy}: {time.perf_counter() - start:.3f} s", flush=True)
    if label == "phantom":
        quantized = IntensityQuantization(Input=a, Bins=64)  # noqa: F821
        simple.SaveData(os.path.join(args.output, f"{label}_quantized.pvti"), proxy=quantized,
                        DataMode="Binary")


def mpi_environment():
    """This pvpython initialized MPI as a singleton, which put Open MPI's variables in its
    environment; an mpiexec started with them thinks it runs inside a job and exits 1."""
    env = {k: v for k, v in os.environ.items()
           if not k.startswith(("OMPI_", "PMIX_", "OPAL_", "ORTE_", "HYDRA_", "PMI_"))}
    env["INFOFUSION_NUM_THREADS"] = "1"
    return env


def hashes(image):
    out = {}
    pd = image.GetPointData()
    for i in range(pd.GetNumberOfArrays()):
        array = pd.GetArray(i)
        from vtkmodules.util import numpy_support
        values = numpy_support.vtk_to_numpy(array)
        out[array.GetName()] = (str(values.dtype), values.shape,
                                hashlib.sha256(values.tobytes()).hexdigest())
    out["extent"] = tuple(image.GetExtent())
    return out


def fields(image):
    fd = image.GetFieldData()
    values = {}
    for name in FIELDS:
        array = fd.GetArray(name)
        if array is not None:
            values[name] = array.GetTuple1(0)
    return values


def main():
    args = parse_args(extra)
    if args.worker:
        worker(args, args.worker)
        return
    from paraview import simple

    simple.LoadPlugin(args.plugin, ns=globals())
    check = Checker()
    compared = 0
    if not args.only or args.only == "bad":
        command = [args.mpiexec, "--allow-run-as-root", "--oversubscribe", "-n", "2",
                   args.pvbatch, "--force-offscreen-rendering", os.path.abspath(__file__),
                   "--plugin", args.plugin, "--data", args.data, "--output", args.output,
                   "--worker", "bad"]
        run = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                             text=True, timeout=300, env=mpi_environment())
        refusals = run.stdout.count("the number of bins must be from 2 to 4096, got 1")
        check.check(refusals >= 2, f"bad: both ranks report the bin count ({refusals} seen):\n"
                    + run.stdout[-2000:])
        check.check("[mpi] bad: finished" in run.stdout,
                    "bad: the script went on after the refusal (no rank hung)")
    for label, ranks, dataset in CONFIGS:
        if args.only and label != args.only:
            continue
        if dataset == "stroke" and not check.has_data(args, label, "stroke_T1.nii.gz",
                                                      "stroke_FLAIR.nii.gz"):
            continue
        command = [args.mpiexec, "--allow-run-as-root", "--oversubscribe", "-n", str(ranks),
                   args.pvbatch, "--force-offscreen-rendering", os.path.abspath(__file__),
                   "--plugin", args.plugin, "--data", args.data, "--output", args.output,
                   "--worker", label]
        start = time.perf_counter()
        run = subprocess.CompletedProcess(command, 0, "") if args.reuse else subprocess.run(
            command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                             text=True, timeout=900,
                             env=mpi_environment())
        seconds = time.perf_counter() - start
        log = run.stdout
        with open(os.path.join(args.output, f"{label}.log"), "w") as f:
            f.write(log)
        print(f"[mpi] {label}: mpiexec -n {ranks} pvbatch, {len(strategies_of(label))} "
              f"strategies, {seconds:.1f} s")
        check.check(run.returncode == 0, f"{label}: mpiexec exited with {run.returncode}:\n"
                    + log[-3000:])
        check.check("ERR|" not in log and "ERROR" not in log,
                    f"{label}: the MPI run reported an error:\n" + log[-3000:])

        a, b = pipeline(simple, globals(), args, dataset)
        fusion = InformationFusion(InputA=a, InputB=b, **SETTINGS)  # noqa: F821
        for strategy in strategies_of(label):
            configure(fusion, strategy)
            serial = fetch_image(fusion)
            path = os.path.join(args.output, f"{label}_{strategy}.pvti")
            if not os.path.exists(path):
                check.check(False, f"{label} {strategy}: {path} was not written")
                continue
            reader = simple.OpenDataFile(path)
            gathered = fetch_image(reader)
            compared += check_same_hashes(check, f"{label} {strategy}", hashes(gathered), hashes(serial),
                                          f"the {ranks}-rank output", "the serial one")
            serial_fields, gathered_fields = fields(serial), fields(gathered)
            for name, value in serial_fields.items():
                compared += 1
                check.check(gathered_fields.get(name) == value,
                            f"{label} {strategy} field {name}: {gathered_fields.get(name)} on "
                            f"{ranks} ranks, {value} serially")
            simple.Delete(reader)
        simple.Delete(fusion)
        if label == "phantom":
            quantized = IntensityQuantization(Input=a, Bins=64)  # noqa: F821
            reader = simple.OpenDataFile(os.path.join(args.output, f"{label}_quantized.pvti"))
            mine, theirs = hashes(fetch_image(quantized)), hashes(fetch_image(reader))
            compared += len(mine)
            check.check(mine == theirs, f"{label} IntensityQuantization: the {ranks}-rank "
                        f"bins differ from the serial ones ({theirs} vs {mine})")
            simple.Delete(reader)
    print(f"[mpi] {compared} arrays and global values compared, serial against distributed")
    check.close()


if __name__ == "__main__":
    main()
