// SPDX-License-Identifier: MIT
#pragma once
// Internal: VTK reports problems by printing to its global output window, which would
// put raw multi-line text on the user's terminal and tell the caller nothing. VtkCapture
// redirects that text, for the calling thread and for as long as it lives, into a buffer,
// and turns it into a volsig::Error naming the file. No VTK headers here (compile time).
#include <string>
#include <vector>

class vtkAlgorithm;
class vtkObject;

namespace volsig::io::detail {

class VtkCapture {
 public:
  VtkCapture(std::string file, std::string field);
  ~VtkCapture();
  VtkCapture(const VtkCapture&) = delete;
  VtkCapture& operator=(const VtkCapture&) = delete;

  // Also listens to ErrorEvent/WarningEvent of `object` (a reader or writer), so that
  // errors it reports through observers are seen too.
  void watch(vtkObject* object);

  // True when VTK reported an error (output window or observer) since construction.
  // Warnings that say an error happened count too: VTK's legacy reader reports a short
  // read ("Error reading binary data!") only as a warning and keeps the half-filled array.
  bool failed() const;
  // VTK's first error, reduced to one trimmed line without the "ERROR: In file, line"
  // preamble and the object address; empty when there was none.
  std::string first_error() const;
  const std::vector<std::string>& warnings() const { return warnings_; }

  // Throws Error(file, field, first error or `fallback`) when an error was reported or
  // the algorithm's GetErrorCode() is set.
  void check(vtkAlgorithm* algorithm, const std::string& fallback) const;
  [[noreturn]] void fail(const std::string& fallback) const;

  // Called by the output window and the observers (any thread: each capture only sees
  // the messages of the thread it was created on).
  void add_error(const std::string& text) { errors_.push_back(text); }
  void add_warning(const std::string& text);

 private:
  std::string file_, field_;
  std::vector<std::string> errors_, warnings_;
  VtkCapture* previous_ = nullptr;  // captures nest (a .pvd reading its .vti files)
  std::vector<std::pair<vtkObject*, unsigned long>> observers_;
};

// One line of VTK message text: the preamble and object address removed, trimmed.
std::string clean_vtk_message(const std::string& text);

}  // namespace volsig::io::detail
