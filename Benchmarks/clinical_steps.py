"""Issue 14: the steps a GUI Apply makes, timed through the proxies on a clinical-size pair.

    pvpython Benchmarks/clinical_steps.py --plugin <build>/lib/paraview-5.11/plugins/InfoFusion/InfoFusion.so
        [--data ../shared/data] [--workload stroke|phantom] [--dimensions 512 512 300]
        [--work /tmp] [--strategies AUTO NMER] [--threads 2]

Workloads:
  stroke   stroke_T1 and stroke_FLAIR (124x160x140, uint8) resampled with ParaView's
           ResampleToImage to --dimensions (default 512x512x300, 78.6 M voxels) and written
           once as int16 NIfTI (.nii.gz) into --work (kept for later runs; not timed, in a
           process of its own). The steps then read them with the plugin's
           MedicalImageReader, as a user would.
  phantom  the MultimodalHeadPhantom pair at --dimensions (e.g. 256 256 150); its CT and MR
           ports take the place of the two reads.

Steps, each timed and followed by the process's peak resident memory (ru_maxrss): each read
(UpdatePipeline), ParaView's data information of each input (vtkSMSourceProxy::
GetDataInformation, what the GUI asks after every Apply: the range and finite range of every
array, each component and, for several components, the magnitude), then for each strategy
a fresh InformationFusion's first execution and the data information of its output (and the
same asked again, which ParaView keeps). The fusion is deleted before the next strategy.

INFOFUSION_RANGE_CACHE=0 in the environment turns off the ranges the plugin's filters and
reader leave in their arrays' information (vtkFusionOutput::CacheRanges): the figures from
before. Each output's data information is summarised by a SHA-256 of its arrays' ranges, so
that runs with and without the cache can be compared (they must agree).
The last line is the JSON of every step.
"""
import argparse
import gzip
import hashlib
import json
import os
import resource
import struct
import sys
import time

from paraview import simple


def peak_mib():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


STEPS = []


def step(name, seconds, **extra):
    record = {"step": name, "seconds": round(seconds, 4), "peak_rss_mib": round(peak_mib(), 1)}
    record.update(extra)
    STEPS.append(record)
    detail = "".join(f", {k} {v}" for k, v in extra.items())
    print(f"[clinical] {name:<44s} {seconds:8.3f} s   peak RSS {record['peak_rss_mib']:8.1f} MiB"
          f"{detail}", flush=True)


def timed(function):
    start = time.perf_counter()
    result = function()
    return result, time.perf_counter() - start


def timed_cpu(function):
    """Wall seconds and the process's CPU seconds (all its threads: the ray caster's, or
    llvmpipe's for ParaView's Volume) of one call. On a loaded machine the CPU seconds
    over the threads used estimate the wall time the frame would take unloaded."""
    cpu = time.process_time()
    result, seconds = timed(function)
    return result, seconds, time.process_time() - cpu


def huge_pages_mib():
    """The process's anonymous memory in transparent huge pages (Linux), MiB."""
    try:
        with open("/proc/self/smaps_rollup") as f:
            for line in f:
                if line.startswith("AnonHugePages:"):
                    return round(int(line.split()[1]) / 1024.0, 1)
    except OSError:
        pass
    return None


def information_digest(info):
    """SHA-256 over every point array's name, type and component ranges (range and finite
    range, the magnitude first) as the data information gives them."""
    h = hashlib.sha256()
    pdi = info.GetPointDataInformation()
    for i in range(pdi.GetNumberOfArrays()):
        ai = pdi.GetArrayInformation(i)
        h.update(f"{ai.GetName()}:{ai.GetDataType()}:{ai.GetNumberOfComponents()}".encode())
        for c in range(-1, ai.GetNumberOfComponents()):
            h.update(struct.pack("<4d", *ai.GetComponentRange(c), *ai.GetComponentFiniteRange(c)))
    return h.hexdigest()[:16], pdi.GetNumberOfArrays()


