// UrdfMessageCapture: while alive, collects what urdfdom reports through console_bridge (its
// logging library) instead of letting it print to stderr, so that a parse failure can put
// urdfdom's own explanation into the ModelError it raises. console_bridge has one global
// handler, so captures are serialised by a mutex; urdfdom calls made without a capture (or
// from another thread meanwhile) wait for it and then print as before.
#pragma once

#include <memory>
#include <string>

namespace legible {

class UrdfMessageCapture {
 public:
  UrdfMessageCapture();
  ~UrdfMessageCapture();
  UrdfMessageCapture(const UrdfMessageCapture&) = delete;
  UrdfMessageCapture& operator=(const UrdfMessageCapture&) = delete;

  /// The messages so far, one per line ("error: ..."), without source locations.
  std::string text() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace legible
