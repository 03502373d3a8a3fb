"""Run inside a fresh pvpython, pvserver client or paraview (--script) by
run_install_test.py, with only the installed plugins in reach (PV_PLUGIN_PATH or
PV_PLUGIN_CONFIG_FILE). Parameters come from the environment (paraview --script passes no
arguments): INFOFUSION_PREFIX (the install prefix), INFOFUSION_RESULT (a JSON file to write),
INFOFUSION_SERVER_PORT (connect to a pvserver there first), INFOFUSION_WORK (a scratch folder).

It records which plugins ParaView loaded and from where, which InfoFusion libraries this
process mapped, and runs a tiny fusion of the phantom (on the server when connected) and a
NIfTI round trip of its Fused array through the installed writer and reader."""
import json
import os
import traceback

result = {"plugins": [], "mapped": [], "errors": []}
try:
    from paraview import servermanager, simple
    from paraview.modules.vtkRemotingCore import vtkPVPluginTracker

    port = os.environ.get("INFOFUSION_SERVER_PORT")
    if port:
        simple.Connect("localhost", int(port))
        result["remote"] = bool(servermanager.ActiveConnection.IsRemote())
        manager = servermanager.vtkSMProxyManager.GetProxyManager().GetPluginManager()
        info = manager.GetRemoteInformation(servermanager.ActiveConnection.Session)
        result["server_plugins"] = [[info.GetPluginName(i), info.GetPluginFileName(i),
                                     bool(info.GetPluginLoaded(i))]
                                    for i in range(info.GetNumberOfPlugins())]
    tracker = vtkPVPluginTracker.GetInstance()
    result["plugins"] = [[tracker.GetPluginName(i), tracker.GetPluginFileName(i),
                          bool(tracker.GetPluginLoaded(i))]
                         for i in range(tracker.GetNumberOfPlugins())]
    with open("/proc/self/maps") as maps:
        result["mapped"] = sorted({line.split()[-1] for line in maps
                                   if "InfoFusion" in line and "/" in line})

    phantom = simple.MultimodalHeadPhantom(Dimensions=[32, 32, 24], Spacing=[6.0, 6.0, 8.0])
    fusion = simple.InformationFusion(InputA=simple.OutputPort(phantom, 0),
                                      InputB=simple.OutputPort(phantom, 1))
    fusion.UpdatePipeline()
    fused = fusion.PointData["Fused"]
    result["fused_range"] = list(fused.GetRange()) if fused is not None else None
    result["points"] = fusion.GetDataInformation().GetNumberOfPoints()

    work = os.environ["INFOFUSION_WORK"]
    path = os.path.join(work, "fused.nii.gz")
    simple.SaveData(path, proxy=fusion, ArrayName="Fused")
    reader = simple.OpenDataFile(path)
    reader.UpdatePipeline()
    back = reader.PointData["fused"]
    result["written"] = os.path.getsize(path) if os.path.exists(path) else 0
    result["reader"] = reader.GetXMLName()
    result["read_range"] = list(back.GetRange()) if back is not None else None
    if port:
        simple.Disconnect()
except Exception:  # recorded for the driver, which reports it
    result["errors"].append(traceback.format_exc())

with open(os.environ["INFOFUSION_RESULT"], "w") as f:
    json.dump(result, f, indent=1)
