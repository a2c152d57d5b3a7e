# cli/: the thin top. One file per command (cmd_<name>.cpp), registered in main.cpp.
add_executable(cslens
  main.cpp
  cmd_simulate.cpp
  cmd_train_mtrnn.cpp
  cmd_recognize.cpp
  cmd_generate.cpp
)
target_link_libraries(cslens PRIVATE cslens_core cslens_world cslens_render CLI11::CLI11 cslens_warnings)
target_link_libraries(cslens PRIVATE cslens_mtrnn)
install(TARGETS cslens RUNTIME DESTINATION bin)
