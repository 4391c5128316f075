# heft_ui: Qt6 widgets. Holds no algorithm: it shows what the engine publishes.
set(CMAKE_AUTOMOC ON)
add_library(heft_ui STATIC
  gui_main.cpp
  image_convert.cpp
  live_engine.cpp
  main_window.cpp
  main_window_refine.cpp
  emergency_stop.cpp
  window_placement.cpp
  main_window_menus.cpp
  stereo_view.cpp
  point_cloud_view.cpp
  param_delegate.cpp
  settings_panel.cpp
  rig_panel.cpp
  rgbd_panel.cpp
  background.cpp
  calibration_dialog.cpp
  hand_eye_dialog.cpp
  gui_script.cpp
  user_paths.cpp
  snapshot_review.cpp
  scene_of_frame.cpp
  label_canvas.cpp
  labelling_panel.cpp
  compare_panel.cpp
  aspects_plot.cpp
  object_model_scene.cpp
  experiment_runner.cpp
  experiments_controller.cpp
  refine_controller.cpp
  database_controller.cpp
  teaching_controller.cpp
  scene_panel.cpp
  object_thumbnail.cpp
  live_frame.h
  live_engine.h
  main_window.h
  stereo_view.h
)
target_link_libraries(heft_ui PUBLIC heft_experiments heft_hw heft_rgbd Qt6::Core Qt6::Gui Qt6::Widgets Qt6::OpenGLWidgets Qt6::Charts Qt6::Svg
                      PRIVATE ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS heft_ui MODULES ${VTK_LIBRARIES})
# The operator guide, shown by Help > Operator guide: built in, so it matches the executable.
# Its screenshots too: the guide's images are relative paths (screenshots/NAME.png).
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/docs/gui.md)
file(STRINGS ${CMAKE_SOURCE_DIR}/docs/gui.md guide_images REGEX "!\\[[^]]*\\]\\(screenshots/")
set(guide_files ${CMAKE_SOURCE_DIR}/docs/gui.md)
foreach(line IN LISTS guide_images)
  string(REGEX MATCH "screenshots/[^)]+" image "${line}")
  list(APPEND guide_files ${CMAKE_SOURCE_DIR}/docs/${image})
endforeach()
qt_add_resources(heft_ui "operator_guide" PREFIX "/docs" BASE ${CMAKE_SOURCE_DIR}/docs FILES ${guide_files})
