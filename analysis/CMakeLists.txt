# analysis: PCA, clustering, cluster metrics and placement of recognised points (uses lib/ only).
find_path(CSLENS_SPECTRA_INCLUDE_DIR Spectra/SymEigsSolver.h REQUIRED)  # Debian: libspectra-dev
add_library(cslens_analysis
  types.cpp
  io.cpp
  pca.cpp
  kmeans.cpp
  ward.cpp
  knn.cpp
  graph.cpp
  spectral.cpp
  label_metrics.cpp
  point_metrics.cpp
  factor_metrics.cpp
  chi2.cpp
  spread.cpp
  harmonic.cpp
  placement.cpp
)
target_include_directories(cslens_analysis PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(cslens_analysis SYSTEM PRIVATE ${CSLENS_SPECTRA_INCLUDE_DIR})
target_link_libraries(cslens_analysis PUBLIC cslens_core cslens_mtrnn Eigen3::Eigen SuiteSparse::CHOLMOD Threads::Threads
                      PRIVATE cslens_warnings)
