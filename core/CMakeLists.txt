# heft_core: the engine and the algorithms. No Qt here (OpenCV, Eigen, SQLite, libpq, PCL only).
add_library(heft_core STATIC
  params.cpp
  session_kind.cpp
  ground_truth.cpp
  calibration.cpp
  sift_features.cpp
  parallel_tasks.cpp
  stereo_matcher.cpp
  eval/scorer.cpp
  eval/track_drift.cpp
  eval/image_recognition_eval.cpp
  eval/feature_counts.cpp
  eval/statistics.cpp
  eval/paper_tables.cpp
  teach/trajectory_tracker.cpp
  teach/snapshot.cpp
  teach/snapshotter.cpp
  teach/arm_database.cpp
  teach/clock_offset.cpp
  teach/motion_filter.cpp
  teach/refiner.cpp
  teach/feature_region.cpp
  teach/teaching_engine.cpp
  teach/engine_runner.cpp
  db/sql_connection.cpp
  db/sqlite_connection.cpp
  db/postgres_connection.cpp
  db/statement.cpp
  db/sqlite_error.cpp
  db/schema.cpp
  db/object_database.cpp
  db/object_database_sessions.cpp
  db/object_database_test_images.cpp
  db/row_codec.cpp
  db/database_merge.cpp
  db/rgbd_views.cpp
  db/db_json.cpp
  db/database_check.cpp
  db/refine_stored.cpp
  db/feature_subset.cpp
  recog/feature_size.cpp
  recog/learn_params.cpp
  recog/stereo_scene.cpp
  recog/object_frame.cpp
  recog/object_model.cpp
  recog/pose_refine.cpp
  recog/rigid_ransac.cpp
  recog/verification.cpp
  recog/acceptance/pipelines.cpp
  recog/acceptance/enough_homography_inliers.cpp
  recog/acceptance/plausible_homography.cpp
  recog/acceptance/homography_not_chance.cpp
  recog/acceptance/enough_rigid_inliers.cpp
  recog/acceptance/rigid_not_chance.cpp
  recog/pair_distances.cpp
  recog/rigid_chance.cpp
  recog/layout.cpp
  recog/recognizer.cpp
  recog/recognizer_image.cpp
  recog/recognizer_stereo.cpp
  recog/arbitration.cpp
  recog/view_matches.cpp
  recog/index_file.cpp
  recog/feature_store.cpp
  recog/hnsw_index.cpp
  recog/kdtree_file.cpp
  recog/test_set.cpp
  recog/comparison.cpp
  label/grab_cut.cpp
  label/label_files.cpp
  label/manual_database.cpp
  calib/hand_eye.cpp
  calib/hand_eye_file.cpp
  calib/stereo_calibrator.cpp
  rgbd/extract_params.cpp
  rgbd/bag_of_words.cpp
  rgbd/object_mask.cpp
  rgbd/rgbd_classifier.cpp
  rgbd/rgbd_database.cpp
  rgbd/rgbd_features.cpp
  rgbd/pcd_header.cpp
  io/atomic_file.cpp
  io/mapped_file.cpp
  io/yaml_file.cpp
  io/image_file.cpp
  io/json_strict.cpp
  io/jpeg_check.cpp
)
target_include_directories(heft_core PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(heft_core SYSTEM PRIVATE ${HNSWLIB_INCLUDE_DIR})
target_link_libraries(heft_core PUBLIC opencv_core opencv_imgproc opencv_features2d opencv_calib3d opencv_video
                      opencv_flann opencv_imgcodecs Eigen3::Eigen Threads::Threads
                      SQLite::SQLite3 PostgreSQL::PostgreSQL nlohmann_json::nlohmann_json JPEG::JPEG)

# heft_rgbd: table-top extraction with PCL, apart so that only what needs PCL compiles against it.
add_library(heft_rgbd STATIC rgbd/table_top.cpp rgbd/rgbd_pipeline.cpp)
# PCL's own libraries only: its CMake targets bring VTK's Qt5 modules, which clash with Qt 6 (the
# shared libraries find their VTK at run time by themselves).
set(HEFT_PCL_LIBRARIES)
foreach(lib common io filters sample_consensus search kdtree segmentation features octree)
  list(APPEND HEFT_PCL_LIBRARIES $<TARGET_FILE:pcl_${lib}>)
endforeach()
target_link_libraries(heft_rgbd PUBLIC heft_core PRIVATE ${HEFT_PCL_LIBRARIES})
target_include_directories(heft_rgbd SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(heft_rgbd PRIVATE ${PCL_DEFINITIONS})

# The stereo matcher's correlation loops take square roots that can never be of a negative
# number there; without errno for sqrt the compiler vectorises them (results are unchanged).
set_source_files_properties(stereo_matcher.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
