# pvpython tests of the fusion filters (issue 2).
infofusion_add_pvpython_test(StrategiesStroke test_strategies_stroke.py)
infofusion_add_pvpython_test(NumpyCrossCheck test_numpy_crosscheck.py)
infofusion_add_pvpython_test(FusionCache test_fusion_cache.py)
infofusion_add_pvpython_test(BadInputs test_bad_inputs.py)
# Issue 13: the input arrays by VTK's idiom behind the string properties (and the choosers).
infofusion_add_pvpython_test(ArraySelection test_array_selection.py)
infofusion_add_pvpython_test(GridsAndResampling test_grids.py)
infofusion_add_pvpython_test(ColourPreset test_preset.py)
infofusion_add_pvpython_test(PhantomQualityTable test_quality_table.py)
infofusion_add_pvpython_test(MainJob test_main_job.py)

# Issue 11: the phantom's quality table (above, with all 21 strategies for Foreground All and
# Automatic) on other phantoms; each asserts that AUTO reaches ++ on at least 5 of 6 tissues.
infofusion_add_pvpython_test(QualityTable.Seed7 test_quality_table.py ARGS --seed 7)
infofusion_add_pvpython_test(QualityTable.Small test_quality_table.py ARGS --dimensions 112 128 90)
# The head spans the grid whatever the spacing, so a 1.7 mm phantom of the same 18 cm head
# has fewer voxels (spacing alone would only relabel the default grid's voxels).
infofusion_add_pvpython_test(QualityTable.Spacing17 test_quality_table.py
  ARGS --spacing 1.7 1.7 1.7 --dimensions 113 113 85)
infofusion_add_pvpython_test(QualityTable.Noise2x test_quality_table.py
  ARGS --ct-noise 12 --mr-noise 0.04)
# The foreground and AUTO against their numpy re-implementation (phantom, stroke pair and
# SPEC 11's four synthetic background cases).
infofusion_add_pvpython_test(AutoNumpy test_auto_numpy.py)
# The real-data table: every strategy on the stroke, SPM PET/SPECT and phantom pairs, and
# the default output taking each model for at least 10% of the foreground. It needs
# ../shared/data and exits 77 (skipped) without it.
infofusion_add_pvpython_test(RealDataTable test_real_data_table.py)
