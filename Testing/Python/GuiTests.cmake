# GUI tests of the whole paraview window (issue 12, item 8): gui_first_hour/.
