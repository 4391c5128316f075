# Fuzz harnesses for every parser a user's file or a peer's line reaches. With clang and
# -DHEFT_LIBFUZZER=ON they link libFuzzer; otherwise (GCC, the default) the standalone driver,
# which takes the same command line. Each CTest entry runs one harness for HEFT_FUZZ_SECONDS over
# its seeds (tests/fuzz/seeds), its regression inputs (tests/fuzz/regressions: every crash found,
# kept) and, where present, real files from ../shared/data. Under the debug-asan preset they run
# with AddressSanitizer and UndefinedBehaviorSanitizer. A long run by hand:
#   build/release/tests/fuzz/fuzz_pcd -max_total_time=600 tests/fuzz/seeds/pcd tests/fuzz/regressions/pcd
option(HEFT_LIBFUZZER "Link the fuzz harnesses with libFuzzer (clang only)" OFF)
set(HEFT_FUZZ_SECONDS 8 CACHE STRING "Seconds each fuzz harness runs in the test suite")

set(CMAKE_AUTOMOC OFF)
if(NOT HEFT_LIBFUZZER)
  add_library(heft_fuzz_driver OBJECT standalone_driver.cpp)
  target_link_libraries(heft_fuzz_driver PRIVATE heft_core)  # for its include path
endif()

# heft_fuzz(NAME LIBRARIES... [SHARED paths under ../shared/data]): one harness and its CTest run.
function(heft_fuzz name)
  cmake_parse_arguments(F "" "" "LIBS;SHARED" ${ARGN})
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${F_LIBS})
  if(HEFT_LIBFUZZER)
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  else()
    target_sources(fuzz_${name} PRIVATE $<TARGET_OBJECTS:heft_fuzz_driver>)
  endif()
  set(corpora ${CMAKE_CURRENT_SOURCE_DIR}/seeds/${name})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    list(APPEND corpora ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  endif()
  foreach(s ${F_SHARED})
    list(APPEND corpora ${HEFT_SHARED_DATA}/${s})  # skipped by the driver when absent
  endforeach()
  add_test(NAME fuzz.${name} COMMAND fuzz_${name} -max_total_time=${HEFT_FUZZ_SECONDS} -seed=1 -timeout=30 ${corpora})
  # A failed allocation returns null under ASan (OpenCV then throws, which the harness reports as
  # a bare library error) instead of ending the run: the finding is the harness's to name.
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 300
                       ENVIRONMENT "ASAN_OPTIONS=allocator_may_return_null=1:max_allocation_size_mb=4096"
                       FAIL_REGULAR_EXPRESSION "==fuzz== input written|ERROR: AddressSanitizer|ERROR: LeakSanitizer|runtime error:")
endfunction()

heft_fuzz(pcd LIBS heft_rgbd heft_core SHARED pointclouds/milk.pcd)
heft_fuzz(db_import LIBS heft_core)
heft_fuzz(arm_protocol LIBS heft_hw heft_core nlohmann_json::nlohmann_json)
heft_fuzz(calibration LIBS heft_core SHARED stereo/middlebury-motorcycle/calib.txt)
heft_fuzz(recording LIBS heft_hw heft_core)
heft_fuzz(labels LIBS heft_core)
heft_fuzz(image_truth LIBS heft_core SHARED recognition/museum/truth.json)
heft_fuzz(depth_image LIBS heft_core)
heft_fuzz(index_file LIBS heft_core nlohmann_json::nlohmann_json)
heft_fuzz(param_sets LIBS heft_hw heft_core)
