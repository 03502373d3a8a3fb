# Typed into the GUI's Python shell by gui_workspace.xml after each click in the pipeline
# browser: appends the name of the source the click made active to gui_notes.txt.
import os

from paraview import servermanager
from paraview.simple import GetActiveSource

_source = GetActiveSource()
with open(os.path.join(os.environ["INFOFUSION_GUI_OUTPUT"], "gui_notes.txt"), "a") as _notes:
    _notes.write((servermanager.ProxyManager().GetProxyName("sources", _source) if _source else "None") + "\n")
