#include "world/gdal_error_capture.h"

#include <cpl_error.h>

#include <algorithm>

namespace ridgeline::world {

GdalErrorCapture::GdalErrorCapture() {
  CPLPushErrorHandlerEx(
      [](CPLErr error_class, CPLErrorNum error_number, const char* message) {
        Handle(static_cast<int>(error_class), static_cast<int>(error_number), message);
      },
      this);
}

GdalErrorCapture::~GdalErrorCapture() { CPLPopErrorHandler(); }

void GdalErrorCapture::Handle(int error_class, int /*error_number*/, const char* message) {
  auto* capture = static_cast<GdalErrorCapture*>(CPLGetErrorHandlerUserData());
  if (capture == nullptr || message == nullptr) return;
  if (error_class < CE_Failure) return;
  std::vector<std::string>& list = capture->failures_;
  if (list.size() < 16 && std::find(list.begin(), list.end(), message) == list.end()) list.emplace_back(message);
}

std::string GdalErrorCapture::Failures() const {
  std::string joined;
  for (const std::string& message : failures_) joined += (joined.empty() ? "" : "; ") + message;
  return joined;
}

std::string GdalErrorCapture::Suffix() const {
  const std::string failures = Failures();
  return failures.empty() ? std::string() : ": GDAL says: " + failures;
}

}  // namespace ridgeline::world
