# Writes OUT, a C++ source defining kExplorerJs and kExplorerCss from the files JS and CSS.
file(READ ${JS} js)
file(READ ${CSS} css)
foreach(text js css)
  string(FIND "${${text}}" ")cslens_asset\"" bad)
  if(NOT bad EQUAL -1)
    message(FATAL_ERROR "${text} holds the raw-string delimiter )cslens_asset\"")
  endif()
endforeach()
file(WRITE ${OUT} "// Generated from notebooks-export/explorer/ by embed.cmake; do not edit.\n"
  "#include \"explorer_assets.hpp\"\n"
  "namespace cslens::exports {\n"
  "const char* const kExplorerJs = R\"cslens_asset(${js})cslens_asset\";\n"
  "const char* const kExplorerCss = R\"cslens_asset(${css})cslens_asset\";\n"
  "}  // namespace cslens::exports\n")
