# The segmentation plugin in three parts, so that tests link what they test:
# - viren_segmentation_presenter: the presenter the pane and the slice tools share (label map,
#   seeds, region growing and mask operations as jobs); QtCore and the logic only, no QtWidgets,
#   no slice viewer (tested without a display through a fake SegmentationViewModel);
# - viren_segmentation_ui: the pane, the slice tools, the slice viewer's SegmentationViewModel and
#   the label map loader (the pane's Load button and the "labelmap" item loader);
# - viren_plugin_segmentation: the module entry point and `viren-cli segment`.
add_library(viren_segmentation_presenter STATIC
  SegmentationPresenter.cpp SegmentationPresenter.h SegmentationViewModel.h)
set_target_properties(viren_segmentation_presenter PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(viren_segmentation_presenter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(viren_segmentation_presenter PUBLIC viren_segmentation_logic viren_core)

add_library(viren_segmentation_ui STATIC
  SegmentationPane.cpp SegmentationPane.h SegmentationTools.cpp SegmentationTools.h
  SliceViewerSegmentationModel.cpp SliceViewerSegmentationModel.h LabelMapLoader.cpp
  LabelMapLoader.h)
set_target_properties(viren_segmentation_ui PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(viren_segmentation_ui PUBLIC viren_segmentation_presenter viren_ui)

viren_add_plugin(NAME segmentation
  SOURCES SegmentationModule.cpp SegmentationModule.h SegmentCommand.cpp segmentation.json
  LIBS viren_segmentation_ui)
