"""Shared set-up for the pvpython tests: arguments, plugin loading, array access.

Every test script is run by ctest as
    pvpython <script> --plugin <InfoFusion.so> --data <shared/data> --output <dir>
"""
import argparse
import os
import sys

import numpy as np

# The exit status of a test that could not run, all or part of it, because the real volumes
# of ../shared/data (--data) are absent, as on a fresh machine: every Python test has it as
# its ctest SKIP_RETURN_CODE (CMakeLists.txt), so ctest reports it as Skipped, with the
# reason the test printed. .ci/run requires the data (scripts/test.sh checks it first).
SKIP_RETURN_CODE = 77


def missing_data(args, *names):
    """Those of `names` (files of the real volumes) that args.data lacks."""
    return [name for name in names if not os.path.exists(os.path.join(args.data, name))]


def missing_data_reason(args, missing):
    return f"{args.data} lacks {', '.join(missing)} (the real volumes of ../shared/data)"


def data_required():
    """INFOFUSION_REQUIRE_DATA=1 (set by .ci/run): absent real volumes fail, not skip."""
    return os.environ.get("INFOFUSION_REQUIRE_DATA") == "1"


def require_data(args, *names):
    """Exits with SKIP_RETURN_CODE, saying why, unless args.data holds every one of `names`
    (exits 1 instead under INFOFUSION_REQUIRE_DATA=1). Call it before loading the plugin:
    a whole test that needs the real volumes."""
    missing = missing_data(args, *names)
    if missing:
        word = "FAIL" if data_required() else "SKIP"
        print(f"{word}: {missing_data_reason(args, missing)}; this test needs them", flush=True)
        sys.exit(1 if data_required() else SKIP_RETURN_CODE)


def parse_args(extra=None):
    parser = argparse.ArgumentParser()
    parser.add_argument("--plugin", required=True, help="path of the built InfoFusion.so")
    parser.add_argument("--data", required=True, help="folder of the real volumes")
    parser.add_argument("--output", required=True, help="folder for files the test writes")
    if extra:
        extra(parser)
    args = parser.parse_args()
    os.makedirs(args.output, exist_ok=True)
    return args


def load_plugin(args, namespace):
    """LoadPlugin into the caller's globals, so InformationFusion() etc. exist there."""
    from paraview import simple

    simple.LoadPlugin(args.plugin, ns=namespace)
    return simple


def fetch_image(proxy, port=0):
    """The proxy's output as a vtkImageData in this (builtin) session."""
    from paraview import servermanager

    proxy.UpdatePipeline()
    data = servermanager.Fetch(proxy, idx=port)
    return data


def point_array(image, name):
    from vtkmodules.util import numpy_support

    array = image.GetPointData().GetArray(name)
    if array is None:
        names = [image.GetPointData().GetArrayName(i)
                 for i in range(image.GetPointData().GetNumberOfArrays())]
        raise KeyError(f"no point array {name!r}; arrays are {names}")
    return numpy_support.vtk_to_numpy(array)


def field_value(image, name):
    array = image.GetFieldData().GetArray(name)
    if array is None:
        raise KeyError(f"no field array {name!r}")
    return array.GetTuple1(0) if array.GetNumberOfComponents() == 1 else array.GetTuple(0)


class Checker:
    """Collects failures so one run reports all of them, then exits non-zero."""

    def __init__(self):
        self.failures = []
        self.checks = 0
        self.skipped = []

    def check(self, condition, message):
        self.checks += 1
        if not condition:
            self.failures.append(message)
            print("FAIL:", message)

    def has_data(self, args, part, *names):
        """True when args.data holds every one of `names`; otherwise records that `part` of
        the test did not run, so that close() reports the test as skipped (unless
        something else failed)."""
        missing = missing_data(args, *names)
        if missing and data_required():
            self.check(False, f"{part}: {missing_data_reason(args, missing)} (INFOFUSION_REQUIRE_DATA=1)")
        elif missing:
            self.skipped.append(f"{part}: {missing_data_reason(args, missing)}")
            print("SKIP:", self.skipped[-1], flush=True)
        return not missing

    def close(self):
        print(f"{self.checks} checks, {len(self.failures)} failed")
        if not self.failures and self.skipped:
            print(f"SKIP: the other checks passed; not run: {'; '.join(self.skipped)}", flush=True)
            sys.exit(SKIP_RETURN_CODE)
        sys.exit(1 if self.failures else 0)


