# pvpython tests of the registration filter (vtkMultimodalRegistration,
# xml/MultimodalRegistration.xml), issue 3.
infofusion_add_pvpython_test(RegistrationStroke test_registration_stroke.py TIMEOUT 240)
infofusion_add_pvpython_test(RegistrationPET test_registration_pet.py TIMEOUT 180)
infofusion_add_pvpython_test(RegistrationReproducible test_registration_reproducible.py TIMEOUT 240)
infofusion_add_pvpython_test(RegistrationBadInput test_registration_bad_input.py TIMEOUT 120)
# Issue 19: the real CT/MR pair (feet-first against head-first) with every default, the
# starting transform a user knows, and the doubtful-result warning.
infofusion_add_pvpython_test(RegistrationPorcine test_registration_porcine.py TIMEOUT 300)
infofusion_add_pvpython_test(RegistrationWarning test_registration_warning.py TIMEOUT 240)
