cmake_minimum_required(VERSION 3.18)
project(posesynth VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Modules are shared libraries, so that private dependencies (libtorch inside
# the cnn module) do not leak into the exported link interface.
set(BUILD_SHARED_LIBS ON)

option(POSESYNTH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(POSESYNTH_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(POSESYNTH_BUILD_EXAMPLES "Build the examples of the library's API" ON)
option(POSESYNTH_WERROR "Treat warnings in project code as errors" ON)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(PosesynthDependencies)

set(CMAKE_INSTALL_RPATH "${CMAKE_INSTALL_FULL_LIBDIR}")
set(CMAKE_INSTALL_RPATH_USE_LINK_PATH ON)

set(POSESYNTH_WARNINGS -Wall -Wextra)
if(POSESYNTH_WERROR)
  list(APPEND POSESYNTH_WARNINGS -Werror)
endif()

# One shared library per module, sources src/<module>/*.cc, public headers
# include/posesynth/<module>/*.h. A module links only the modules below it.
set(POSESYNTH_MODULES)
function(posesynth_module name)
  cmake_parse_arguments(ARG "" "" "PUBLIC;PRIVATE" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${name}/*.cc)
  if(NOT sources)
    return()
  endif()
  set(target posesynth_${name})
  add_library(${target} ${sources})
  add_library(posesynth::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name}
                                             OUTPUT_NAME posesynth_${name})
  target_include_directories(${target} PUBLIC
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_options(${target} PRIVATE ${POSESYNTH_WARNINGS})
  # A module below that has no sources yet is skipped; its headers still come
  # through the shared include directory.
  if(NOT name STREQUAL "core")
    target_link_libraries(${target} PUBLIC posesynth_core)
  endif()
  foreach(scope PUBLIC PRIVATE)
    set(deps)
    foreach(dep ${ARG_${scope}})
      if(dep MATCHES "^posesynth_" AND NOT TARGET ${dep})
        continue()
      endif()
      list(APPEND deps ${dep})
    endforeach()
    target_link_libraries(${target} ${scope} ${deps})
  endforeach()
  set(POSESYNTH_MODULES ${POSESYNTH_MODULES} ${target} PARENT_SCOPE)
endfunction()

posesynth_module(core PUBLIC Eigen3::Eigen Ceres::ceres opencv_core glog::glog)
posesynth_module(io PUBLIC posesynth_core opencv_imgcodecs opencv_imgproc
                 PRIVATE nlohmann_json::nlohmann_json assimp::assimp
                         meshoptimizer::meshoptimizer)
posesynth_module(eval PUBLIC posesynth_io PRIVATE nanoflann::nanoflann
                 nlohmann_json::nlohmann_json)
posesynth_module(render PUBLIC posesynth_io PRIVATE ${OSMESA_LIBRARIES}
                 meshoptimizer::meshoptimizer)
posesynth_module(synth PUBLIC posesynth_render posesynth_io
                 PRIVATE OpenMP::OpenMP_CXX)
posesynth_module(forest PUBLIC posesynth_io posesynth_render PRIVATE OpenMP::OpenMP_CXX
                 ZLIB::ZLIB)
# The forest's feature probes round with floor(), one instruction (roundss)
# from SSE4.1 on, a dozen before it; x86-64-v2 (SSE4.2, 2009 on) adds no FMA,
# so results stay bit-identical to a baseline build.
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-march=x86-64-v2 POSESYNTH_HAS_X86_64_V2)
if(POSESYNTH_HAS_X86_64_V2 AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  target_compile_options(posesynth_forest PRIVATE -march=x86-64-v2)
endif()
posesynth_module(cnn PUBLIC posesynth_core PRIVATE ${TORCH_LIBRARIES})
# TanhInPlace's loop computes both sides of its conditional expressions;
# only without trapping math may the compiler vectorise it for AVX2 and SSE2
# (AVX-512 masks the sides).
set_source_files_properties(src/cnn/vector_tanh.cc PROPERTIES COMPILE_OPTIONS
                            -fno-trapping-math)
posesynth_module(energy PUBLIC posesynth_forest posesynth_render posesynth_cnn
                 posesynth_eval)
posesynth_module(estimate PUBLIC posesynth_energy PRIVATE OpenMP::OpenMP_CXX)
posesynth_module(train PUBLIC posesynth_estimate posesynth_eval posesynth_cnn)
posesynth_module(bundle PUBLIC posesynth_estimate PRIVATE
                 nlohmann_json::nlohmann_json)

# posesynth::posesynth: every module.
add_library(posesynth INTERFACE)
add_library(posesynth::posesynth ALIAS posesynth)
target_link_libraries(posesynth INTERFACE ${POSESYNTH_MODULES})

# Apps: apps/<name>.cc is the program <name>.
file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/*.cc)
set(POSESYNTH_APPS)
foreach(source ${app_sources})
  # The target is app_<name> (posesynth_eval is also a library's name); the
  # program keeps its name.
  get_filename_component(app ${source} NAME_WE)
  add_executable(app_${app} ${source})
  set_target_properties(app_${app} PROPERTIES OUTPUT_NAME ${app})
  target_compile_options(app_${app} PRIVATE ${POSESYNTH_WARNINGS})
  target_link_libraries(app_${app} PRIVATE posesynth gflags)
  # posesynth_train_models finds configs/ and data/ there by default.
  target_compile_definitions(app_${app} PRIVATE
      POSESYNTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  list(APPEND POSESYNTH_APPS app_${app})
endforeach()

# posesynth_train_models records the commit it was built from in its
# bundles: a header rewritten on every build when the commit changes.
set(POSESYNTH_GENERATED_DIR ${PROJECT_BINARY_DIR}/generated)
add_custom_target(posesynth_commit ALL
    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -DOUT=${POSESYNTH_GENERATED_DIR}/posesynth_commit.h
            -P ${PROJECT_SOURCE_DIR}/cmake/write_commit.cmake
    BYPRODUCTS ${POSESYNTH_GENERATED_DIR}/posesynth_commit.h
    COMMENT "posesynth_commit.h")
add_dependencies(app_posesynth_train_models posesynth_commit)
target_include_directories(app_posesynth_train_models PRIVATE
                           ${POSESYNTH_GENERATED_DIR})

# Examples: examples/<name>.cc is the program examples/<name>, a user's
# program of the library (posesynth::posesynth only, no app header).
if(POSESYNTH_BUILD_EXAMPLES)
  file(GLOB example_sources CONFIGURE_DEPENDS
       ${CMAKE_CURRENT_SOURCE_DIR}/examples/*.cc)
  foreach(source ${example_sources})
    get_filename_component(example ${source} NAME_WE)
    add_executable(example_${example} ${source})
    set_target_properties(example_${example} PROPERTIES
        OUTPUT_NAME ${example}
        RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/examples)
    target_compile_options(example_${example} PRIVATE ${POSESYNTH_WARNINGS})
    target_link_libraries(example_${example} PRIVATE posesynth::posesynth)
  endforeach()
endif()

if(POSESYNTH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(fuzz)

install(TARGETS ${POSESYNTH_MODULES} posesynth EXPORT posesynthTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(POSESYNTH_APPS)
  install(TARGETS ${POSESYNTH_APPS} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(DIRECTORY include/posesynth DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY configs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/posesynth/configs)
install(EXPORT posesynthTargets NAMESPACE posesynth::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/posesynth)
configure_package_config_file(cmake/posesynthConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/posesynthConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/posesynth)
write_basic_package_version_file(
    ${CMAKE_CURRENT_BINARY_DIR}/posesynthConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/posesynthConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/posesynthConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/posesynth)