def data_information(proxy, port, label):
    """The GUI's call after an Apply: gathers the output's data information (ranges
    included); asked once more, ParaView answers from what it gathered."""
    info, seconds = timed(lambda: proxy.SMProxy.GetDataInformation(port))
    digest, arrays = information_digest(info)
    step(f"data information: {label}", seconds, arrays=arrays, points=info.GetNumberOfPoints(),
         ranges_sha256=digest)
    return info


def write_nifti_int16(path, values, dimensions, spacing, origin):
    """A NIfTI-1 file (.nii.gz) of int16 voxels (x fastest), an axis-aligned qform."""
    header = struct.pack(
        "<i10s18sihbb8h3fhhhh8ffffhbb4fii80s24shh6f4f4f4f16s4s",
        348, b"", b"", 0, 0, b"r"[0], 0,
        3, dimensions[0], dimensions[1], dimensions[2], 1, 1, 1, 1,
        0.0, 0.0, 0.0, 0, 4, 16, 0,
        1.0, spacing[0], spacing[1], spacing[2], 1.0, 1.0, 1.0, 1.0,
        352.0, 1.0, 0.0, 0, 0, 2,
        0.0, 0.0, 0.0, 0.0, 0, 0,
        b"InfoFusion clinical_steps.py: ResampleToImage of the stroke volume", b"",
        1, 0, 0.0, 0.0, 0.0, origin[0], origin[1], origin[2],
        0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        b"", b"n+1\0")
    assert len(header) == 348, len(header)
    tmp = path + ".part"
    with gzip.open(tmp, "wb", compresslevel=6) as f:
        f.write(header)
        f.write(b"\0\0\0\0")
        f.write(values.astype("<i2").tobytes())
    os.replace(tmp, path)


STROKE = ("stroke_T1", "stroke_FLAIR")


def stroke_paths(args):
    d = args.dimensions
    return [os.path.join(args.work, f"infofusion_{name}_{d[0]}x{d[1]}x{d[2]}_int16.nii.gz")
            for name in STROKE]


def prepare_stroke(args):
    """Writes the resampled pair into args.work, unless there already."""
    import numpy as np
    from vtkmodules.util import numpy_support

    d = args.dimensions
    for name, path in zip(STROKE, stroke_paths(args)):
        if os.path.exists(path):
            continue
        start = time.perf_counter()
        reader = MedicalImageReader(FileName=os.path.join(args.data, name + ".nii.gz"))  # noqa: F821
        resample = simple.ResampleToImage(Input=reader)
        resample.UseInputBounds = 1
        resample.SamplingDimensions = list(d)
        resample.UpdatePipeline()
        image = resample.GetClientSideObject().GetOutputDataObject(0)
        pd = image.GetPointData()
        array = next(pd.GetArray(i) for i in range(pd.GetNumberOfArrays())
                     if pd.GetArrayName(i) not in ("vtkValidPointMask", "vtkGhostType"))
        values = np.rint(numpy_support.vtk_to_numpy(array).astype(np.float64))
        write_nifti_int16(path, np.clip(values, -32768, 32767), d, image.GetSpacing(),
                          image.GetOrigin())
        simple.Delete(resample)
        simple.Delete(reader)
        print(f"[clinical] prepared {path} (ResampleToImage, "
              f"{time.perf_counter() - start:.1f} s, not a step)", flush=True)


