#pragma once
// Temporary files that cannot outlive the process: created under a fresh name (exclusively, mode
// 0600, not inherited by child processes), then unlinked at once, so that the open file stays
// readable and writable while no name points to it. The system frees it when it is closed,
// however the process ends (an error, Ctrl-C, a kill, running out of memory).
#include <cstdio>
#include <memory>
#include <string>

namespace convect::core {

/// Closes its file when it goes.
using ScratchFile = std::unique_ptr<std::FILE, int (*)(std::FILE*)>;

/// Creates a new file named `prefix` and six more characters, for writing and reading back,
/// and removes its name. Throws OutputError (about `for_output`, naming the file and the
/// system's reason) when it cannot.
ScratchFile open_scratch_file(const std::string& prefix, const std::string& for_output);

}  // namespace convect::core
