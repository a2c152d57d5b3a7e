add_library(cslens_core
  allocation.cpp
  atomic_file.cpp
  background_save.cpp
  dataset.cpp
  frame_source.cpp
  eipl_layout.cpp
  h5.cpp
  npy.cpp
  paths.cpp
  progress.cpp
  ranks.cpp
  run_layout.cpp
  text_file.cpp
  thread_team.cpp
)
target_include_directories(cslens_core PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(cslens_core PUBLIC Eigen3::Eigen cslens_hdf5 nlohmann_json::nlohmann_json
                      PRIVATE cslens_warnings)
target_link_libraries(cslens_core PUBLIC Threads::Threads)
# std::sqrt without errno: the exact square root inlines and vectorises (Adam's update, optim.hpp).
# No rounding changes: only errno is no longer set for sqrt of a negative number.
target_compile_options(cslens_core PUBLIC -fno-math-errno)
if(MPI_C_FOUND)
  target_link_libraries(cslens_core PRIVATE MPI::MPI_C)
  set_source_files_properties(ranks.cpp PROPERTIES COMPILE_DEFINITIONS CSLENS_HAVE_MPI)
endif()
