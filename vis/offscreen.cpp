// OSMesa glue: lets Debian's VTK 9.1 (built for GLX only) render with no X server.
//
// Why this works (shared/notes/headless-rendering.md):
//  * VTK draws through vtkGenericOpenGLRenderWindow into whatever context is current; we make
//    an OSMesa core-profile context current on a client-side RGBA buffer.
//  * VTK initialises OpenGL through GLEW, and Debian's GLEW is the GLX build: glewInit()
//    resolves every entry point with glXGetProcAddressARB and then runs glxewInit(), which
//    needs a non-null glXGetCurrentDisplay() and calls glXQueryVersion/glXGetClientString.
//    With no X display those fail ("Missing GL version").
//  * This translation unit therefore defines those five glX functions itself. Linked into
//    the executable and exported (-Wl,--export-dynamic-symbol, set by vis/CMakeLists.txt),
//    they interpose on libGLX's: the dynamic linker resolves GLEW's references to them.
//    While an OSMesa context is current they answer from OSMesa; otherwise they forward to
//    the real libGLX functions (dlsym RTLD_NEXT), so ordinary GLX programs are unaffected.
//  * libOSMesa must precede libGL in the executable's library search order, so that the
//    OpenGL 1.x functions VTK calls directly (glGetString, glViewport, ...) resolve to
//    OSMesa's: vis/CMakeLists.txt links OSMesa before VTK.
// The OffscreenWindow class lives in this same file so that any program that renders pulls
// these definitions out of the static library.
#include "vis/offscreen.hpp"

#include <GL/osmesa.h>
#include <dlfcn.h>
#include <vtkCallbackCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkImageExtractComponents.h>
#include <vtkJPEGReader.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPNGWriter.h>
#include <vtkWindowToImageFilter.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "solver/common/error.hpp"
#include "solver/common/temporary_name.hpp"

namespace {

using ProcAddress = void (*)();
int kSentinelDisplay = 0;  // its address stands in for an X Display while OSMesa is current

bool osmesa_current() {
  return OSMesaGetCurrentContext() != nullptr;
}

template <class Fn>
Fn real_glx(const char* name) {
  return reinterpret_cast<Fn>(dlsym(RTLD_NEXT, name));
}

}  // namespace

// ---- glX interposition (C linkage, exported from the executable) -------------------------
extern "C" {

void* glXGetCurrentDisplay() {
  if (osmesa_current()) return &kSentinelDisplay;
  auto real = real_glx<void* (*)()>("glXGetCurrentDisplay");
  return real ? real() : nullptr;
}

int glXQueryVersion(void* display, int* major, int* minor) {
  if (display == &kSentinelDisplay || osmesa_current()) {
    if (major) *major = 1;
    if (minor) *minor = 4;
    return 1;
  }
  auto real = real_glx<int (*)(void*, int*, int*)>("glXQueryVersion");
  return real ? real(display, major, minor) : 0;
}

const char* glXGetClientString(void* display, int name) {
  if (display == &kSentinelDisplay || osmesa_current()) return "";
  auto real = real_glx<const char* (*)(void*, int)>("glXGetClientString");
  return real ? real(display, name) : nullptr;
}

ProcAddress glXGetProcAddressARB(const unsigned char* name) {
  const char* fn = reinterpret_cast<const char*>(name);
  if (osmesa_current()) {
    if (std::strcmp(fn, "glXGetCurrentDisplay") == 0)
      return reinterpret_cast<ProcAddress>(&glXGetCurrentDisplay);
    if (std::strncmp(fn, "glX", 3) == 0) return nullptr;  // no GLX extensions under OSMesa
    return reinterpret_cast<ProcAddress>(OSMesaGetProcAddress(fn));
  }
  auto real = real_glx<ProcAddress (*)(const unsigned char*)>("glXGetProcAddressARB");
  return real ? real(name) : nullptr;
}

ProcAddress glXGetProcAddress(const unsigned char* name) {
  return glXGetProcAddressARB(name);
}

}  // extern "C"

namespace rwmi::vis {

struct OffscreenWindow::Impl {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> buffer;
  int width = 0, height = 0;
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  vtkNew<vtkCallbackCommand> on_make_current;

  void make_current() {
    if (!OSMesaMakeCurrent(context, buffer.data(), GL_UNSIGNED_BYTE, width, height))
      throw std::runtime_error("OSMesaMakeCurrent failed");
  }
  static void make_current_callback(vtkObject*, unsigned long, void* self, void*) {
    static_cast<Impl*>(self)->make_current();
  }
};

OffscreenWindow::OffscreenWindow(int width, int height) : impl_(std::make_unique<Impl>()) {
  // Core profile >= 3.2 (VTK's OpenGL2 backend needs it) with a 24-bit depth buffer.
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            24,
                            OSMESA_STENCIL_BITS,
                            8,
                            OSMESA_PROFILE,
                            OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            3,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            2,
                            0};
  impl_->context = OSMesaCreateContextAttribs(attributes, nullptr);
  if (!impl_->context) throw std::runtime_error("OSMesaCreateContextAttribs failed");
  impl_->width = width;
  impl_->height = height;
  impl_->buffer.assign(std::size_t(width) * height * 4, 0);
  impl_->make_current();

