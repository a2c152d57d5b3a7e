# libFuzzer targets, one per reader of outside data (cmake --preset fuzz; clang 14).
# Each links the library it fuzzes; fuzz/corpus/<target>/ holds its seed inputs, and
# fuzz/run-all runs every target for a bounded time. In the ordinary build with tests, each target
# is also built as replay_<target> (replay_main.cpp: no libFuzzer), which test_fuzz_regressions
# runs on every found input of tests/data/fuzz/.
set(CSLENS_FUZZ_TARGETS dataset features cae mtrnn recognition generation npy table world_config)
set(deps_dataset cslens_core)
set(deps_features cslens_nn cslens_mtrnn)
set(deps_cae cslens_nn)
set(deps_mtrnn cslens_mtrnn cslens_analysis)
set(deps_recognition cslens_mtrnn cslens_analysis)
set(deps_generation cslens_figures cslens_mtrnn)
set(deps_npy cslens_core)
set(deps_table cslens_analysis)
set(deps_world_config cslens_world)
if(CSLENS_BUILD_TESTS)
  foreach(t ${CSLENS_FUZZ_TARGETS})
    add_executable(replay_${t} fuzz_${t}.cpp replay_main.cpp)
    target_link_libraries(replay_${t} PRIVATE ${deps_${t}} cslens_warnings)
    target_include_directories(replay_${t} PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/lib)
  endforeach()
endif()
if(NOT CSLENS_BUILD_FUZZ)
  return()
endif()

add_custom_target(fuzz_all)
foreach(t ${CSLENS_FUZZ_TARGETS})
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE ${deps_${t}} cslens_warnings)
  target_include_directories(fuzz_${t} PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/lib)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzz_all fuzz_${t})
endforeach()

# The seed writer of fuzz/make-corpus (test helpers make the synthetic inputs).
add_executable(make_seeds make_seeds.cpp)
target_link_libraries(make_seeds PRIVATE cslens_core cslens_nn cslens_warnings)
target_include_directories(make_seeds PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(make_seeds PRIVATE CSLENS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_options(make_seeds PRIVATE -fsanitize=address,undefined)
add_dependencies(fuzz_all make_seeds)
