#pragma once
/// @file
/// GDAL's error reports collected for Ridgeline's own error messages.

#include <string>
#include <vector>

namespace ridgeline::world {

/// While alive, GDAL's error reports on this thread are taken here instead of
/// being printed as GDAL's own "ERROR 1: ..." / "Warning 1: ..." lines:
/// failures (CE_Failure, CE_Fatal) are kept for the thrown error, warnings
/// are dropped. GDAL's handler stack is per thread, so captures on different
/// threads do not see each other's reports.
class GdalErrorCapture {
 public:
  GdalErrorCapture();
  ~GdalErrorCapture();
  GdalErrorCapture(const GdalErrorCapture&) = delete;
  GdalErrorCapture& operator=(const GdalErrorCapture&) = delete;

  /// The collected failure messages, each once, joined by "; " (empty: none).
  std::string Failures() const;
  /// ": GDAL says: <Failures()>", or "" when GDAL reported no failure.
  std::string Suffix() const;

 private:
  static void Handle(int error_class, int error_number, const char* message);
  std::vector<std::string> failures_;
};

}  // namespace ridgeline::world
