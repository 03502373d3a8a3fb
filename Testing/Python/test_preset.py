"""SPEC section 7's blue-to-red colour preset is installed with the plugin and usable
from pvpython by name."""
from paraview import servermanager

from infofusion_testing import Checker, load_plugin, parse_args

args = parse_args()
NAME = "InfoFusion Blue to Red"
presets = servermanager.vtkSMTransferFunctionPresets.GetInstance()
had_before = presets.HasPreset(NAME)
simple = load_plugin(args, globals())
check = Checker()
check.check(presets.HasPreset(NAME), f"{NAME!r} is registered after LoadPlugin (before: {had_before})")

lut = simple.GetColorTransferFunction("CE_A_Normalized")
check.check(lut.ApplyPreset(NAME, True), "ApplyPreset by name succeeds")
lut.RescaleTransferFunction(0.0, 1.0)
ctf = lut.GetClientSideObject()
for value, want, label in ((0.0, (0, 0, 1), "blue at the minimum"), (0.5, (0, 1, 0), "green in the middle"),
                           (1.0, (1, 0, 0), "red at the maximum"), (0.25, (0, 1, 1), "cyan at a quarter"),
                           (0.75, (1, 1, 0), "yellow at three quarters")):
    rgb = [0.0, 0.0, 0.0]
    ctf.GetColor(value, rgb)
    # ParaView discretizes colour maps into 256 entries: allow a step or two.
    check.check(max(abs(x - y) for x, y in zip(rgb, want)) < 0.02, f"{label}: {rgb}")
check.close()
