find_package(GTest REQUIRED)
include(GoogleTest)

# The shared test data (tests/data_programs/make_test_data.cc): generated once
# per ctest run by a fixture's set-up test into test_fixtures/<kind>, then
# only read by the tests, which find it through POSESYNTH_TEST_FIXTURES_DIR
# (a test program run by hand, without it, runs the program itself:
# tests/shared_test_data.h). The program links synth and forest, which
# generate and train the data, so that the test programs need not.
set(POSESYNTH_TEST_FIXTURES_DIR ${PROJECT_BINARY_DIR}/test_fixtures)
add_executable(posesynth_make_test_data data_programs/make_test_data.cc)
target_compile_options(posesynth_make_test_data PRIVATE ${POSESYNTH_WARNINGS})
target_link_libraries(posesynth_make_test_data PRIVATE posesynth_synth
                      posesynth_forest)
target_compile_definitions(posesynth_make_test_data PRIVATE
    POSESYNTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# One set-up test, TestData.<kind>, per kind of data; a module's test program
# requires the one fixture <module>_data, whose set-up tests make every kind
# it reads (one name: gtest_discover_tests's PROPERTIES take no list value).
set(POSESYNTH_TEST_DATA_KINDS tiny_estimation train_forest_app forest_bop
    train_cnn_app)
set(POSESYNTH_TEST_DATA_FIXTURE_tiny_estimation estimate_data)
set(POSESYNTH_TEST_DATA_FIXTURE_train_forest_app forest_data)
set(POSESYNTH_TEST_DATA_FIXTURE_forest_bop forest_data)
set(POSESYNTH_TEST_DATA_FIXTURE_train_cnn_app train_data)
set(POSESYNTH_TEST_DATA_FIXTURES)
foreach(kind ${POSESYNTH_TEST_DATA_KINDS})
  set(fixture ${POSESYNTH_TEST_DATA_FIXTURE_${kind}})
  string(REGEX REPLACE "_data$" "" label ${fixture})
  add_test(NAME TestData.${kind}
           COMMAND posesynth_make_test_data ${kind}
                   ${POSESYNTH_TEST_FIXTURES_DIR}/${kind})
  set_tests_properties(TestData.${kind} PROPERTIES FIXTURES_SETUP ${fixture}
                       LABELS ${label})
  list(APPEND POSESYNTH_TEST_DATA_FIXTURES ${fixture})
endforeach()

# tests/<module>/*_test.cc form the test program posesynth_<module>_tests.
file(GLOB test_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${test_dirs})
  get_filename_component(module ${dir} NAME)
  if(NOT IS_DIRECTORY ${dir} OR module STREQUAL "data" OR module STREQUAL "benchmarks"
     OR module STREQUAL "install" OR module STREQUAL "data_programs")
    continue()
  endif()
  file(GLOB sources CONFIGURE_DEPENDS ${dir}/*_test.cc ${dir}/*_testing.cc)
  # <name>_example_test.cc runs the program examples/<name>.
  if(NOT POSESYNTH_BUILD_EXAMPLES)
    list(FILTER sources EXCLUDE REGEX "_example_test\\.cc$")
  endif()
  if(NOT sources OR NOT TARGET posesynth_${module})
    continue()
  endif()
  set(target posesynth_${module}_tests)
  add_executable(${target} ${sources})
  target_compile_options(${target} PRIVATE ${POSESYNTH_WARNINGS})
  # A module's tests link that module only (it brings the modules below);
  # what needs a module above lives in that module's tests, and data that
  # need one come from posesynth_make_test_data.
  target_link_libraries(${target} PRIVATE posesynth_${module}
                        GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE
      POSESYNTH_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
      POSESYNTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      POSESYNTH_BINARY_DIR="${PROJECT_BINARY_DIR}"
      POSESYNTH_MAKE_TEST_DATA="$<TARGET_FILE:posesynth_make_test_data>")
  # Labelled by module: ctest -L '^(core|io)$' runs those modules' tests.
  # ::testing::TempDir() is the build tree's tests/tmp, not the user's /tmp.
  set(test_tmpdir ${CMAKE_CURRENT_BINARY_DIR}/tmp)
  file(MAKE_DIRECTORY ${test_tmpdir})
  set(properties LABELS ${module} ENVIRONMENT_MODIFICATION
      TEST_TMPDIR=set:${test_tmpdir})
  if(${module}_data IN_LIST POSESYNTH_TEST_DATA_FIXTURES)
    add_dependencies(${target} posesynth_make_test_data)
    list(APPEND properties FIXTURES_REQUIRED ${module}_data ENVIRONMENT
         POSESYNTH_TEST_FIXTURES_DIR=${POSESYNTH_TEST_FIXTURES_DIR})
  endif()
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60
                       WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                       PROPERTIES ${properties})
endforeach()

if(TARGET posesynth_estimate_tests AND TARGET app_posesynth_ablate)
  add_dependencies(posesynth_estimate_tests app_posesynth_ablate app_posesynth_probe_energy
                   app_posesynth_estimate app_posesynth_tune_energy)
endif()
if(TARGET posesynth_estimate_tests AND TARGET example_estimate_one_frame)
  add_dependencies(posesynth_estimate_tests example_estimate_one_frame)
endif()
if(TARGET posesynth_eval_tests AND TARGET app_posesynth_eval)
  add_dependencies(posesynth_eval_tests app_posesynth_eval
                   app_posesynth_color_stats app_posesynth_stand_in_depth)
endif()
if(TARGET posesynth_energy_tests AND TARGET app_posesynth_tune_energy)
  add_dependencies(posesynth_energy_tests app_posesynth_tune_energy)
endif()
if(TARGET posesynth_synth_tests AND TARGET app_posesynth_generate)
  add_dependencies(posesynth_synth_tests app_posesynth_generate
                   app_posesynth_stand_in_depth)
endif()
if(TARGET posesynth_train_tests AND TARGET app_posesynth_train_cnn)
  add_dependencies(posesynth_train_tests app_posesynth_train_cnn
                   app_posesynth_tune_residual)
endif()
if(TARGET posesynth_bundle_tests AND TARGET app_posesynth_train_models)
  # posesynth_train_models runs the others; config_flags_test asks every
  # program for its flags.
  add_dependencies(posesynth_bundle_tests ${POSESYNTH_APPS})
endif()
if(TARGET posesynth_bundle_tests AND TARGET example_estimate_with_bundle)
  add_dependencies(posesynth_bundle_tests example_estimate_with_bundle)
endif()
if(TARGET posesynth_forest_tests AND TARGET app_posesynth_train_forest)
  add_dependencies(posesynth_forest_tests app_posesynth_train_forest
                   app_posesynth_stand_in_depth)
endif()
# The forest tests rewrite version 3 files (zlib) as the older versions.
if(TARGET posesynth_forest_tests)
  target_link_libraries(posesynth_forest_tests PRIVATE ZLIB::ZLIB)
endif()

if(POSESYNTH_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB benchmark_sources CONFIGURE_DEPENDS
       ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/*_benchmark.cc)
  foreach(source ${benchmark_sources})
    get_filename_component(name ${source} NAME_WE)
    add_executable(${name} ${source})
    target_compile_options(${name} PRIVATE ${POSESYNTH_WARNINGS})
    target_link_libraries(${name} PRIVATE posesynth benchmark::benchmark_main)
    target_compile_definitions(${name} PRIVATE
        POSESYNTH_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
        POSESYNTH_BINARY_DIR="${PROJECT_BINARY_DIR}")
  endforeach()
endif()

# cmake --install gives a package that another project can find_package().
add_test(NAME InstallAndFindPackage
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh
                 ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
