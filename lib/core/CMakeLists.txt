add_library(cslens_core
  atomic_file.cpp
  dataset.cpp
  eipl_layout.cpp
  h5.cpp
  npy.cpp
  paths.cpp
  progress.cpp
  run_layout.cpp
  text_file.cpp
)
target_include_directories(cslens_core PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(cslens_core PUBLIC Eigen3::Eigen cslens_hdf5 nlohmann_json::nlohmann_json
                      PRIVATE cslens_warnings)
