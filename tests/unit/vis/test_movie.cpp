// Movies: MP4 through ffmpeg and the Ogg Theora fallback (forced with RWMI_FFMPEG=none).
#include <gtest/gtest.h>
#include <vtkImageData.h>
#include <vtkNew.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "solver/common/error.hpp"
#include "vis/movie.hpp"
#include "vis/offscreen.hpp"
#include "vis/snapshot.hpp"

namespace fs = std::filesystem;
using namespace rwmi::vis;

namespace {

// Five odd-sized (101 x 75) frames, steps 0, 50, ..., 200 (frame_00000200 sorts after
// frame_00000050 only numerically-padded, which list_snapshots relies on).
fs::path make_frames(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / name;
  fs::remove_all(dir);
  for (int k = 0; k < 5; ++k) {
    vtkNew<vtkImageData> image;
    image->SetDimensions(101, 75, 1);
    image->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
    auto* px = static_cast<unsigned char*>(image->GetScalarPointer());
    for (int i = 0; i < 101 * 75; ++i) {
      px[3 * i] = (unsigned char)(50 * k);
      px[3 * i + 1] = (unsigned char)(i % 101);
      px[3 * i + 2] = 128;
    }
    write_png(image, (dir / "snapshots" / snapshot_file_name(50L * k)).string());
  }
  return dir;
}

std::string head(const fs::path& file, int offset, int n) {
  std::ifstream in(file, std::ios::binary);
  std::string s(std::size_t(offset + n), '\0');
  in.read(s.data(), offset + n);
  return s.substr(std::size_t(offset));
}

std::string run(const std::string& command) {
  std::string out;
  if (FILE* p = popen(command.c_str(), "r")) {
    char buf[256];
    while (std::fgets(buf, sizeof buf, p)) out += buf;
    pclose(p);
  }
  return out;
}

struct EnvGuard {
  std::string name;
  explicit EnvGuard(const char* n, const char* value) : name(n) { setenv(n, value, 1); }
  ~EnvGuard() { unsetenv(name.c_str()); }
};

}  // namespace

TEST(Movie, ListsSnapshotsInStepOrder) {
  const fs::path dir = make_frames("rwmi_vis_movie_list");
  const auto frames = list_snapshots((dir / "snapshots").string());
  ASSERT_EQ(frames.size(), 5u);
  EXPECT_EQ(fs::path(frames[1]).filename(), "frame_00000050.png");
  EXPECT_EQ(fs::path(frames[4]).filename(), "frame_00000200.png");
  fs::remove_all(dir);
}

TEST(Movie, Mp4ThroughFfmpegPadsToEven) {
  if (find_ffmpeg().empty()) GTEST_SKIP() << "ffmpeg not installed";
  const fs::path dir = make_frames("rwmi_vis_movie_mp4");
  const MovieResult m = encode_movie(dir.string(), 5.0, MovieFormat::kAuto);
  EXPECT_EQ(m.format, MovieFormat::kMp4);
  EXPECT_EQ(m.frames, 5);
  ASSERT_TRUE(fs::exists(m.path));
  EXPECT_EQ(head(m.path, 4, 4), "ftyp");  // ISO base media file
  EXPECT_FALSE(fs::exists(dir / ".movie_frames"));
  const std::string ffprobe = fs::path(find_ffmpeg()).parent_path() / "ffprobe";
  if (fs::exists(ffprobe)) {
    const std::string info =
        run(ffprobe +
            " -v error -select_streams v:0 -count_frames -show_entries "
            "stream=codec_name,width,height,pix_fmt,nb_read_frames -of csv=p=0 '" +
            m.path + "'");
    EXPECT_EQ(info, "h264,102,76,yuv420p,5\n");  // padded from 101 x 75
  }
  fs::remove_all(dir);
}

TEST(Movie, TheoraFallbackWithoutFfmpeg) {
  EnvGuard no_ffmpeg("RWMI_FFMPEG", "none");
  ASSERT_TRUE(find_ffmpeg().empty());
  const fs::path dir = make_frames("rwmi_vis_movie_ogv");
  const MovieResult m = encode_movie(dir.string(), 5.0);
  EXPECT_EQ(m.format, MovieFormat::kTheora);
  EXPECT_EQ(fs::path(m.path).filename(), "movie.ogv");
  ASSERT_TRUE(fs::exists(m.path));
  EXPECT_EQ(head(m.path, 0, 4), "OggS");
  EXPECT_NE(head(m.path, 0, 200).find("theora"), std::string::npos);  // Theora header packet
  // Explicit MP4 without ffmpeg is an error, not a silent fallback.
  EXPECT_THROW(encode_movie(dir.string(), 5.0, MovieFormat::kMp4), std::runtime_error);
  fs::remove_all(dir);
}

TEST(Movie, FormatChoiceByEnvironmentAndErrors) {
  EnvGuard theora("RWMI_MOVIE_FORMAT", "theora");
  const fs::path dir = make_frames("rwmi_vis_movie_env");
  EXPECT_EQ(encode_movie(dir.string()).format, MovieFormat::kTheora);
  EXPECT_THROW(parse_movie_format("avi", "--format"), rwmi::InputError);
  fs::remove_all(dir / "snapshots");
  EXPECT_THROW(encode_movie(dir.string()), std::runtime_error);  // no frames
  fs::remove_all(dir);
}
