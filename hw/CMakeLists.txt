# heft_hw: where frames and arm states come from. Knows nothing of the GUI.
add_library(heft_hw STATIC
  arm.cpp
  motions.cpp
  arm_drivers/arm_state_history.cpp
  arm_drivers/driver_params.cpp
  arm_drivers/jsonl_arm_protocol.cpp
  arm_drivers/jsonl_arm.cpp
  arm_drivers/jsonl_arm_server.cpp
  arm_drivers/network_arm.cpp
  arm_drivers/ur_arm.cpp
  net/http_get.cpp
  net/line_broadcaster.cpp
  net/mjpeg_server.cpp
  net/tcp_socket.cpp
  recording.cpp
  background_recording.cpp
  rgbd/rgbd_sim.cpp
  resources.cpp
  settings.cpp
  source_spec.cpp
  sources/image_list_source.cpp
  sources/uvc_stereo_source.cpp
  sources/continuous_source.cpp
  sources/network_camera.cpp
  sources/v4l2_camera.cpp
  sim/fig8_scenes.cpp
  sim/renderer.cpp
  sim/scene.cpp
  sim/sim_arm.cpp
  sim/sim_rig.cpp
  session/batch_teaching.cpp
  session/frame_loop.cpp
  session/hand_eye_session.cpp
  session/live_rig.cpp
  session/next_grasp.cpp
  session/teaching_session.cpp
  session/snapshot_plan.cpp
  session/session_rig.cpp
  session/resume_point.cpp
  sim/sim_server.cpp
  sim/sim_serve_process.cpp
  sim/served_truth.cpp
  sim/sim_session.cpp
  sim/texture_set.cpp
)
target_link_libraries(heft_hw PUBLIC heft_core PRIVATE opencv_videoio nlohmann_json::nlohmann_json)
target_compile_definitions(heft_hw PRIVATE HEFT_SOURCE_RESOURCES="${PROJECT_SOURCE_DIR}/resources"
                                          HEFT_BUILD_DIR="${PROJECT_BINARY_DIR}")

# The experiments both front ends run (`heft experiment`, the window's Experiments menu): each a
# function from typed options to a typed result, its JSON written by the library.
add_library(heft_experiments STATIC
  experiments/experiment_hooks.cpp
  experiments/paper_tables_experiment.cpp
  experiments/fig8_experiment.cpp
  experiments/aspects_experiment.cpp
  experiments/aspects_result_json.cpp
  experiments/live_experiment.cpp
  experiments/pick_check.cpp
)
target_link_libraries(heft_experiments PUBLIC heft_hw heft_core nlohmann_json::nlohmann_json)
# The RGB-D experiments need the PCL stage (heft_rgbd): only heft-full links them.
add_library(heft_experiments_rgbd STATIC experiments/rgbd_experiment.cpp experiments/radial_shapes_experiment.cpp)
target_link_libraries(heft_experiments_rgbd PUBLIC heft_experiments heft_rgbd)
