"""Distributed Fusion Volume rendering (issue 6): `mpiexec -n N pvbatch` renders the fused
phantom split into per-rank pieces, ParaView's ordered compositing (IceT, ranks blended in
visibility order) puts the pieces together, and the picture must match the serial one.

Run by ctest under a private Xvfb as
    pvpython test_parallel_fusion_volume.py --plugin ... --data ... --output DIR [--ranks 2 3]
The driver (this process, serial):
  1. fuses the phantom (MultimodalHeadPhantom -> InformationFusion) and writes the fused
     image to DIR/fused.vti (XMLImageDataWriter, binary: Debian 12's expat cannot read
     appended raw data);
  2. renders that file, read by XMLImageDataReader, in every view of VIEWS (serial.*.png);
  3. runs `mpiexec -n N pvbatch` of this script with --render-only for each N, where the
     reader hands each rank its own sub-extent, and renders the same views (nN.*.png);
  4. compares each parallel picture with the serial one.
The input is built serially and read back because the fusion filter itself does not yet
produce per-rank pieces: the reader does (vtkExtentTranslator's split, in which
neighbouring pieces share their boundary layer of points).
"""
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # also under mpiexec pvbatch
from infofusion_fusion_volume import (SIZE, aim, black_view, crop_top_half,  # noqa: E402
                                      phantom_transfer_functions, screenshot, show_fusion_volume)


def make_input(simple, path):
    phantom = MultimodalHeadPhantom(Dimensions=[96, 96, 72], Spacing=[2.0, 2.0, 2.0])  # noqa: F821
    fusion = InformationFusion(InputA=simple.OutputPort(phantom, 0),  # noqa: F821
                               InputB=simple.OutputPort(phantom, 1))
    fusion.UpdatePipeline()
    writer = simple.XMLImageDataWriter(Input=fusion, FileName=path)
    writer.DataMode = "Binary"
    writer.UpdatePipeline()
    simple.Delete(writer)
    # 3 x 3 x 3 points around the top of the skull: 2 cells an axis, so that of 3 ranks
    # one gets an empty piece.
    tiny = simple.ExtractSubset(Input=fusion, VOI=[46, 48, 46, 48, 66, 68])
    writer = simple.XMLImageDataWriter(Input=tiny, FileName=tiny_path(path))
    writer.DataMode = "Binary"
    writer.UpdatePipeline()
    simple.Delete(writer)
    simple.Delete(tiny)
    simple.Delete(fusion)
    simple.Delete(phantom)


def tiny_path(vti):
    return os.path.splitext(vti)[0] + "_tiny.vti"


def render_views(simple, vti, output, prefix, jitter=1):
    """Renders every view of the fused file (and "tiny", its 3 x 3 x 3 points at the
    skull); returns {view name: figures}."""
    figures = render_fused(simple, vti, output, prefix, jitter)
    figures.update(render_fused(simple, tiny_path(vti), output, prefix, jitter, tiny=True))
    return figures


def render_fused(simple, vti, output, prefix, jitter, tiny=False):
    reader = simple.XMLImageDataReader(FileName=[vti])
    reader.PointArrayStatus = ["CT", "MR_T1", "Source"]
    reader.UpdatePipeline()
    bounds = reader.GetDataInformation().GetBounds()

    view = black_view(simple, SIZE)
    rep = show_fusion_volume(simple, reader, view)
    rep.FusionJittering = jitter
    # The transfer functions and camera of test_fusion_volume_representation.py.
    _, _, lut_b, opacity_b = phantom_transfer_functions(simple)
    if tiny:
        centre = [0.5 * (bounds[2 * i] + bounds[2 * i + 1]) for i in range(3)]
        aim(simple, view, [centre[0] - 8.0, centre[1] + 10.0, centre[2] + 5.0], centre)
    else:
        aim(simple, view)

    def setup_transfer_functions():
        rep.LookupTableB = lut_b
        rep.ScalarOpacityFunctionB = opacity_b
        rep.FusionColorMode = "Transfer Functions"
        rep.Shade = 0
        rep.UseCropping = 0

    def setup_cropped_z():  # the top half cropped away, as in the serial baseline
        setup_transfer_functions()
        crop_top_half(rep, bounds)

    def setup_cropped_x():  # x below the middle: a plane across the pieces' split
        setup_transfer_functions()
        rep.UseCropping = 1
        rep.CroppingOrigin = [0.5 * bounds[0], 0.0, 0.0]
        rep.CroppingScale = [0.5, 1.0, 1.0]

    def setup_red_green():
        setup_transfer_functions()
        rep.FusionColorMode = "Red-Green"

    def setup_defaults_shaded():  # B's default transfer functions span B's (global) range
        setup_transfer_functions()
        rep.LookupTableB = None
        rep.ScalarOpacityFunctionB = None
        rep.FusionColorMode = "Red-Green"
        rep.Shade = 1

    views = [("transfer_functions", setup_transfer_functions), ("cropped_z", setup_cropped_z),
             ("cropped_x", setup_cropped_x), ("red_green", setup_red_green),
             ("defaults_shaded", setup_defaults_shaded)]
    if tiny:
        views = [("tiny", setup_red_green)]
    figures = {}
    for name, setup in views:
        setup()
        path = screenshot(simple, view, output, f"{prefix}.{name}", SIZE)
        rep.SMProxy.UpdatePropertyInformation()
        figures[name] = {"png": path, "rays": int(rep.GetPropertyValue("FusionLastRayCount")),
                         "hits": int(rep.GetPropertyValue("FusionLastHitRayCount"))}
    simple.Delete(rep)
    simple.Delete(view)
    simple.Delete(reader)
    return figures


