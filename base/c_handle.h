// CHandle: a std::unique_ptr that releases a C library's handle with that library's own function,
// so no module hand-writes a deleter struct per handle type.
#pragma once

#include <cstdio>
#include <memory>

namespace vt {

// Calls `Release` on a non-null handle (std::unique_ptr never passes null to its deleter).
template <auto Release>
struct CHandleRelease {
  template <typename T>
  void operator()(T* handle) const {
    Release(handle);
  }
};

// CHandle<sqlite3, sqlite3_close> db(raw);  CHandle<FT_FaceRec_, FT_Done_Face> face(raw);
template <typename T, auto Release>
using CHandle = std::unique_ptr<T, CHandleRelease<Release>>;

// std::fclose's address may not be taken (it is a standard library function), so files close
// through this wrapper.
inline void CloseFile(std::FILE* file) { std::fclose(file); }
using UniqueFile = CHandle<std::FILE, CloseFile>;

}  // namespace vt
