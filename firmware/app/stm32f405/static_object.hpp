// Storage for one statically allocated object that is constructed explicitly, at a known
// point of image_main(), instead of by a static initialiser.
//
// Why: the large objects live in .ccm_bss, a NOLOAD section start-up only zeroes. A
// normal global there is fine only as long as GCC initialises it at run time; should it
// ever fold the initialiser into data (it may, for a constant one), the data would
// silently not be loaded. This wrapper is trivially constructible (pure zeroed storage),
// and the object's constructor runs when construct() is called.
#pragma once

#include <new>
#include <utility>

namespace fc::app {

template <typename T>
class StaticObject {
 public:
  template <typename... Args>
  T& construct(Args&&... args) {
    return *::new (static_cast<void*>(storage_)) T(std::forward<Args>(args)...);
  }
  /// Constructs the object from what `make()` returns: C++17's guaranteed elision builds the
  /// returned prvalue in the storage itself. A named local that make() returns is elided only
  /// by NRVO (GCC does it; not guaranteed): the static stack bound would show a copy.
  template <typename Factory>
  T& construct_from(Factory&& make) {
    return *::new (static_cast<void*>(storage_)) T(make());
  }
  T& get() { return *std::launder(reinterpret_cast<T*>(storage_)); }
  const T& get() const { return *std::launder(reinterpret_cast<const T*>(storage_)); }

 private:
  alignas(T) unsigned char storage_[sizeof(T)];
};

}  // namespace fc::app