def parse(argv=None):
    import argparse
    parser = argparse.ArgumentParser()
    parser.add_argument("--plugin", required=True)
    parser.add_argument("--data", required=True)
    parser.add_argument("--output", required=True)
    parser.add_argument("--ranks", type=int, nargs="+", default=[2, 3])
    parser.add_argument("--render-only", metavar="VTI", help="(pvbatch) render VTI and stop")
    parser.add_argument("--prefix", default="serial")
    parser.add_argument("--jitter", type=int, default=1, help="FusionJittering (diagnosis)")
    parser.add_argument("--mpiexec", default="mpiexec")
    parser.add_argument("--pvbatch", default="pvbatch")
    return parser.parse_args(argv)


def render_only(args):
    """Under mpiexec pvbatch: this runs on rank 0; the pipeline runs on every rank."""
    from paraview import servermanager, simple
    simple.LoadPlugin(args.plugin, ns=globals())
    ranks = servermanager.vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()
    figures = render_views(simple, args.render_only, args.output, args.prefix, args.jitter)
    with open(os.path.join(args.output, f"{args.prefix}.json"), "w") as f:
        json.dump({"ranks": ranks, "views": figures}, f, indent=1)


def main():
    args = parse()
    if args.render_only:
        render_only(args)
        return
    from infofusion_images import compare, difference, read_png
    from infofusion_testing import Checker
    from paraview import simple
    check = Checker()
    os.makedirs(args.output, exist_ok=True)
    simple.LoadPlugin(args.plugin, ns=globals())
    vti = os.path.join(args.output, "fused.vti")
    make_input(simple, vti)
    serial = render_views(simple, vti, args.output, "serial", args.jitter)

    # The parallel runs get a clean environment: no MPI variables of this process.
    env = {k: v for k, v in os.environ.items()
           if not k.startswith(("OMPI_", "PMIX_", "PMI_", "HYDRA_", "MPI_LOCALNRANKS"))}
    env.setdefault("INFOFUSION_NUM_THREADS", "1")
    for n in args.ranks:
        prefix = f"n{n}"
        command = [args.mpiexec, "--allow-run-as-root", "--oversubscribe", "-n", str(n), args.pvbatch,
                   "--force-offscreen-rendering", os.path.abspath(__file__), "--plugin", args.plugin,
                   "--data", args.data, "--output", args.output, "--render-only", vti,
                   "--prefix", prefix, "--jitter", str(args.jitter)]
        log_path = os.path.join(args.output, f"{prefix}.log")
        with open(log_path, "w") as log:
            try:
                rc = subprocess.run(command, stdout=log, stderr=subprocess.STDOUT, env=env,
                                    timeout=300).returncode
            except subprocess.TimeoutExpired:
                rc = "timeout"
        with open(log_path) as log:
            text = log.read()
        errors = [line for line in text.splitlines()
                  if any(word in line for word in ("ERR|", "ERROR", "Error", "WARN|", "Warning"))]
        check.check(rc == 0, f"mpiexec -n {n} pvbatch exits with 0 (got {rc}; see {log_path})")
        check.check(not errors, f"-n {n}: no errors in {log_path}: {errors[:3]}")
        try:
            with open(os.path.join(args.output, f"{prefix}.json")) as f:
                result = json.load(f)
        except OSError:
            check.check(False, f"-n {n} wrote its figures")
            continue
        check.check(result["ranks"] == n, f"pvbatch ran on {n} ranks (it says {result['ranks']})")
        for name, figures in serial.items():
            a = read_png(figures["png"])
            b = read_png(result["views"][name]["png"])
            # The serial baseline tolerance (24 levels on at most 0.5 % of the pixels, a mean
            # under 1 level): compositing 8-bit pieces and the pieces' early termination move
            # pixels by a few levels, a seam or a misplaced piece by far more.
            comparison = compare(a, b)
            diff = difference(a, b)
            foreground = (a.max(axis=-1) > 8)
            print(f"-n {n} {name}: {comparison}; mean on the head "
                  f"{diff[foreground].mean():.3f}, 99.9th percentile {sorted(diff.ravel())[int(0.999 * diff.size)]}; "
                  f"rank 0's rays met {result['views'][name]['hits']} times, serial {figures['hits']}")
            check.check(foreground.mean() > 0.05, f"{name}: the serial picture shows the volume "
                        f"({100 * foreground.mean():.1f}% of the pixels)")
            check.check(comparison.ok, f"-n {n} {name} matches the serial picture: {comparison}")
            if name in ("transfer_functions", "red_green"):  # uncropped: rank 0 has a part
                check.check(0 < result["views"][name]["hits"] < figures["hits"],
                            f"-n {n} {name}: rank 0 renders only its piece (its rays met it "
                            f"{result['views'][name]['hits']} times, the whole image's "
                            f"{figures['hits']})")
    check.close()


if __name__ == "__main__":
    main()
