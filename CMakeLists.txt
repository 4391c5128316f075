cmake_minimum_required(VERSION 3.25)
# C is enabled because VTK's MPI dependency (later issues) needs it.
project(heft VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(HEFT_BUILD_TESTS "Build Heft's tests and benchmarks" ON)
option(HEFT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(HEFT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
option(HEFT_TSAN "Build with ThreadSanitizer (the tsan preset)" OFF)
if(HEFT_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# CI turns warnings into errors, so a new one cannot land unnoticed.
option(HEFT_WERROR "Treat compiler warnings as errors" OFF)
if(HEFT_WERROR)
  add_compile_options(-Werror)
  # GCC 12's flow-based warnings report false positives inside libstdc++ and Eigen at -O3
  # (GCC bugs 105329, 105651, 107138): they stay warnings, not errors.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-error=restrict -Wno-error=maybe-uninitialized -Wno-error=array-bounds
                        -Wno-error=stringop-overflow -Wno-error=stringop-overread)
  endif()
endif()

# Explicit OpenCV components: a bare find_package(OpenCV) fails together with VTK (opencv_viz).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc features2d calib3d flann imgcodecs videoio video)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(PostgreSQL REQUIRED)  # libpq: a lab's shared object store
find_package(JPEG REQUIRED)  # libjpeg itself: its warnings tell a damaged JPEG that OpenCV decodes as whole
# hnswlib (header only, libhnswlib-dev): the recognizer's nearest-neighbour graph over SIFT's bytes.
find_path(HNSWLIB_INCLUDE_DIR hnswlib/hnswlib.h REQUIRED)
find_package(Qt6 6.2 REQUIRED COMPONENTS Core Gui Widgets OpenGLWidgets Charts Svg)
# PCL for the RGB-D path (paper 2): never its visualization module (Qt5 through VTK).
# Before VTK: PCL's own find_package(VTK) rewrites VTK_LIBRARIES, which the 3D view links.
find_package(PCL 1.12 REQUIRED COMPONENTS common io filters sample_consensus search kdtree segmentation)
# VTK without its Qt modules (Debian builds them against Qt5): the 3D view drives VTK itself.
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel RenderingCore RenderingOpenGL2
             RenderingUI InteractionStyle)


# The git revision, refreshed on every build (cmake/git_revision.cmake rewrites it only on change).
set(HEFT_GENERATED_DIR ${CMAKE_BINARY_DIR}/generated)
add_custom_target(heft_git_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT=${HEFT_GENERATED_DIR}/heft_git_revision.h
          -P ${CMAKE_SOURCE_DIR}/cmake/git_revision.cmake
  BYPRODUCTS ${HEFT_GENERATED_DIR}/heft_git_revision.h
  COMMENT "Git revision")

add_subdirectory(core)
add_subdirectory(hw)
add_subdirectory(ui)
add_subdirectory(app)

if(HEFT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

include(packaging/install.cmake)
include(packaging/cpack.cmake)
