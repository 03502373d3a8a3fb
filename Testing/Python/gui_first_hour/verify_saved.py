"""Run by run_first_hour_test.py with pvpython: reads the file that File > Save Data wrote
with the plugin's Medical Image Reader and prints, as one JSON line, what it holds (the
reader, the arrays, and the one array's count, range, sums, type, dimensions and bounds),
for comparison with the Fused array the GUI held.

    pvpython verify_saved.py --plugin build/.../InfoFusion.so --file out/fused.nii.gz
"""
import argparse
import json
import traceback

from paraview.simple import LoadPlugin


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--plugin", required=True)
    parser.add_argument("--file", required=True)
    args = parser.parse_args()
    report = {"read": False}
    try:
        from vtkmodules.util import numpy_support

        LoadPlugin(args.plugin, ns=globals())
        reader = MedicalImageReader(FileName=args.file)  # noqa: F821 (from the plugin)
        reader.UpdatePipeline()
        report["reader"] = reader.GetXMLName()
        image = reader.GetClientSideObject().GetOutputDataObject(0)
        points = image.GetPointData()
        report["arrays"] = [points.GetArrayName(i) for i in range(points.GetNumberOfArrays())]
        array = points.GetScalars() or points.GetArray(0)
        values = numpy_support.vtk_to_numpy(array).astype("float64")
        report.update({"count": int(values.size), "min": float(values.min()),
                       "max": float(values.max()), "sum": float(values.sum()),
                       "sum2": float((values * values).sum()), "type": array.GetDataTypeAsString(),
                       "components": array.GetNumberOfComponents(),
                       "dimensions": list(image.GetDimensions()), "bounds": list(image.GetBounds())})
        report["read"] = True
    except Exception:
        report["error"] = traceback.format_exc()
    print("VERIFY " + json.dumps(report), flush=True)


if __name__ == "__main__":
    main()
