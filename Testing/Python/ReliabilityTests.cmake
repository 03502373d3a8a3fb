# Reliability (issue 6): every output array's hash is the same for 1 and 2 threads and
# over two runs, for the 20 rule strategies, on the phantom and on the stroke pair.
infofusion_add_pvpython_test(Determinism test_determinism.py TIMEOUT 900)
