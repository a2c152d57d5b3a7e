# cli/: the thin top. One file per command (cmd_<name>.cpp), registered in main.cpp.
add_executable(cslens
  main.cpp
  cmd_simulate.cpp
)
target_link_libraries(cslens PRIVATE cslens_core cslens_world cslens_render CLI11::CLI11 cslens_warnings)
install(TARGETS cslens RUNTIME DESTINATION bin)
