// A console_bridge OutputHandler that appends to a string, installed for the capture's
// lifetime under a process-wide mutex (console_bridge's handler is a global).
#include "legible/robot/urdf_messages.hpp"

#include <console_bridge/console.h>

#include <mutex>

namespace legible {
namespace {

std::mutex& captureMutex() {
  static std::mutex m;
  return m;
}

const char* levelName(console_bridge::LogLevel level) {
  switch (level) {
    case console_bridge::CONSOLE_BRIDGE_LOG_ERROR: return "error";
    case console_bridge::CONSOLE_BRIDGE_LOG_WARN: return "warning";
    case console_bridge::CONSOLE_BRIDGE_LOG_INFO: return "info";
    default: return "debug";
  }
}

class StringHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (!text_.empty()) text_ += '\n';
    text_ += std::string(levelName(level)) + ": " + text;
  }
  std::string text_;
};

}  // namespace

struct UrdfMessageCapture::Impl {
  std::unique_lock<std::mutex> lock{captureMutex()};
  StringHandler handler;
  console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
};

UrdfMessageCapture::UrdfMessageCapture() : impl_(std::make_unique<Impl>()) {
  console_bridge::useOutputHandler(&impl_->handler);
}

UrdfMessageCapture::~UrdfMessageCapture() { console_bridge::useOutputHandler(impl_->previous); }

std::string UrdfMessageCapture::text() const { return impl_->handler.text_; }

}  // namespace legible
