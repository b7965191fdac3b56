#pragma once
// Off-screen OpenGL rendering with no X server: an OSMesa context wrapped in a VTK render
// window. See offscreen.cpp for why (and how) Debian's GLX-only VTK 9.1 can use it.
//
// Every executable that renders must export the glX* functions defined in offscreen.cpp:
// linking rwmi::vis adds the linker flags for that (see vis/CMakeLists.txt).
#include <vtkSmartPointer.h>

#include <memory>
#include <string>

class vtkImageData;
class vtkRenderWindow;
class vtkRenderer;

namespace rwmi::vis {

// One OSMesa core-profile context with its colour buffer, and the VTK render window that
// draws into it. Not copyable; one per renderer. Rendering is single-threaded.
class OffscreenWindow {
 public:
  OffscreenWindow(int width, int height);
  ~OffscreenWindow();
  OffscreenWindow(const OffscreenWindow&) = delete;
  OffscreenWindow& operator=(const OffscreenWindow&) = delete;

  vtkRenderWindow* window();
  int width() const;
  int height() const;
  void resize(int width, int height);

  // Makes this window's context current, renders every renderer and returns the frame as
  // an RGB unsigned-char image (origin bottom-left, as VTK images are).
  vtkSmartPointer<vtkImageData> render_rgb();

  // "vendor / renderer / version" of the OpenGL context (after the first render).
  std::string gl_description();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Writes an image as PNG through a temporary name and a rename, creating parent folders.
void write_png(vtkImageData* image, const std::string& path);

// Reads a PNG or JPEG (by extension) as an RGB unsigned-char image; throws
// std::runtime_error if the file cannot be read.
vtkSmartPointer<vtkImageData> read_image_rgb(const std::string& path);

}  // namespace rwmi::vis
