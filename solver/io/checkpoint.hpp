#pragma once
// Checkpoint files and folders (docs/outputs.md, "Checkpoints").
//
// A checkpoint is a folder <output>/checkpoints/step_<NNNNNNNN>/ holding
//   state.bin   the state, as named sections of bytes (solver/common/state_buffer.hpp)
//   scene.json  the scene as run (what a restart compares the new scene with)
// state.bin: "RWMICKPT" magic, u32 format version, u32 byte-order mark 0x01020304, u32
// section count, u32 0; per section u32 name length, name, u64 payload length, u64 FNV-1a 64
// of the payload, payload; then the trailer: u64 FNV-1a 64 of every byte before it and the
// end magic "RWMIEND!". A folder is written under a temporary name, its files and the folder
// fsynced, then renamed to its final name (and the parent fsynced): a folder under a final
// name is complete. Older checkpoints are removed only after that, keeping the newest `keep`.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "solver/common/state_buffer.hpp"

namespace rwmi::io {

constexpr std::uint32_t kCheckpointVersion = 1;

struct CheckpointSection {
  std::string name;
  std::vector<std::uint8_t> bytes;
  // Arrays written without a copy (StateWriter::put_bytes_by_reference), inserted into
  // `bytes` at their offsets; empty for a section read back.
  std::vector<StateWriter::Reference> references;
};

// The section of a state buffer (its bytes and references taken).
CheckpointSection checkpoint_section(std::string name, StateWriter&& state);

struct Checkpoint {
  std::filesystem::path folder;
  long long step = 0;
  std::string scene_json;
  std::vector<CheckpointSection> sections;
  // The section of that name; InputError naming the file when it is missing.
  const CheckpointSection& section(const std::string& name) const;
  std::filesystem::path state_file() const { return folder / "state.bin"; }
};

// FNV-1a, 64 bit, continuing from `hash`.
std::uint64_t fnv1a64(const void* data, std::size_t bytes,
                      std::uint64_t hash = 0xcbf29ce484222325ULL);

// The bytes of state.bin for these sections.
std::vector<std::uint8_t> encode_checkpoint(const std::vector<CheckpointSection>& sections);
// The sections of a state.bin; throws InputError (exit 2) naming `file` when the bytes are not
// a complete checkpoint of this version (magic, version, byte order, lengths, checksums).
std::vector<CheckpointSection> decode_checkpoint(const std::vector<std::uint8_t>& bytes,
                                                 const std::filesystem::path& file);

class CheckpointStore {
 public:
  // Checkpoints go to <output_dir>/checkpoints (created on the first write).
  CheckpointStore(const std::filesystem::path& output_dir, int keep);
  // Writes the checkpoint of `step` completely, then removes the older ones beyond `keep`.
  // Throws OutputError (exit 2 when the folder cannot be written, 1 when the disk is full).
  // `before_removing` runs once the new checkpoint is complete and before the older ones go:
  // a distributed run waits there for every rank's (so that a step complete on all of them
  // always remains).
  void write(long long step, const std::string& scene_json,
             const std::vector<CheckpointSection>& sections,
             const std::function<void()>& before_removing = {});
  const std::filesystem::path& folder() const { return folder_; }
  static std::string folder_name(long long step);  // "step_00000100"

 private:
  void remove_older();
  std::filesystem::path folder_;
  int keep_;
};

// Removes every checkpoint under <output_dir>/checkpoints (each renamed away first): a new run
// in a folder overwrites its series, so an earlier run's checkpoints would not match them.
void remove_checkpoints(const std::filesystem::path& output_dir);

// The newest complete checkpoint under `dir` (an output folder, or its checkpoints folder),
// read and checked. InputError (exit 2) when there is none, or when the newest one is
// truncated, corrupt or foreign (naming the file).
Checkpoint read_newest_checkpoint(const std::filesystem::path& dir);
// The steps of the complete checkpoints under `dir` (as above), ascending; empty when none.
std::vector<long long> complete_checkpoint_steps(const std::filesystem::path& dir);
// The complete checkpoint of `step` under `dir`, read and checked (InputError as above).
Checkpoint read_checkpoint_of_step(const std::filesystem::path& dir, long long step);

}  // namespace rwmi::io
