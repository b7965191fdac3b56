#pragma once
// Temporary file names for crash-safe output (write, then rename onto the final name). Each
// name is unique per process and per call (".<name>.tmp-<pid>-<n><suffix>" in the same
// folder), so two runs, or two writers in one run, never share a temporary file.
#include <filesystem>
#include <string>

namespace rwmi {

// `suffix` is appended (e.g. ".png" for writers that insist on the extension).
std::filesystem::path unique_temporary_path(const std::filesystem::path& final_path,
                                            const std::string& suffix = "");

// Why a write into folder `dir` failed, as an errno value: the folder cannot be written
// (EACCES, ENOENT, ...), else `fallback` (the errno the failed call left, e.g. ENOSPC, EROFS)
// when non-zero, else ENOSPC when the file system has no free block. For rwmi::OutputError.
int diagnose_write_failure(const std::filesystem::path& dir, int fallback);

}  // namespace rwmi
