# cli/: the thin top. One file per command (cmd_<name>.cpp), registered in main.cpp.
add_executable(cslens
  main.cpp
  cmd_simulate.cpp
  cmd_execute.cpp
  cmd_reproduce.cpp
  cmd_train_mtrnn.cpp
  cmd_recognize.cpp
  cmd_generate.cpp
  points_input.cpp
  cluster_run.cpp
  cmd_pca.cpp
  cmd_cluster.cpp
  cmd_score.cpp
  cmd_place.cpp
  cmd_report.cpp
  cmd_train_cae.cpp
  cmd_encode.cpp
  cmd_decode.cpp
  cmd_figures.cpp
  cmd_frames.cpp
  cmd_verdict.cpp
  cmd_sweep.cpp
  cmd_export.cpp
  child_process.cpp
  options.cpp
)
target_link_libraries(cslens PRIVATE cslens_core cslens_analysis cslens_world cslens_render CLI11::CLI11 cslens_warnings)
target_link_libraries(cslens PRIVATE cslens_mtrnn)
target_link_libraries(cslens PRIVATE cslens_nn OpenCV::imgproc)
target_link_libraries(cslens PRIVATE cslens_figures cslens_verdict cslens_exports)
install(TARGETS cslens RUNTIME DESTINATION bin)
# CLI11 2.1 is header-only, and each file that registers options spends 10 to 18 s compiling its
# inline functions again; the commands are therefore compiled in batches of files (a unity build),
# which pays that cost once per batch.
set_target_properties(cslens PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 7)
