// ErrnoText: the C library's words for an errno value, for error messages that name the device or
// file and then say why.
#pragma once

#include <cerrno>
#include <cstring>
#include <string>

namespace vt {

// `error` defaults to the calling thread's errno; read it before any other call can change it.
inline std::string ErrnoText(int error = errno) { return std::strerror(error); }

}  // namespace vt
