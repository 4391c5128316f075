# heft_core: the engine and the algorithms. No Qt here (OpenCV, Eigen, SQLite, PCL only).
add_library(heft_core STATIC
  params.cpp
  ground_truth.cpp
  calibration.cpp
  sift_features.cpp
  stereo_matcher.cpp
  eval/scorer.cpp
  eval/feature_counts.cpp
  teach/trajectory_tracker.cpp
  teach/snapshot.cpp
  teach/snapshotter.cpp
  teach/arm_database.cpp
  teach/motion_filter.cpp
  teach/refiner.cpp
  teach/teaching_engine.cpp
  teach/engine_runner.cpp
  db/statement.cpp
  db/sqlite_error.cpp
  db/schema.cpp
  db/object_database.cpp
  db/db_json.cpp
  recog/recognizer.cpp
  recog/test_set.cpp
  recog/comparison.cpp
  label/label_files.cpp
  label/manual_database.cpp
  calib/stereo_calibrator.cpp
)
target_include_directories(heft_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(heft_core PUBLIC opencv_core opencv_imgproc opencv_features2d opencv_calib3d
                      opencv_flann opencv_imgcodecs Eigen3::Eigen Threads::Threads
                      SQLite::SQLite3 nlohmann_json::nlohmann_json)
