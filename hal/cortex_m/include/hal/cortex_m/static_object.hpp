#pragma once
// A static-duration object that is constructed explicitly and never destroyed. A global with a
// non-trivial destructor (any class with a virtual one) would register it with __cxa_atexit, and
// newlib's atexit list may take its storage from malloc; an ECU image never exits anyway.
#include <new>
#include <utility>

namespace sftc::hal::cortex_m {

template <typename T>
class StaticObject {
 public:
  template <typename... Args>
  T& emplace(Args&&... args) {
    object_ = ::new (static_cast<void*>(storage_)) T(std::forward<Args>(args)...);
    return *object_;
  }
  T& operator*() { return *object_; }
  T* operator->() { return object_; }

 private:
  alignas(T) unsigned char storage_[sizeof(T)];
  T* object_ = nullptr;
};

}  // namespace sftc::hal::cortex_m
