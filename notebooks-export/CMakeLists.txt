# notebooks-export/: a run as a Jupyter notebook, a TensorBoard projector export and a self-contained
# HTML explorer (uses everything below; explorer/ holds the page's own JavaScript and CSS, compiled in).
set(assets ${CMAKE_CURRENT_SOURCE_DIR}/explorer/explorer.js ${CMAKE_CURRENT_SOURCE_DIR}/explorer/explorer.css)
set(embedded ${CMAKE_CURRENT_BINARY_DIR}/explorer_assets.cpp)
add_custom_command(
  OUTPUT ${embedded}
  COMMAND ${CMAKE_COMMAND} -DOUT=${embedded} -DJS=${CMAKE_CURRENT_SOURCE_DIR}/explorer/explorer.js
          -DCSS=${CMAKE_CURRENT_SOURCE_DIR}/explorer/explorer.css -P ${CMAKE_CURRENT_SOURCE_DIR}/explorer/embed.cmake
  DEPENDS ${assets} ${CMAKE_CURRENT_SOURCE_DIR}/explorer/embed.cmake
  COMMENT "Embedding the HTML explorer's JavaScript and CSS")
add_library(cslens_exports
  run_export.cpp
  projector.cpp
  notebook.cpp
  html.cpp
  ${embedded}
)
target_include_directories(cslens_exports PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cslens_exports PUBLIC cslens_core cslens_analysis cslens_mtrnn cslens_nn cslens_figures cslens_render
                      OpenCV::imgproc PRIVATE cslens_warnings)
