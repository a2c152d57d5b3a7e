# figures/: one source per figure of the paper (and beyond); all_figures makes the set of a run.
add_library(cslens_figures
  csv.cpp
  palette.cpp
  run_dir.cpp
  inputs.cpp
  fig5_joint_angles.cpp
  fig6_image_grid.cpp
  frames_compare.cpp
  fig7_8_transitions.cpp
  fig_overlay_strip.cpp
  fig9_pca.cpp
  fig_latent_charts.cpp
  registry.cpp
  all_figures.cpp
  synthetic_run.cpp
)
target_include_directories(cslens_figures PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cslens_figures PUBLIC cslens_core cslens_mtrnn cslens_render cslens_world cslens_analysis OpenCV::core
                      PRIVATE OpenCV::imgproc cslens_warnings)
