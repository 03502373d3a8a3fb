# pvpython tests of the registration filter (vtkMultimodalRegistration,
# xml/MultimodalRegistration.xml), issue 3.
infofusion_add_pvpython_test(RegistrationStroke test_registration_stroke.py TIMEOUT 240)
infofusion_add_pvpython_test(RegistrationPET test_registration_pet.py TIMEOUT 180)
infofusion_add_pvpython_test(RegistrationReproducible test_registration_reproducible.py TIMEOUT 240)
infofusion_add_pvpython_test(RegistrationBadInput test_registration_bad_input.py TIMEOUT 120)