class MessageCapture:
    """Collects VTK error and warning messages (vtkErrorMacro/vtkWarningMacro) emitted
    while it is active, instead of printing them."""

    def __enter__(self):
        from vtkmodules.vtkCommonCore import vtkOutputWindow, vtkStringOutputWindow

        self._previous = vtkOutputWindow.GetInstance()
        self._window = vtkStringOutputWindow()
        vtkOutputWindow.SetInstance(self._window)
        return self

    def __exit__(self, *exc):
        from vtkmodules.vtkCommonCore import vtkOutputWindow

        self.text = self._window.GetOutput()
        vtkOutputWindow.SetInstance(self._previous)
        return False

    @property
    def output(self):
        return self._window.GetOutput() if not hasattr(self, "text") else self.text


def expect_error(check, make, expected, label, kind="ERROR"):
    """Builds a pipeline with make(), updates it, and checks that the messages it gave (VTK's,
    or the exception pvpython raises for a domain violation) contain `expected`, and for
    kind "ERROR" that it produced no output. Prints the message's line; returns the
    output's number of points."""
    with MessageCapture() as capture:
        try:
            proxy = make()
            proxy.UpdatePipeline()
            output = fetch_image(proxy)
            points = output.GetNumberOfPoints() if output is not None else 0
        except Exception as error:  # pvpython raises for domain violations
            capture.python_error = str(error)
            points = 0
    text = capture.output + getattr(capture, "python_error", "")
    check.check(expected.lower() in text.lower(),
                f"{label}: message contains {expected!r}; got: {text.strip()[:400]!r}")
    if kind == "ERROR":
        check.check(points == 0, f"{label}: no output produced")
    lines = [line for line in text.splitlines() if expected.lower() in line.lower()]
    print(f"{label}: {lines[0].strip() if lines else '(no message)'}")
    return points


def check_same_hashes(check, where, got, expected, got_name, expected_name):
    """Checks that the output hashed in `got` ({array name: hash}, from `got_name`) has the
    arrays of `expected` (from `expected_name`) and the same hash for each. Returns how many
    hashes it compared."""
    check.check(sorted(got) == sorted(expected),
                f"{where}: {got_name} gives the arrays {sorted(got)}, {expected_name} {sorted(expected)}")
    for name in sorted(expected):
        check.check(got.get(name) == expected[name],
                    f"{where} {name}: {got_name} gives {got.get(name)} where {expected_name} gives "
                    f"{expected[name]}")
    return len(expected)


def image_source(values, dims, spacing=(1.0, 1.0, 1.0), origin=(0.0, 0.0, 0.0), name="values",
                 components=1, direction=None):
    """A pipeline source producing a vtkImageData with the given point array (numpy)."""
    from paraview import servermanager
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkCommonDataModel import vtkImageData

    image = vtkImageData()
    image.SetDimensions(*dims)
    image.SetSpacing(*spacing)
    image.SetOrigin(*origin)
    if direction is not None:
        image.SetDirectionMatrix(*np.asarray(direction, dtype=float).reshape(9))
    if values is not None:
        flat = np.ascontiguousarray(np.asarray(values).reshape(-1, components) if components > 1
                                    else np.asarray(values).reshape(-1))
        array = numpy_support.numpy_to_vtk(flat, deep=True)
        array.SetName(name)
        image.GetPointData().SetScalars(array)
    producer = servermanager.sources.PVTrivialProducer()
    producer.GetClientSideObject().SetOutput(image)
    producer.UpdatePipeline()
    return producer
