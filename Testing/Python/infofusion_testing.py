"""Shared set-up for the pvpython tests: arguments, plugin loading, array access.

Every test script is run by ctest as
    pvpython <script> --plugin <InfoFusion.so> --data <shared/data> --output <dir>
"""
import argparse
import os
import sys

import numpy as np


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
    data = servermanager.Fetch(proxy, port) if port else servermanager.Fetch(proxy)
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

    def check(self, condition, message):
        self.checks += 1
        if not condition:
            self.failures.append(message)
            print("FAIL:", message)

    def close(self):
        print(f"{self.checks} checks, {len(self.failures)} failed")
        sys.exit(1 if self.failures else 0)
