#pragma once
// Movies from snapshot frames: MP4 (H.264, yuv420p) through ffmpeg, or Ogg Theora through
// VTK's vtkOggTheoraWriter when ffmpeg is absent. Frame sizes are padded to even numbers.
#include <string>
#include <vector>

namespace rwmi::vis {

enum class MovieFormat { kAuto, kMp4, kTheora };

// "auto" | "mp4" | "theora"; throws rwmi::InputError naming `key` otherwise.
MovieFormat parse_movie_format(const std::string& name, const std::string& key);

struct MovieResult {
  std::string path;  // <output_dir>/movie.mp4 or movie.ogv
  MovieFormat format = MovieFormat::kMp4;
  int frames = 0;
};

// The ffmpeg executable: $RWMI_FFMPEG if set ("none" = pretend it is absent), else the first
// `ffmpeg` on PATH; "" when there is none.
std::string find_ffmpeg();

// The snapshot PNGs frame_<step>.png of `snapshot_dir`, ordered by step.
std::vector<std::string> list_snapshots(const std::string& snapshot_dir);

// Encodes <output_dir>/snapshots/frame_*.png. kAuto: MP4 when ffmpeg is found (and works),
// else Theora; $RWMI_MOVIE_FORMAT (auto|mp4|theora) overrides kAuto. Throws
// std::runtime_error when there are no frames or encoding fails.
MovieResult encode_movie(const std::string& output_dir, double fps = 10.0,
                         MovieFormat format = MovieFormat::kAuto);

}  // namespace rwmi::vis
