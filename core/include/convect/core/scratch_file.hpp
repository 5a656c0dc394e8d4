#pragma once
// Temporary files that cannot outlive the process: created, then unlinked at once, so that the
// open file stays readable and writable while no name points to it. The system frees it when it
// is closed, however the process ends (an error, Ctrl-C, a kill, running out of memory).
#include <cstdio>
#include <string>

namespace convect::core {

/// Creates the file `path` for writing and reading back (mode "w+b") and removes its name.
/// Throws OutputError (about `for_output`, naming `path` and the system's reason) when it cannot.
std::FILE* open_scratch_file(const std::string& path, const std::string& for_output);

}  // namespace convect::core
