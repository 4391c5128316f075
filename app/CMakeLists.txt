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
  cmd_learn_image.cpp
  image_folder.cpp
  cmd_recognize_stream.cpp
  cmd_recognize_eval.cpp
  recognition_output.cpp
  cmd_fig8.cpp
  cmd_aspects.cpp
  grasps.cpp
  cmd_arm.cpp
  cmd_sim_serve.cpp
  cmd_compare.cpp
  cmd_record.cpp
  cmd_rgbd.cpp
  cmd_paths.cpp
  cmd_labels.cpp
  cmd_calibrate.cpp
  cmd_hand_eye.cpp
  chessboard_args.cpp
  cmd_extract.cpp
  experiment_rgbd.cpp
  experiment_live.cpp
  experiment_pick.cpp
  cli_session.cpp
  command_args.cpp
)
target_link_libraries(heft PRIVATE heft_ui heft_hw heft_rgbd heft_core nlohmann_json::nlohmann_json Qt6::Core VTK::CommonCore)
add_dependencies(heft heft_git_revision)
# The executable's allocator is jemalloc (Debian's libjemalloc2): OpenCV's SIFT allocates and frees
# its image-sized scale space on every call, and glibc's malloc gave those pages back and faulted
# them in again each frame (in a `heft teach` run 300 munmap and 280 madvise calls, 18% of the CPU
# in the kernel; SIFT in the feature region 50 ms a frame, 40 ms with jemalloc). Not with the
# sanitizers, which bring their own allocator.
if(NOT HEFT_SANITIZE AND NOT HEFT_TSAN)
  find_library(HEFT_JEMALLOC_LIBRARY jemalloc)
  if(HEFT_JEMALLOC_LIBRARY)
    target_link_libraries(heft PRIVATE ${HEFT_JEMALLOC_LIBRARY})
  else()
    message(WARNING "jemalloc not found (Debian: libjemalloc-dev): heft uses the C library's malloc")
  endif()
endif()
target_include_directories(heft PRIVATE ${HEFT_GENERATED_DIR})
target_compile_definitions(heft PRIVATE HEFT_VERSION="${PROJECT_VERSION}")
if(PCL_FOUND)
  target_include_directories(heft SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(heft PRIVATE HEFT_HAVE_PCL_HEADERS)
endif()
install(TARGETS heft RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
