#pragma once
// Crash-safe file output: every file is first written under a temporary name in the same
// folder and then renamed over its final name (rename is atomic within one file system), so a
// crash or a full disk never leaves a half-written output file behind.
#include <filesystem>
#include <functional>
#include <string>

namespace rwmi::io {

// The temporary name used while `final_path` is being written: ".<name>.tmp-<pid>-<n>" in the
// same folder (hidden, so viewers listing the folder do not pick it up; unique per process and
// call, solver/common/temporary_name.hpp).
std::filesystem::path temporary_path_for(const std::filesystem::path& final_path);

// Calls write(temporary) and, if it returns without throwing, renames the temporary onto
// `final_path`. On failure the temporary is removed and rwmi::OutputError is thrown, naming the
// file and the cause (folder not writable: exit 2; disk full or I/O error: exit 1); the file
// under its final name, if any, is untouched.
void write_atomically(const std::filesystem::path& final_path,
                      const std::function<void(const std::filesystem::path&)>& write);

// Writes `text` to `final_path` through write_atomically.
void write_text_atomically(const std::filesystem::path& final_path, const std::string& text);

}  // namespace rwmi::io
