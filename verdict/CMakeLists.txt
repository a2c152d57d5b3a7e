# verdict/: whether a run reproduced the paper's Table II, by which evidence (uses everything below).
add_library(cslens_verdict
  rule.cpp
  evidence.cpp
  verdict.cpp
  sweep_summary.cpp
)
target_include_directories(cslens_verdict PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cslens_verdict PUBLIC cslens_core cslens_world cslens_analysis cslens_mtrnn cslens_nn cslens_figures
                      PRIVATE cslens_warnings)
