#pragma once
// Checkpoint files (SPEC.md §6 restart; issue 12 item 4): `lbdem run --checkpoint-interval T`
// writes DIR/checkpoint.bin every T simulated seconds (and at the end, and on SIGINT/SIGTERM),
// `lbdem run --restart DIR` continues from it bit for bit.
//
// Layout (native byte order, core/archive.hpp):
//   "LBDEMCKP"  u32 format version  u64 body size  body  u64 FNV-1a 64 of the body
//   body = header (scene hash, precision, collision operator, build version, step, time)
//          then the payload: Simulation::save, then the run's own bookkeeping (sim/run.cpp).
// The scene hash is FNV-1a 64 of the resolved scene (resolved_scene_json) without its `stop`
// block: a run may be continued to a later stop, but any other change (physics, output
// intervals, the lattice) gives another hash, and the restart is refused with exit 2.
// Written atomically: a temporary file in the same folder, fsync, rename, fsync of the folder;
// the previous checkpoint stays whole until the rename.
#include <cstdint>
#include <string>

#include "lbdem/scene/scene.hpp"

namespace lbdem::io {

inline constexpr std::uint32_t kCheckpointFormat = 4;  // 2: the fluid's zones (Ladd's shell); 3: its wall links apart; 4: the rows' max Mach between them
inline constexpr const char* kCheckpointFile = "checkpoint.bin";

struct CheckpointHeader {
  std::uint32_t format = kCheckpointFormat;
  std::uint64_t scene_hash = 0;
  std::string precision;  // the fluid's storage precision ("double", "float"; "" without fluid)
  std::string collision;  // the collision operator ("bgk", "trt"; "" without fluid)
  std::string build;      // LBDEM_VERSION of the writer (information only)
  std::int64_t step = 0;
  double time = 0.0;
};

/// The header a checkpoint of `scene` at (step, time) carries.
CheckpointHeader checkpoint_header(const Scene& scene, std::int64_t step, double time);
/// FNV-1a 64 of the resolved scene without `stop`.
std::uint64_t scene_hash(const Scene& scene);

/// Writes header and payload to `path` atomically (IoError on failure).
void write_checkpoint(const std::string& path, const CheckpointHeader& header, const std::string& payload);

struct Checkpoint {
  CheckpointHeader header;
  std::string payload;
};
/// Reads and verifies a checkpoint: magic, format version, size, checksum. Throws
/// CheckpointError (exit 2) naming what is wrong; never reads past the file.
Checkpoint read_checkpoint(const std::string& path);
/// Refuses (CheckpointError) a checkpoint of another scene, precision or operator.
void check_compatible(const CheckpointHeader& header, const Scene& scene);

}  // namespace lbdem::io
