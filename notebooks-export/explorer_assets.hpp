// The HTML explorer's JavaScript and CSS (explorer/), compiled into cslens by explorer/embed.cmake.
#pragma once

namespace cslens::exports {

extern const char* const kExplorerJs;
extern const char* const kExplorerCss;

}  // namespace cslens::exports
