# tests/: one GoogleTest executable per source folder concept; labels "fast" (default) or "slow".
find_package(GTest REQUIRED)
include(GoogleTest)
# The cross-checks use Debian's python3 with numpy, h5py and scikit-learn (scripts/install-deps):
# prefer /usr/bin/python3 over any other python3 on PATH (pyenv, venvs) that lacks them.
find_program(CSLENS_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT CSLENS_PYTHON3)
  find_program(CSLENS_PYTHON3 NAMES python3)
endif()
set(Python3_EXECUTABLE ${CSLENS_PYTHON3})

# cslens_test(<name> SOURCES ... LIBS ... [LABEL fast|slow] [PROPS <ctest property> <value> ...])
function(cslens_test name)
  cmake_parse_arguments(T "" "LABEL" "SOURCES;LIBS;PROPS" ${ARGN})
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
  gtest_discover_tests(${name} PROPERTIES LABELS ${T_LABEL} ${T_PROPS} DISCOVERY_TIMEOUT 60)
endfunction()

cslens_test(test_core SOURCES core_test.cpp LIBS cslens_core)
cslens_test(test_mtrnn_gradient SOURCES mtrnn_gradient_test.cpp LIBS cslens_mtrnn)
cslens_test(test_analysis SOURCES analysis_core_test.cpp analysis_place_test.cpp LIBS cslens_analysis)
cslens_test(test_analysis_sklearn SOURCES analysis_sklearn_test.cpp LIBS cslens_analysis)
cslens_test(test_world_robot SOURCES world_robot_test.cpp LIBS cslens_world cslens_render)
cslens_test(test_world_sim SOURCES world_sim_test.cpp LIBS cslens_world cslens_render cslens_mtrnn)
cslens_test(test_world_play SOURCES world_play_test.cpp LIBS cslens_world cslens_render)
cslens_test(test_world_determinism SOURCES world_determinism_test.cpp LIBS cslens_world cslens_render LABEL slow)
cslens_test(test_mtrnn_training SOURCES mtrnn_training_test.cpp LIBS cslens_mtrnn)
cslens_test(test_mtrnn_schedule SOURCES mtrnn_schedule_test.cpp LIBS cslens_mtrnn)
cslens_test(test_analysis_cli SOURCES analysis_cli_test.cpp LIBS cslens_analysis)
cslens_test(test_mtrnn_cli SOURCES mtrnn_cli_test.cpp LIBS cslens_mtrnn cslens_nn)
cslens_test(test_nn_layers SOURCES nn_layers_test.cpp LIBS cslens_nn)
cslens_test(test_nn_cae SOURCES nn_cae_test.cpp LIBS cslens_nn)
cslens_test(test_nn_winograd SOURCES nn_winograd_test.cpp LIBS cslens_nn)
cslens_test(test_nn_cli SOURCES nn_cli_test.cpp LIBS cslens_core cslens_nn)
cslens_test(test_render_plot SOURCES render_plot_test.cpp LIBS cslens_render cslens_figures OpenCV::imgcodecs)
cslens_test(test_render_overlay SOURCES render_overlay_test.cpp LIBS cslens_figures)
cslens_test(test_figures SOURCES figures_test.cpp LIBS cslens_figures OpenCV::imgcodecs)
# The small end-to-end run is the fixture of the export tests, which read its directory.
cslens_test(test_reproduce SOURCES reproduce_test.cpp LIBS cslens_core LABEL slow PROPS FIXTURES_SETUP small_run)
cslens_test(test_export_cli SOURCES export_cli_test.cpp LIBS cslens_core LABEL slow PROPS FIXTURES_REQUIRED small_run)
# Short stages side by side against one at a time, over the small run's training files.
cslens_test(test_reproduce_jobs SOURCES reproduce_jobs_test.cpp LIBS cslens_core LABEL slow PROPS FIXTURES_REQUIRED small_run)
# kill -9 and resume, for training and for reproduce (whose reference is the small run).
# The inputs on which fuzz/ found a fault, read by the commands.
cslens_test(test_fuzz_regressions SOURCES fuzz_regressions_test.cpp LIBS cslens_core LABEL slow)
target_compile_definitions(test_fuzz_regressions PRIVATE CSLENS_FUZZ_REPLAY_DIR="$<TARGET_FILE_DIR:replay_dataset>")
# A full disk for every command that writes, over a copy of the small run.
cslens_test(test_fault_disk SOURCES fault_disk_test.cpp LIBS cslens_core LABEL slow PROPS FIXTURES_REQUIRED small_run)
cslens_test(test_fault_kill SOURCES fault_kill_test.cpp LIBS cslens_nn cslens_mtrnn LABEL slow PROPS FIXTURES_REQUIRED small_run)
cslens_test(test_verdict SOURCES verdict_test.cpp LIBS cslens_verdict)
cslens_test(test_verdict_cli SOURCES verdict_cli_test.cpp LIBS cslens_core LABEL slow)
cslens_test(test_reliability_cli SOURCES reliability_cli_test.cpp LIBS cslens_mtrnn)
cslens_test(test_fuzz_readers SOURCES fuzz_readers_test.cpp LIBS cslens_mtrnn LABEL slow)

# MPI: the commands that share their work over ranks, run with mpirun (loopback, oversubscribed).
# Only when this build has MPI and mpirun is installed; as root OpenMPI needs its two variables.
if(MPI_C_FOUND AND MPIEXEC_EXECUTABLE)
  cslens_test(test_mpi SOURCES mpi_test.cpp LIBS cslens_nn cslens_mtrnn LABEL slow)
  target_compile_definitions(test_mpi PRIVATE CSLENS_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
