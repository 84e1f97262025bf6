// SPDX-License-Identifier: MIT
// VTK's messages go to one process-wide vtkOutputWindow. We install a silent one once;
// it hands each message to the VtkCapture active on the calling thread (a thread_local
// stack, so concurrent readers on different threads never see each other's errors and
// no lock is needed). Messages outside any capture are dropped: volsig never prints
// VTK's raw text, every failure that matters is checked and reported as a volsig::Error.
#include "io/vtk/vtk_capture.hpp"

#include <vtkAlgorithm.h>
#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkLogger.h>
#include <vtkObjectFactory.h>
#include <vtkOutputWindow.h>
#include <vtkSmartPointer.h>

#include <cctype>
#include <mutex>

#include "volsig/error.hpp"

namespace volsig::io::detail {

namespace {

thread_local VtkCapture* t_current = nullptr;

class SilentOutputWindow : public vtkOutputWindow {
 public:
  static SilentOutputWindow* New();
  vtkTypeMacro(SilentOutputWindow, vtkOutputWindow)
  void DisplayText(const char* text) override { route(text, false); }
  void DisplayErrorText(const char* text) override { route(text, true); }
  void DisplayWarningText(const char* text) override { route(text, false); }
  void DisplayGenericWarningText(const char* text) override { route(text, false); }
  void DisplayDebugText(const char*) override {}

 private:
  static void route(const char* text, bool error) {
    if (t_current == nullptr || text == nullptr) return;
    if (error)
      t_current->add_error(text);
    else
      t_current->add_warning(text);
  }
};
vtkStandardNewMacro(SilentOutputWindow)

void install_window() {
  static std::once_flag once;
  std::call_once(once, [] {
    vtkSmartPointer<SilentOutputWindow> window = vtkSmartPointer<SilentOutputWindow>::New();
    vtkOutputWindow::SetInstance(window);  // the instance keeps its own reference
    // VTK 9 also logs every error through vtkLogger (loguru), straight to stderr.
    vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
  });
}

void on_event(vtkObject*, unsigned long event, void* client, void* call_data) {
  auto* capture = static_cast<VtkCapture*>(client);
  const char* text = static_cast<const char*>(call_data);
  const std::string message = text != nullptr ? text : "";
  if (event == vtkCommand::ErrorEvent)
    capture->add_error(message.empty() ? "unspecified VTK error" : message);
  else
    capture->add_warning(message);
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

}  // namespace

std::string clean_vtk_message(const std::string& text) {
  // "ERROR: In /path/vtkXMLReader.cxx, line 123\nvtkXMLImageDataReader (0x55..): msg\n\n"
  std::string rest = text;
  for (;;) {
    rest = trim(rest);
    const auto nl = rest.find('\n');
    const std::string line = trim(rest.substr(0, nl));
    const bool preamble = (line.rfind("ERROR: In ", 0) == 0 || line.rfind("Warning: In ", 0) == 0 ||
                           line.rfind("Generic Warning: In ", 0) == 0) &&
                          line.find(", line ") != std::string::npos;
    if (preamble && nl != std::string::npos) {
      rest = rest.substr(nl + 1);
      continue;
    }
    std::string out = line;
    // "ClassName (0x1234): message" → "ClassName: message" (addresses differ per run).
    const auto open = out.find(" (0x");
    if (open != std::string::npos) {
      const auto close = out.find("): ", open);
      if (close != std::string::npos) out = out.substr(0, open) + out.substr(close + 1);
    }
    return out;
  }
}

VtkCapture::VtkCapture(std::string file, std::string field)
    : file_(std::move(file)), field_(std::move(field)) {
  install_window();
  previous_ = t_current;
  t_current = this;
}

VtkCapture::~VtkCapture() {
  // watch() took a reference, so the objects are alive even when the caller declared
  // them after this capture (and so destroyed them first).
  for (auto& [object, tag] : observers_) {
    object->RemoveObserver(tag);
    object->UnRegister(nullptr);
  }
  t_current = previous_;
}

void VtkCapture::watch(vtkObject* object) {
  if (object == nullptr) return;
  vtkSmartPointer<vtkCallbackCommand> cb = vtkSmartPointer<vtkCallbackCommand>::New();
  cb->SetCallback(&on_event);
  cb->SetClientData(this);
  for (unsigned long event : {vtkCommand::ErrorEvent, vtkCommand::WarningEvent}) {
    object->Register(nullptr);
    observers_.emplace_back(object, object->AddObserver(event, cb));
  }
}

void VtkCapture::add_warning(const std::string& text) {
  std::string lower = text;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const char* word : {"error", "premature", "unable", "cannot", "can't", "failed", "corrupt"})
    if (lower.find(word) != std::string::npos) {
      errors_.push_back(text);
      return;
    }
  warnings_.push_back(text);
}

bool VtkCapture::failed() const { return !errors_.empty(); }

std::string VtkCapture::first_error() const {
  for (const std::string& e : errors_) {
    std::string line = clean_vtk_message(e);
    if (!line.empty()) return line;
  }
  return {};
}

void VtkCapture::fail(const std::string& fallback) const {
  std::string message = first_error();
  throw Error(file_, field_, message.empty() ? fallback : message);
}

void VtkCapture::check(vtkAlgorithm* algorithm, const std::string& fallback) const {
  if (failed() || (algorithm != nullptr && algorithm->GetErrorCode() != 0)) fail(fallback);
}

}  // namespace volsig::io::detail
