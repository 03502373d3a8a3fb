# pvpython tests of the medical image writer (vtkMedicalImageWriter, xml/MedicalImageWriter.xml).
infofusion_add_pvpython_test(WriterRoundTrip test_writer_round_trip.py)
infofusion_add_pvpython_test(WriterBadInput test_writer_bad_input.py)
