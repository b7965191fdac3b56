// rwmi movie OUTDIR [--fps F] [--format auto|mp4|theora]: encodes OUTDIR/snapshots/frame_*.png
// into OUTDIR/movie.mp4 (ffmpeg, H.264) or, without ffmpeg, OUTDIR/movie.ogv (Ogg Theora).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "pipelines/rwmi/commands.hpp"
#include "vis/movie.hpp"

namespace rwmi {
namespace {

struct MovieArguments {
  std::string out_dir;
  double fps = 10.0;
  std::string format = "auto";
};

int movie(const MovieArguments& args) {
  const vis::MovieFormat format = vis::parse_movie_format(args.format, "--format");
  if (!(args.fps > 0.0 && args.fps <= 240.0))
    throw InputError("--fps", format_number(args.fps), "a number in (0, 240]");
  if (vis::list_snapshots((std::filesystem::path(args.out_dir) / "snapshots").string()).empty())
    throw InputError("OUTDIR", args.out_dir, "a run folder holding snapshots/frame_*.png");
  const vis::MovieResult result = vis::encode_movie(args.out_dir, args.fps, format);
  std::printf("movie: %s (%d frames, %s)\n", result.path.c_str(), result.frames,
              result.format == vis::MovieFormat::kMp4 ? "H.264 MP4" : "Ogg Theora");
  return kExitOk;
}

}  // namespace

void register_movie_command(CLI::App& app, CommandStatus& status) {
  auto args = std::make_shared<MovieArguments>();
  CLI::App* sub = app.add_subcommand(
      "movie", "encode a run's snapshots into movie.mp4 (ffmpeg) or movie.ogv (fallback)");
  sub->add_option("OUTDIR", args->out_dir, "run output folder (with snapshots/)")->required();
  sub->add_option("--fps", args->fps, "frames per second (default 10)");
  sub->add_option("--format", args->format, "auto (default), mp4 or theora");
  sub->callback([args, &status]() { run_reporting_errors(status, [&] { return movie(*args); }); });
}

}  // namespace rwmi
