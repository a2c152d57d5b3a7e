# tests/: one GoogleTest executable per source folder concept; labels "fast" (default) or "slow".
find_package(GTest REQUIRED)
include(GoogleTest)
find_package(Python3 COMPONENTS Interpreter)

# cslens_test(<name> SOURCES ... LIBS ... [LABEL fast|slow])
function(cslens_test name)
  cmake_parse_arguments(T "" "LABEL" "SOURCES;LIBS" ${ARGN})
  if(NOT T_LABEL)
    set(T_LABEL fast)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main cslens_warnings)
  target_compile_definitions(${name} PRIVATE
    CSLENS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CSLENS_BINARY_DIR="${PROJECT_BINARY_DIR}"
    CSLENS_CLI="$<TARGET_FILE:cslens>"
    CSLENS_PYTHON="${Python3_EXECUTABLE}")
  gtest_discover_tests(${name} PROPERTIES LABELS ${T_LABEL} DISCOVERY_TIMEOUT 60)
endfunction()

cslens_test(test_core SOURCES core_test.cpp LIBS cslens_core)
