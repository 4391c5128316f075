include(GNUInstallDirs)
# Two executables over one command table (app/heft_full.h): `heft` links what recognition,
# teaching and the database need; `heft-full` adds the window (Qt, VTK) and RGB-D (PCL), and `heft`
# hands those commands over to it. What both run is compiled once, into heft_app.
add_library(heft_app STATIC
  cli_args.cpp
  common.cpp
  json_file.cpp
  version.cpp
  heft_full.cpp
  cmd_params.cpp
  cmd_stereo.cpp
  cmd_sim.cpp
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
  experiment_cli.cpp
  grasps.cpp
  cmd_arm.cpp
  cmd_sim_serve.cpp
  cmd_compare.cpp
  cmd_record.cpp
  cmd_labels.cpp
  cmd_calibrate.cpp
  cmd_hand_eye.cpp
  chessboard_args.cpp
  experiment_live.cpp
  cli_session.cpp
  command_args.cpp
)
target_link_libraries(heft_app PUBLIC heft_experiments heft_hw heft_core nlohmann_json::nlohmann_json)
target_include_directories(heft_app PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${HEFT_GENERATED_DIR})
target_compile_definitions(heft_app PRIVATE HEFT_VERSION="${PROJECT_VERSION}"
                           HEFT_FULL_INSTALLED="${CMAKE_INSTALL_FULL_BINDIR}/heft-full")
add_dependencies(heft_app heft_git_revision)

add_executable(heft main.cpp commands.cpp)
target_link_libraries(heft PRIVATE heft_app)

add_executable(heft-full main.cpp commands.cpp version_report.cpp cmd_gui.cpp cmd_paths.cpp cmd_extract.cpp cmd_rgbd.cpp
                         experiment_rgbd.cpp)
target_compile_definitions(heft-full PRIVATE HEFT_FULL_BUILD)
target_link_libraries(heft-full PRIVATE heft_app heft_ui heft_experiments_rgbd heft_rgbd Qt6::Core VTK::CommonCore)
if(PCL_FOUND)
  target_include_directories(heft-full SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(heft-full PRIVATE HEFT_HAVE_PCL_HEADERS)
endif()
# heft hands its window and RGB-D commands to heft-full: building heft builds both.
add_dependencies(heft heft-full)

# The executables' allocator is jemalloc (Debian's libjemalloc2): OpenCV's SIFT allocates and frees
# its image-sized scale space on every call, and glibc's malloc gave those pages back and faulted
# them in again each frame (in a `heft teach` run 300 munmap and 280 madvise calls, 18% of the CPU
# in the kernel; SIFT in the feature region 50 ms a frame, 40 ms with jemalloc). Not with the
# sanitizers, which bring their own allocator.
if(NOT HEFT_SANITIZE AND NOT HEFT_TSAN)
  find_library(HEFT_JEMALLOC_LIBRARY jemalloc)
  if(HEFT_JEMALLOC_LIBRARY)
    target_link_libraries(heft PRIVATE ${HEFT_JEMALLOC_LIBRARY})
    target_link_libraries(heft-full PRIVATE ${HEFT_JEMALLOC_LIBRARY})
  else()
    message(WARNING "jemalloc not found (Debian: libjemalloc-dev): heft uses the C library's malloc")
  endif()
endif()
install(TARGETS heft heft-full RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
