# world/: the simulated NEXTAGE tool-use world (robot, tools, objects, physics, camera, dataset).
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/nextage_right_arm.urdf ${CMAKE_CURRENT_SOURCE_DIR}/default_config.json)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/nextage_right_arm.urdf CSLENS_URDF)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/default_config.json CSLENS_CONFIG)
configure_file(embedded.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/embedded.cpp @ONLY)

add_library(cslens_world
  ${CMAKE_CURRENT_BINARY_DIR}/embedded.cpp
  config.cpp
  effects.cpp
  physics.cpp
  palette.cpp
  play.cpp
  robot.cpp
  scene.cpp
  simulate.cpp
  trajectory.cpp
)
target_include_directories(cslens_world PUBLIC ${PROJECT_SOURCE_DIR} ${orocos_kdl_INCLUDE_DIRS} ${urdfdom_INCLUDE_DIRS})
target_link_libraries(cslens_world
  PUBLIC cslens_core cslens_render Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE ${orocos_kdl_LIBRARIES} ${urdfdom_LIBRARIES} PkgConfig::BULLET Threads::Threads cslens_warnings)
