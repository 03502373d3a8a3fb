# Thin VTK wrappers over the core. ITK stays in .cxx files.
set(classes)
# TEMPORARY while the classes are being written in parallel: take those that exist.
foreach (c IN ITEMS vtkMedicalImageReader vtkMultimodalHeadPhantom vtkIntensityQuantization
    vtkInformationMeasures vtkInformationFusion vtkInfoFusionPresets)
  if (EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${c}.h" AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${c}.cxx")
    list(APPEND classes ${c})
  endif ()
endforeach ()
set(private_classes)
foreach (c IN ITEMS vtkFusionInputs vtkFusionMeasureCache vtkFusionOutput)
  if (EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${c}.h" AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${c}.cxx")
    list(APPEND private_classes ${c})
  endif ()
endforeach ()

vtk_module_add_module(InfoFusion::Filters
  CLASSES ${classes}
  PRIVATE_CLASSES ${private_classes})

vtk_module_link(InfoFusion::Filters
  PRIVATE InfoFusion::Core ${ITK_LIBRARIES})
vtk_module_include(InfoFusion::Filters
  PRIVATE ${ITK_INCLUDE_DIRS})
