// The paths that files record of their sources (model.h5's `cae`, `features`, `dataset`, ...).
//
// A file records each source relative to its own folder, so that a run directory keeps working
// after it is moved or shared; a source outside that folder's tree is recorded by its absolute
// path. The structs of the formats hold paths usable from the working directory: writers call
// recorded_path, readers resolve_recorded_path. A value with several sources joins them with " + ".
#pragma once
#include <string>

namespace cslens {

// What a file written to `recorder` records of `source` (a path from the working directory).
std::string recorded_path(const std::string& source, const std::string& recorder);

// The path from the working directory of what `recorder` records as `recorded`. Looked for, in
// order: relative to the recorder's folder (how files record their sources), or as written when
// absolute; relative to the folder of the file the recorder links to, when it is a link; as
// written, from the working directory (files of versions before 2026-12-17); a file of the same
// name beside the recorder, or beside the file it links to. When none exists, the first: the place
// the file should be. "" stays "".
std::string resolve_recorded_path(const std::string& recorded, const std::string& recorder);

}  // namespace cslens
