// output.render parsing: defaults, every key, and errors that name key, value and range.
#include <gtest/gtest.h>

#include <string>

#include "solver/common/error.hpp"
#include "solver/scene/render_settings.hpp"

using nlohmann::json;
using rwmi::InputError;
using namespace rwmi;

namespace {

// The InputError thrown for `j`, or a failure.
InputError error_of(const json& j) {
  try {
    parse_render_settings(j);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for " << j.dump();
  return InputError("", "", "");
}

}  // namespace

TEST(RenderSettings, EmptyObjectGivesDefaults) {
  const RenderSettings s = parse_render_settings(json::object());
  EXPECT_TRUE(s.enabled);
  EXPECT_EQ(s.every, 100);
  EXPECT_EQ(s.width, 800);
  EXPECT_EQ(s.height, 600);
  EXPECT_TRUE(s.isosurface.relative);
  EXPECT_EQ(s.isosurface.levels.size(), 3u);
  EXPECT_EQ(s.camera.preset, CameraPreset::kIso);
  EXPECT_EQ(s.slice.field, SliceField::kNone);
}

TEST(RenderSettings, ParsesEveryKey) {
  const json j = json::parse(R"({
    "enabled": true, "every": 25, "size": [640, 480],
    "isosurface": {"levels": [0.5, 2.0], "relative": false, "colormap": "rainbow", "opacity": 0.8},
    "particles": false, "particle_style": "wireframe", "particle_color": [1, 1, 1],
    "solute_points": 500, "point_size": 4, "point_color": [0, 0, 1], "outline": false,
    "slice": {"field": "velocity_magnitude", "axis": "x", "position": 0.25, "colormap": "grey"},
    "scalar_bar": false, "time_label": false,
    "camera": {"position": [1, 2, 3], "focal_point": [0, 0, 0], "view_up": [0, 1, 0], "zoom": 2},
    "background": [1, 1, 1], "movie": false, "fps": 24})");
  const RenderSettings s = parse_render_settings(j);
  EXPECT_EQ(s.every, 25);
  EXPECT_EQ(s.width, 640);
  EXPECT_FALSE(s.isosurface.relative);
  EXPECT_EQ(s.isosurface.levels[1], 2.0);
  EXPECT_EQ(s.isosurface.colormap, Colormap::kRainbow);
  EXPECT_EQ(s.particle_style, ParticleStyle::kWireframe);
  EXPECT_EQ(s.solute_points, 500);
  EXPECT_EQ(s.slice.field, SliceField::kVelocityMagnitude);
  EXPECT_EQ(s.slice.axis, 0);
  EXPECT_EQ(s.camera.preset, CameraPreset::kExplicit);
  EXPECT_EQ(s.camera.position[2], 3.0);
  EXPECT_EQ(s.camera.zoom, 2.0);
  EXPECT_EQ(s.fps, 24.0);
  // Round trip through to_json.
  EXPECT_EQ(to_json(parse_render_settings(to_json(s))), to_json(s));
}

TEST(RenderSettings, CameraPresetAsString) {
  EXPECT_EQ(parse_render_settings({{"camera", "top"}}).camera.preset, CameraPreset::kTop);
  EXPECT_EQ(parse_render_settings({{"camera", {{"preset", "side"}, {"zoom", 1.5}}}}).camera.preset,
            CameraPreset::kSide);
  const InputError e = error_of({{"camera", "bottom"}});
  EXPECT_EQ(e.key(), "output.render.camera");
  EXPECT_NE(e.valid().find("front"), std::string::npos);
}

TEST(RenderSettings, ErrorsNameKeyValueAndRange) {
  InputError e = error_of({{"every", 0}});
  EXPECT_EQ(e.key(), "output.render.every");
  EXPECT_EQ(e.value(), "0");
  EXPECT_NE(e.valid().find("[1,"), std::string::npos);

  e = error_of({{"evrey", 10}});
  EXPECT_EQ(e.key(), "output.render.evrey");
  EXPECT_NE(e.valid().find("every"), std::string::npos);

  e = error_of({{"size", {800}}});
  EXPECT_EQ(e.key(), "output.render.size");

  e = error_of({{"size", {8, 600}}});
  EXPECT_EQ(e.key(), "output.render.size");

  e = error_of({{"isosurface", {{"levels", {0.2, 1.5}}}}});  // relative levels must be <= 1
  EXPECT_EQ(e.key(), "output.render.isosurface.levels");

  e = error_of({{"isosurface", {{"opacity", 0.0}}}});
  EXPECT_EQ(e.key(), "output.render.isosurface.opacity");
  EXPECT_NE(e.valid().find("(0, 1]"), std::string::npos);

  e = error_of({{"isosurface", {{"colormap", "jet"}}}});
  EXPECT_EQ(e.key(), "output.render.isosurface.colormap");
  EXPECT_EQ(e.value(), "jet");

  e = error_of({{"slice", {{"axis", "w"}}}});
  EXPECT_EQ(e.key(), "output.render.slice.axis");

  e = error_of({{"slice", {{"position", 1.5}}}});
  EXPECT_EQ(e.key(), "output.render.slice.position");

  e = error_of({{"camera", {{"position", {1, 1, 1}}}}});  // focal point missing
  EXPECT_EQ(e.key(), "output.render.camera");

  e = error_of({{"background", {1, 2, 0}}});
  EXPECT_EQ(e.key(), "output.render.background");

  e = error_of({{"outline", "yes"}});
  EXPECT_EQ(e.key(), "output.render.outline");
  EXPECT_EQ(e.valid(), "true or false");
}

TEST(RenderSettings, PathPrefixIsUsed) {
  try {
    parse_render_settings({{"fps", -1}}, "cases[2].output.render");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "cases[2].output.render.fps");
  }
}
