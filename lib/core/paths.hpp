// Paths that files record of their sources (model.h5's `cae`, `features`, ...) are relative to the
// working directory of the command that wrote them. After a run folder is moved or shared they no
// longer resolve as written; the source is then looked for beside the file that recorded it.
#pragma once
#include <string>

namespace cslens {

// `recorded` when it names an existing file; else the file of the same name in the folder of
// `recorder` (the file holding the record) when that exists; else "".
std::string resolve_recorded_path(const std::string& recorded, const std::string& recorder);

}  // namespace cslens
