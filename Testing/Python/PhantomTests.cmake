# pvpython test of the multimodal head phantom source (SPEC sections 9 and 10).
infofusion_add_pvpython_test(Phantom test_phantom.py)
