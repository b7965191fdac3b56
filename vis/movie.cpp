#include "vis/movie.hpp"

#include <vtkImageConstantPad.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkOggTheoraWriter.h>

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <stdexcept>

#include "solver/common/error.hpp"
#include "solver/common/log.hpp"
#include "solver/common/temporary_name.hpp"
#include "vis/offscreen.hpp"

namespace rwmi::vis {
namespace fs = std::filesystem;
namespace {

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

int even(int n) {
  return n + (n & 1);
}

// ffmpeg reads a numbered sequence: link the frames as 00000000.png, 00000001.png, ...
MovieResult encode_mp4(const std::string& ffmpeg, const std::vector<std::string>& frames,
                       const fs::path& dir, double fps) {
  const fs::path staging = dir / ".movie_frames";
  fs::remove_all(staging);
  fs::create_directories(staging);
  char name[32];
  for (std::size_t i = 0; i < frames.size(); ++i) {
    std::snprintf(name, sizeof name, "%08zu.png", i);
    fs::create_symlink(fs::absolute(frames[i]), staging / name);
  }
  const fs::path target = dir / "movie.mp4";
  const fs::path temporary = rwmi::unique_temporary_path(target, ".mp4");
  const fs::path log = dir / "movie.log";
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.6g", fps);
  const std::string command =
      shell_quote(ffmpeg) + " -hide_banner -loglevel error -y -framerate " + rate + " -i " +
      shell_quote((staging / "%08d.png").string()) +
      " -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' -c:v libx264 -pix_fmt yuv420p -f mp4 " +
      shell_quote(temporary.string()) + " >" + shell_quote(log.string()) + " 2>&1";
  const int status = std::system(command.c_str());
  fs::remove_all(staging);
  if (status != 0 || !fs::exists(temporary) || fs::file_size(temporary) == 0) {
    fs::remove(temporary);
    throw std::runtime_error("ffmpeg failed (exit status " + std::to_string(status) + "); see " +
                             log.string());
  }
  fs::rename(temporary, target);
  fs::remove(log);
  return {target.string(), MovieFormat::kMp4, int(frames.size())};
}

MovieResult encode_theora(const std::vector<std::string>& frames, const fs::path& dir, double fps) {
  const fs::path target = dir / "movie.ogv";
  const fs::path temporary = rwmi::unique_temporary_path(target, ".ogv");
  auto first = read_image_rgb(frames.front());
  int dims[3];
  first->GetDimensions(dims);
  const int w = even(dims[0]), h = even(dims[1]);
  vtkNew<vtkImageConstantPad> pad;  // every frame padded (or cropped) to the first's even size
  pad->SetConstant(0);
  pad->SetOutputWholeExtent(0, w - 1, 0, h - 1, 0, 0);
  pad->SetInputData(first);
  vtkNew<vtkOggTheoraWriter> writer;
  writer->SetInputConnection(pad->GetOutputPort());
  writer->SetFileName(temporary.string().c_str());
  writer->SetRate(std::max(1, int(std::lround(fps))));
  writer->SetQuality(2);
  writer->Start();
  for (const std::string& frame : frames) {
    pad->SetInputData(read_image_rgb(frame));
    writer->Write();
    if (writer->GetError()) throw std::runtime_error("vtkOggTheoraWriter failed on " + frame);
  }
  writer->End();
  if (!fs::exists(temporary) || fs::file_size(temporary) == 0)
    throw std::runtime_error("vtkOggTheoraWriter wrote nothing");
  fs::rename(temporary, target);
  return {target.string(), MovieFormat::kTheora, int(frames.size())};
}

}  // namespace

MovieFormat parse_movie_format(const std::string& name, const std::string& key) {
  if (name == "auto") return MovieFormat::kAuto;
  if (name == "mp4") return MovieFormat::kMp4;
  if (name == "theora" || name == "ogv") return MovieFormat::kTheora;
  throw InputError(key, name, "one of: auto mp4 theora");
}

std::string find_ffmpeg() {
  if (const char* forced = std::getenv("RWMI_FFMPEG")) {
    const std::string path = forced;
    if (path == "none" || path.empty()) return "";
    return access(path.c_str(), X_OK) == 0 ? path : "";
  }
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const fs::path candidate = fs::path(dirs.substr(start, end - start)) / "ffmpeg";
    if (end > start && access(candidate.c_str(), X_OK) == 0) return candidate.string();
    start = end + 1;
  }
  return "";
}

std::vector<std::string> list_snapshots(const std::string& snapshot_dir) {
  std::vector<std::pair<long, std::string>> found;
  const std::regex pattern("frame_([0-9]+)\\.png");
  if (fs::is_directory(snapshot_dir))
    for (const auto& entry : fs::directory_iterator(snapshot_dir)) {
      std::smatch match;
      const std::string name = entry.path().filename().string();
      if (entry.is_regular_file() && std::regex_match(name, match, pattern))
        found.emplace_back(std::stol(match[1]), entry.path().string());
    }
  std::sort(found.begin(), found.end());
  std::vector<std::string> paths;
  for (auto& f : found) paths.push_back(std::move(f.second));
  return paths;
}

MovieResult encode_movie(const std::string& output_dir, double fps, MovieFormat format) {
  if (!(fps > 0.0)) throw std::invalid_argument("encode_movie: fps must be positive");
  if (format == MovieFormat::kAuto)
    if (const char* forced = std::getenv("RWMI_MOVIE_FORMAT"))
      format = parse_movie_format(forced, "RWMI_MOVIE_FORMAT");
  const fs::path dir(output_dir);
  const auto frames = list_snapshots((dir / "snapshots").string());
  if (frames.empty())
    throw std::runtime_error("no snapshots " + (dir / "snapshots" / "frame_*.png").string());
  const std::string ffmpeg = format == MovieFormat::kTheora ? "" : find_ffmpeg();
  if (format == MovieFormat::kMp4 && ffmpeg.empty())
    throw std::runtime_error("MP4 requested but ffmpeg was not found (install ffmpeg)");
  if (!ffmpeg.empty()) {
    try {
      return encode_mp4(ffmpeg, frames, dir, fps);
    } catch (const std::runtime_error& e) {
      if (format == MovieFormat::kMp4) throw;
      log_warning(std::string("movie: ") + e.what() + "; falling back to Ogg Theora");
    }
  }
  return encode_theora(frames, dir, fps);
}

}  // namespace rwmi::vis
