# pvpython tests of the fused volume rendering (issue 4); they render, so run under xvfb-run.
infofusion_add_pvpython_test(FusionVolumeRepresentation test_fusion_volume_representation.py RENDERING)