def median(values):
    ordered = sorted(values)
    n = len(ordered)
    return ordered[n // 2] if n % 2 else 0.5 * (ordered[n // 2 - 1] + ordered[n // 2])


def timed_frames(view, count, degrees, render):
    """`count` frames by the view's method `render`, the camera turned by `degrees` before
    each: their wall and CPU seconds."""
    seconds, cpus = [], []
    for _ in range(count):
        view.GetActiveCamera().Azimuth(degrees)
        _, wall, cpu = timed_cpu(getattr(view, render))
        seconds.append(wall)
        cpus.append(cpu)
    return seconds, cpus


def time_frames(view, representation, label, args):
    """The first still frame (the GUI's render after Apply: data delivery, the mapper's
    per-volume preparation and the rays), more still frames, then interactive frames while
    the camera azimuths (what a mouse drag makes ParaView's GUI do:
    vtkSMViewProxy::InteractiveRender, i.e. vtkPVRenderView::InteractiveRender, which sets
    the render window's DesiredUpdateRate to the view's interactive rate, and uses the LOD
    when the data exceed LODThreshold), then one still frame again (the GUI's render after
    the drag). Returns the first frame's seconds."""
    simple.SetActiveView(view)
    _, first, cpu = timed_cpu(view.StillRender)
    step(f"{label}: first still frame", first, cpu_s=round(cpu, 3))
    stills, cpus = timed_frames(view, args.still_frames, 1.0, "StillRender")
    step(f"{label}: still frame (median of {len(stills)})", median(stills),
         min=round(min(stills), 4), max=round(max(stills), 4), cpu_s=round(median(cpus), 3))
    moving, cpus = timed_frames(view, args.frames, 3.0, "InteractiveRender")
    extra = {"min": round(min(moving), 4), "max": round(max(moving), 4),
             "fps": round(1.0 / median(moving), 1), "cpu_s": round(median(cpus), 3)}
    def mapper():
        # What vtkFusionVolumeMapper reports of its last frame (Fusion Volume only).
        if representation.GetPropertyValue("Representation") != "Fusion Volume":
            return {}
        representation.UpdatePropertyInformation()
        value = representation.GetPropertyValue
        report = {"rays": value("FusionLastRayCount"),
                  "ray_cast_s": round(value("FusionLastRayCastSeconds"), 4)}
        if representation.GetProperty("FusionLastImageSampleDistance") is not None:
            report["image_sample_distance"] = round(value("FusionLastImageSampleDistance"), 2)
            report["coarse_level"] = value("FusionLastUsedCoarseLevel")
        return report

    extra.update(mapper())
    step(f"{label}: interactive frame (median of {len(moving)}, camera azimuthing)",
         median(moving), **extra)
    _, seconds, cpu = timed_cpu(view.StillRender)
    step(f"{label}: still frame after the drag", seconds, cpu_s=round(cpu, 3),
         huge_pages_mib=huge_pages_mib(), **mapper())
    if args.screenshots:
        name = "".join(c if c.isalnum() else "_" for c in label).strip("_")
        simple.SaveScreenshot(os.path.join(args.work, f"clinical_{name}.png"), view,
                              ImageResolution=[512, 512])
    return first


VIEWS = []


def smallest_spacing(source):
    """The smallest spacing of `source`'s image: the sample distance of ParaView's Volume
    (vtkSmartVolumeMapper's GPU mapper with AutoAdjustSampleDistances on, still frames)."""
    info = source.GetDataInformation().DataInformation
    b, e = info.GetBounds(), info.GetExtent()
    return min((b[2 * i + 1] - b[2 * i]) / (e[2 * i + 1] - e[2 * i]) for i in range(3))


def render_view(args):
    view = simple.CreateRenderView()
    view.ViewSize = [512, 512]
    view.OrientationAxesVisibility = 0
    return view


def render_steps(args, fusion, strategy):
    """Fusion Volume as the GUI shows it (the representation colours by A), then ParaView's
    own Volume representation of A's array with the same transfer functions, each in a
    512 x 512 render view of its own, side by side in this process."""
    view, other = VIEWS

    def show_as(kind, in_view):
        # As the GUI: Apply shows the image (an outline), then the user picks the type.
        shown = simple.Show(fusion, in_view)
        shown.SetRepresentationType(kind)
        return shown

    display, show = timed(lambda: show_as("Fusion Volume", view))
    display.FusionNumberOfThreads = args.threads
    if args.interactive_frame_rate is not None:
        display.FusionInteractiveFrameRate = args.interactive_frame_rate
    if args.no_coarse_level:
        display.FusionInteractiveCoarseLevel = 0
    if args.fusion_sample_distance is not None:
        distance = args.fusion_sample_distance
        if distance < 0:
            distance = smallest_spacing(fusion)
        display.FusionSampleDistance = distance
        step("Fusion Volume: FusionSampleDistance set", 0.0, sample_distance=round(distance, 5))
    array = display.ColorArrayName[1]
    step(f"Fusion Volume: Show ({strategy}, colours by '{array}')", show)
    _, reset = timed(view.ResetCamera)
    step("Fusion Volume: reset camera (delivers the data)", reset)
    camera = view.GetActiveCamera()
    position, focal, up = camera.GetPosition(), camera.GetFocalPoint(), camera.GetViewUp()
    first_total = show + reset + time_frames(view, display, "Fusion Volume", args)

    def same_camera():
        camera.SetPosition(position)
        camera.SetFocalPoint(focal)
        camera.SetViewUp(up)

    if args.equal_sampling:
        # The CPU path at the sampling of ParaView's Volume (the smallest spacing, half the
        # samples of Fusion Volume's default), for a like-for-like frame time.
        default_distance = display.FusionSampleDistance
        display.FusionSampleDistance = smallest_spacing(fusion)
        same_camera()
        time_frames(view, display, "Fusion Volume (ParaView's sampling)", args)
        display.FusionSampleDistance = default_distance
    if args.gpu_path:
        # The same view and camera through VTK's GPU ray caster (on Mesa llvmpipe here).
        display.FusionRenderPath = 1
        same_camera()
        time_frames(view, display, "Fusion Volume (GPU path)", args)
        display.UpdatePropertyInformation()
        step("Fusion Volume (GPU path): the last frame went through the GPU path", 0.0,
             used_gpu=display.GetPropertyValue("FusionLastUsedGPU"))
        display.FusionRenderPath = 0
    simple.Hide(fusion, view)
    view.StillRender()

    volume, seconds = timed(lambda: show_as("Volume", other))
    simple.ColorBy(volume, ("POINTS", array))
    step(f"Volume (ParaView): Show, colour by '{array}'", seconds)
    other.ResetCamera()
    cam = other.GetActiveCamera()
    cam.SetPosition(position)
    cam.SetFocalPoint(focal)
    cam.SetViewUp(up)
    time_frames(other, volume, "Volume (ParaView)", args)
    simple.Hide(fusion, other)
    return first_total


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--plugin", required=True)
    parser.add_argument("--data", default=os.path.join(os.path.dirname(__file__), "..", "..",
                                                       "shared", "data"))
    parser.add_argument("--workload", choices=("stroke", "phantom"), default="stroke")
    parser.add_argument("--dimensions", type=int, nargs=3, default=[512, 512, 300])
    parser.add_argument("--work", default=os.environ.get("INFOFUSION_BENCH_DIR", "/tmp"))
    parser.add_argument("--strategies", nargs="+", default=["AUTO", "NMER"])
    parser.add_argument("--threads", type=int, default=2,
                        help="NumberOfThreads of the plugin's filters (0: all cores)")
    parser.add_argument("--frames", type=int, default=20,
                        help="interactive frames per representation (0: no render steps)")
    parser.add_argument("--still-frames", type=int, default=4,
                        help="still frames after the first, per representation")
    parser.add_argument("--interactive-frame-rate", type=float, default=None,
                        help="Fusion Volume's FusionInteractiveFrameRate (0: the fixed "
                             "FusionInteractiveImageSampleDistance); default: the property's")
    parser.add_argument("--no-coarse-level", action="store_true",
                        help="FusionInteractiveCoarseLevel off")
    parser.add_argument("--fusion-sample-distance", type=float, default=None,
                        help="Fusion Volume's FusionSampleDistance (default: the "
                             "representation's, half the smallest spacing); negative: the "
                             "smallest spacing, the sampling of ParaView's Volume")
    parser.add_argument("--equal-sampling", action="store_true",
                        help="also time Fusion Volume at ParaView Volume's sampling (the "
                             "smallest spacing) in the same view, after the default frames")
    parser.add_argument("--gpu-path", action="store_true",
                        help="also time Fusion Volume's GPU path (FusionRenderPath 1) in the "
                             "same view, after the CPU path's frames")
    parser.add_argument("--screenshots", action="store_true",
                        help="save each representation's last still frame into --work")
    parser.add_argument("--prepare-only", action="store_true",
                        help="write the resampled stroke pair and stop (run by the script)")
    args = parser.parse_args()
    simple.LoadPlugin(args.plugin, ns=globals())
    cache = os.environ.get("INFOFUSION_RANGE_CACHE", "1") != "0"
    d = args.dimensions
    print(f"[clinical] workload {args.workload} {d[0]}x{d[1]}x{d[2]} = {d[0] * d[1] * d[2]} "
          f"voxels, strategies {' '.join(args.strategies)}, {args.threads} threads, range cache "
          f"{'on' if cache else 'off (INFOFUSION_RANGE_CACHE=0)'}; load {os.getloadavg()}",
          flush=True)

    if args.frames > 0 and not args.prepare_only:
        # The GUI's render views exist before the first Apply.
        VIEWS[:] = [render_view(args), render_view(args)]
    if args.workload == "stroke":
        if args.prepare_only:
            prepare_stroke(args)
            return 0
        if not all(os.path.exists(p) for p in stroke_paths(args)):
            # In a process of its own, so that its memory stays out of the steps' peak RSS.
            import shutil
            import subprocess
            subprocess.run([shutil.which("pvpython") or "pvpython", os.path.abspath(__file__),
                            "--prepare-only"] + sys.argv[1:], check=True)
        paths = stroke_paths(args)
        inputs = []
        for label, path in zip(("T1", "FLAIR"), paths):
            reader = MedicalImageReader(FileName=path)  # noqa: F821 (plugin)
            _, seconds = timed(reader.UpdatePipeline)
            step(f"read {label} ({os.path.basename(path)})", seconds)
            inputs.append((reader, 0, label))
    else:
        phantom = MultimodalHeadPhantom(Dimensions=d, NumberOfThreads=args.threads)  # noqa: F821
        _, seconds = timed(phantom.UpdatePipeline)
        step("phantom (both ports)", seconds)
        inputs = [(phantom, 0, "CT"), (phantom, 1, "MR")]
    for proxy, port, label in inputs:
        data_information(proxy, port, f"input {label}")

    reads = sum(s["seconds"] for s in STEPS if s["step"].startswith(("read ", "phantom")))
    for index, strategy in enumerate(args.strategies):
        fusion = InformationFusion(  # noqa: F821 (plugin)
            InputA=simple.OutputPort(inputs[0][0], inputs[0][1]),
            InputB=simple.OutputPort(inputs[1][0], inputs[1][1]),
            Strategy=strategy, NumberOfThreads=args.threads)
        _, fuse = timed(fusion.UpdatePipeline)
        step(f"InformationFusion {strategy}, first execution", fuse)
        _, info = timed(lambda: data_information(fusion, 0, f"fusion output ({strategy})"))
        data_information(fusion, 0, f"fusion output ({strategy}), asked again")
        if index == 0 and args.frames > 0:
            first = render_steps(args, fusion, strategy)
            step(f"Apply -> first picture ({strategy}: reads, data information, fusion, "
                 "its data information, first Fusion Volume frame)",
                 reads + sum(s["seconds"] for s in STEPS
                             if s["step"].startswith("data information: input")) +
                 fuse + info + first)
        simple.Delete(fusion)
        del fusion

    print(json.dumps({"workload": args.workload, "dimensions": d, "range_cache": cache,
                      "threads": args.threads, "load": os.getloadavg(), "steps": STEPS}),
          flush=True)
    # ParaView 5.11 can crash at exit with several live render views: delete them first.
    for view in VIEWS:
        simple.Delete(view)
    VIEWS[:] = []
    return 0


if __name__ == "__main__":
    sys.exit(main())
