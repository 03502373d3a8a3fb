"""Client-server: the plugin loads on a local pvserver (it is marked required on the
server), and a pvpython client connected to it fuses the phantom there, fetches the
result and renders it with the Fusion Volume representation (server-side rendering).

Run by ctest under a private Xvfb (the server renders). The test starts its own pvserver
on a free port and stops it at the end.
"""
import os
import sys

import numpy as np

from infofusion_pvserver import free_port, start_pvserver, stop_pvserver
from infofusion_testing import Checker, parse_args, point_array


def start_server(port, log_path):
    server, listening = start_pvserver(
        ["pvserver", f"--server-port={port}", "--force-offscreen-rendering", "--multi-clients"],
        port, open(log_path, "w"))
    if not listening:
        exited = server.poll()
        server.kill()
        raise RuntimeError(f"pvserver exited with {exited}; see {log_path}" if exited is not None
                           else f"pvserver did not listen on port {port} within 60 s; see {log_path}")
    return server


def main():
    args = parse_args()
    check = Checker()
    port = free_port()
    server = start_server(port, os.path.join(args.output, "pvserver.log"))
    try:
        from paraview import servermanager, simple

        connection = simple.Connect("localhost", port)
        check.check(connection is not None and servermanager.ActiveConnection.IsRemote(),
                    "the client is connected to a remote server")
        # The plugin must be loaded on the server (remote=True) and the client.
        simple.LoadPlugin(args.plugin, remote=True, ns=globals())
        simple.LoadPlugin(args.plugin, remote=False, ns=globals())
        phantom = MultimodalHeadPhantom(Dimensions=[64, 64, 48])  # noqa: F821 (from the plugin)
        fusion = InformationFusion(InputA=simple.OutputPort(phantom, 0),  # noqa: F821
                                   InputB=simple.OutputPort(phantom, 1))
        fusion.Strategy = "NMCE"
        fusion.UpdatePipeline()
        info = fusion.GetDataInformation()
        check.check(info.GetNumberOfPoints() == 64 * 64 * 48,
                    f"the server's fusion output has every voxel (got {info.GetNumberOfPoints()})")

        fetched = servermanager.Fetch(fusion)
        source = point_array(fetched, "Source")
        check.check(source.size == 64 * 64 * 48 and set(np.unique(source)) <= {0, 1},
                    "the fetched Source array is 0/1 per voxel")
        check.check(0 < source.mean() < 1, f"both models are chosen somewhere (mean {source.mean():.3f})")

        view = simple.CreateView("RenderView")
        view.ViewSize = [320, 320]
        view.UseColorPaletteForBackground = 0
        view.Background = [0, 0, 0]
        view.OrientationAxesVisibility = 0
        rep = simple.Show(fusion, view)
        rep.SetRepresentationType("Fusion Volume")
        simple.ColorBy(rep, ("POINTS", "CT"))
        rep.FusionColorMode = "Red-Green"
        view.ResetCamera()
        view.CameraPosition = [view.CameraFocalPoint[0] + 200, view.CameraFocalPoint[1] - 150,
                               view.CameraFocalPoint[2] + 120]
        view.CameraViewUp = [0, 0, 1]
        view.ResetCamera()
        shot = os.path.join(args.output, "client_server_fusion.png")
        simple.SaveScreenshot(shot, view, ImageResolution=[320, 320])
        check.check(os.path.exists(shot), "the screenshot was written")

        from vtkmodules.util import numpy_support
        from vtkmodules.vtkIOImage import vtkPNGReader

        reader = vtkPNGReader()
        reader.SetFileName(shot)
        reader.Update()
        pixels = numpy_support.vtk_to_numpy(reader.GetOutput().GetPointData().GetScalars())
        lit = (pixels[:, :3] > 8).any(axis=1)
        check.check(lit.mean() > 0.1, f"the fused volume covers the view (lit {lit.mean():.3f})")
        check.check(pixels[lit, 2].max() <= 8, "Red-Green mode on the server draws no blue")
        check.check((pixels[lit, 0] > 40).any() and (pixels[lit, 1] > 40).any(),
                    "both red (A) and green (B) show")
        simple.Disconnect()
    finally:
        stop_pvserver(server)
    check.close()


if __name__ == "__main__":
    main()
