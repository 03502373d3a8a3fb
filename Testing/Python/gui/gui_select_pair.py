# Typed into the GUI's Python shell by gui_workspace.xml: selects stroke_T1, then
# stroke_FLAIR (A first), as a Ctrl-click in the pipeline browser would, so the toolbar
# button's two-volume path runs next.
from paraview import servermanager
from paraview.simple import FindSource

_selection = servermanager.ProxyManager().GetSelectionModel("ActiveSources")
_selection.Select(FindSource("stroke_T1").SMProxy, _selection.CLEAR_AND_SELECT)
_selection.Select(FindSource("stroke_FLAIR").SMProxy, _selection.SELECT)
