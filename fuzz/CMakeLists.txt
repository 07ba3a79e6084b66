# libFuzzer targets, one per loader: fuzz/<loader>_fuzzer.cc is the program
# <loader>_fuzzer. scripts/fuzz.sh builds them with clang in build-fuzz/,
# every module instrumented (-fsanitize=fuzzer-no-link,address,undefined in
# CMAKE_CXX_FLAGS), and runs them.
option(POSESYNTH_BUILD_FUZZERS "Build the libFuzzer targets of fuzz/ (clang)" OFF)
if(NOT POSESYNTH_BUILD_FUZZERS)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "POSESYNTH_BUILD_FUZZERS needs clang (libFuzzer); "
                      "scripts/fuzz.sh configures the build.")
endif()
if(NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize=fuzzer-no-link")
  message(WARNING "CMAKE_CXX_FLAGS lacks -fsanitize=fuzzer-no-link: the "
                  "modules are not instrumented, so the fuzzers see no "
                  "coverage of them (scripts/fuzz.sh sets the flags).")
endif()

add_library(posesynth_fuzz_input STATIC fuzz_input_file.cc)
target_compile_options(posesynth_fuzz_input PRIVATE ${POSESYNTH_WARNINGS})

# Each target and the module whose loader it exercises.
set(fuzzers
    scene_gt:posesynth_io scene_camera:posesynth_io
    scene_gt_info:posesynth_io models_info:posesynth_io camera:posesynth_io
    bop_results:posesynth_io mesh:posesynth_io image:posesynth_io
    forest:posesynth_forest weights:posesynth_cnn
    checkpoint:posesynth_train flagfile:posesynth_io)
foreach(entry ${fuzzers})
  string(REPLACE ":" ";" entry ${entry})
  list(GET entry 0 name)
  list(GET entry 1 module)
  add_executable(${name}_fuzzer ${name}_fuzzer.cc)
  target_compile_options(${name}_fuzzer PRIVATE ${POSESYNTH_WARNINGS}
                         -fsanitize=fuzzer)
  target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name}_fuzzer PRIVATE posesynth_fuzz_input ${module})
endforeach()