  auto* w = impl_->window.Get();
  w->SetSize(width, height);
  w->SetMultiSamples(0);  // deterministic pixels; anti-aliasing is not needed for figures
  w->SetOwnContext(false);
  w->SetIsCurrent(true);
  w->SetReadyForRendering(true);
  w->SetFrameBlitModeToNoBlit();
  w->SetMapped(1);
  impl_->on_make_current->SetClientData(impl_.get());
  impl_->on_make_current->SetCallback(&Impl::make_current_callback);
  w->AddObserver(vtkCommand::WindowMakeCurrentEvent, impl_->on_make_current);
}

OffscreenWindow::~OffscreenWindow() {
  if (!impl_->context) return;
  impl_->make_current();
  impl_->window->Finalize();  // frees VTK's GL resources while the context is current
  OSMesaDestroyContext(impl_->context);
}

vtkRenderWindow* OffscreenWindow::window() {
  return impl_->window.Get();
}
int OffscreenWindow::width() const {
  return impl_->width;
}
int OffscreenWindow::height() const {
  return impl_->height;
}

void OffscreenWindow::resize(int width, int height) {
  if (width == impl_->width && height == impl_->height) return;
  impl_->width = width;
  impl_->height = height;
  impl_->buffer.assign(std::size_t(width) * height * 4, 0);
  impl_->make_current();
  impl_->window->SetSize(width, height);
}

vtkSmartPointer<vtkImageData> OffscreenWindow::render_rgb() {
  impl_->make_current();
  impl_->window->Render();
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(impl_->window);
  grab->ReadFrontBufferOff();
  grab->ShouldRerenderOff();
  grab->SetInputBufferTypeToRGB();
  grab->Update();
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->DeepCopy(grab->GetOutput());
  return image;
}

std::string OffscreenWindow::gl_description() {
  impl_->make_current();
  const auto text = [](GLenum name) -> std::string {
    const GLubyte* s = glGetString(name);
    return s ? reinterpret_cast<const char*>(s) : "?";
  };
  return std::string(text(GL_VENDOR)) + " / " + text(GL_RENDERER) + " / " + text(GL_VERSION);
}

void write_png(vtkImageData* image, const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  if (target.has_parent_path()) fs::create_directories(target.parent_path());
  const std::string temporary = rwmi::unique_temporary_path(target, ".png").string();
  vtkNew<vtkPNGWriter> writer;
  writer->SetInputData(image);
  writer->SetCompressionLevel(3);  // zlib level 3: ~2x faster than the default 5, ~5% larger
  writer->SetFileName(temporary.c_str());
  errno = 0;
  writer->Write();
  std::error_code error;
  if (writer->GetErrorCode() == 0 && fs::exists(temporary)) fs::rename(temporary, target, error);
  if (writer->GetErrorCode() != 0 || error) {
    const int error_number = errno;
    fs::remove(temporary, error);
    throw rwmi::OutputError(path, "the PNG writer failed",
                            rwmi::diagnose_write_failure(target.parent_path(), error_number));
  }
}

vtkSmartPointer<vtkImageData> read_image_rgb(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  if (!std::filesystem::is_regular_file(path)) throw std::runtime_error("no such image: " + path);
  vtkSmartPointer<vtkImageReader2> reader;
  if (ext == ".png")
    reader = vtkSmartPointer<vtkPNGReader>::New();
  else if (ext == ".jpg" || ext == ".jpeg")
    reader = vtkSmartPointer<vtkJPEGReader>::New();
  else
    throw std::runtime_error("unsupported image format (PNG or JPEG): " + path);
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkImageData* out = reader->GetOutput();
  if (!out || out->GetNumberOfPoints() == 0) throw std::runtime_error("cannot read " + path);
  auto image = vtkSmartPointer<vtkImageData>::New();
  const int components = out->GetNumberOfScalarComponents();
  if (components == 3) {
    image->DeepCopy(out);
    return image;
  }
  vtkNew<vtkImageExtractComponents> rgb;  // RGBA -> RGB, grey -> grey repeated
  rgb->SetInputData(out);
  if (components >= 3)
    rgb->SetComponents(0, 1, 2);
  else
    rgb->SetComponents(0, 0, 0);
  rgb->Update();
  image->DeepCopy(rgb->GetOutput());
  return image;
}

}  // namespace rwmi::vis
