# render/: off-screen OpenGL (OSMesa) context, scene drawing, compositing.
add_library(cslens_render
  composite.cpp
  png.cpp
  renderer.cpp
  scene.cpp
  plot.cpp
  text.cpp
  overlay.cpp
  frame_grid.cpp
)
target_include_directories(cslens_render PUBLIC ${PROJECT_SOURCE_DIR})
# Link OSMesa alone for GL: linking -lGL first gives blank images.
target_link_libraries(cslens_render PUBLIC Eigen3::Eigen OpenCV::core cslens_core PRIVATE OpenCV::imgproc PNG::PNG PkgConfig::OSMESA PkgConfig::PLPLOT cslens_warnings)
