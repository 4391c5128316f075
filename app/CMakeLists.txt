add_executable(heft
  main.cpp
  cli_args.cpp
  commands.cpp
  common.cpp
  json_file.cpp
  version.cpp
  cmd_params.cpp
  cmd_stereo.cpp
  cmd_sim.cpp
  cmd_gui.cpp
  cmd_teach.cpp
  cmd_experiment.cpp
  cmd_db.cpp
  cmd_recog.cpp
  cmd_recognize_eval.cpp
  recognition_output.cpp
  cmd_fig8.cpp
  cmd_aspects.cpp
  cmd_arm.cpp
  cmd_compare.cpp
  cmd_record.cpp
  cmd_rgbd.cpp
  cmd_paths.cpp
  cmd_labels.cpp
  cmd_calibrate.cpp
  cmd_extract.cpp
  experiment_rgbd.cpp
  cli_session.cpp
  command_args.cpp
)
target_link_libraries(heft PRIVATE heft_ui heft_hw heft_rgbd heft_core nlohmann_json::nlohmann_json Qt6::Core VTK::CommonCore)
add_dependencies(heft heft_git_revision)
target_include_directories(heft PRIVATE ${HEFT_GENERATED_DIR})
target_compile_definitions(heft PRIVATE HEFT_VERSION="${PROJECT_VERSION}")
if(PCL_FOUND)
  target_include_directories(heft SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(heft PRIVATE HEFT_HAVE_PCL_HEADERS)
endif()
install(TARGETS heft RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
