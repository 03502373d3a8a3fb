"""The fusion caches the quantized models and the measure maps (thesis 4.4): changing
only Strategy (within a measure), ReferenceModel, Threshold or a collapse re-runs the
decision, not the measures; changing an input or Bins invalidates the cache. And a
result computed from the cache equals one computed from scratch."""
import numpy as np

from infofusion_testing import Checker, fetch_image, field_value, load_plugin, parse_args, point_array

args = parse_args()
simple = load_plugin(args, globals())
check = Checker()

phantom = MultimodalHeadPhantom(Dimensions=[64, 64, 48])  # noqa: F821
ct, mr = simple.OutputPort(phantom, 0), simple.OutputPort(phantom, 1)
fusion = InformationFusion(InputA=ct, InputB=mr, Strategy="NMCE", Bins=128, AutomaticThreshold=0,  # noqa: F821
                           OutputMeasureMaps="All")


def hit():
    return int(field_value(fetch_image(fusion), "MeasureCacheHit"))


check.check(hit() == 0, "first execution computes the measures")
for prop, value in (("Strategy", "MCE"), ("CollapseMinA", 10.0), ("CollapseMaxB", 5.0),
                    ("Strategy", "CEMTT"), ("Threshold", 2.5), ("ReferenceModel", "B"),
                    ("Strategy", "MIMTT"), ("Strategy", "NMMI")):
    setattr(fusion, prop, value)
    check.check(hit() == 1, f"changing only {prop} to {value} reuses the cache")

fusion.Strategy = "MI2"
check.check(hit() == 0, "the first specific-information strategy computes the I2 and I3 maps")
for strategy in ("NMI3", "MI3", "NMI2", "MCE"):
    fusion.Strategy = strategy
    check.check(hit() == 1, f"{strategy}: the I2/I3 maps (and CE) are reused")

fusion.Bins = 64
check.check(hit() == 0, "changing Bins recomputes")
fusion.Strategy = "NMI2"
check.check(hit() == 0, "the I2 maps of the old bins are not reused")
fusion.Strategy = "MCE"
check.check(hit() == 1, "CE was computed with the new bins")
fusion.Strategy = "NMER"
check.check(hit() == 0, "the first higher-order strategy computes ER and EE")
fusion.Strategy = "EEMTT"
check.check(hit() == 1, "EE was computed with ER and is reused")
phantom.Seed = 7
check.check(hit() == 0, "a changed input (phantom seed) recomputes")

cached = fetch_image(fusion)
fresh_filter = InformationFusion(InputA=ct, InputB=mr, OutputMeasureMaps="All")  # noqa: F821
for prop in ("Strategy", "Bins", "ReferenceModel", "Threshold", "AutomaticThreshold", "CollapseMinA", "CollapseMaxA",
             "CollapseMinB", "CollapseMaxB"):
    setattr(fresh_filter, prop, getattr(fusion, prop))
fresh = fetch_image(fresh_filter)
for name in ("Source", "Fused", "EE_A", "EE_B", "EE_A_Normalized"):
    x, y = point_array(cached, name), point_array(fresh, name)
    check.check(np.array_equal(x, y, equal_nan=True), f"{name}: cached result equals a fresh one")

check.close()
