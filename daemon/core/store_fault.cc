#include "daemon/core/store_fault.h"

#include <sqlite3.h>

namespace vt::daemon {

StoreFault ClassifyStoreError(int sqlite_code) {
  switch (sqlite_code & 0xff) {  // the primary code of an extended one
    case SQLITE_FULL:
      return StoreFault::kDiskFull;
    case SQLITE_READONLY:
      return StoreFault::kReadOnly;
    case SQLITE_IOERR:
      return StoreFault::kDiskError;
    case SQLITE_CANTOPEN:
      return StoreFault::kCannotOpen;
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
      return StoreFault::kBusy;
    default:
      return StoreFault::kRefused;
  }
}

bool IsRetried(StoreFault fault) {
  return fault != StoreFault::kNone && fault != StoreFault::kRefused;
}

std::string_view StoreFaultText(StoreFault fault) {
  switch (fault) {
    case StoreFault::kNone:
      return "";
    case StoreFault::kDiskFull:
      return "disk full";
    case StoreFault::kReadOnly:
      return "storage is read-only";
    case StoreFault::kDiskError:
      return "disk error";
    case StoreFault::kCannotOpen:
      return "database cannot be opened";
    case StoreFault::kBusy:
      return "database busy";
    case StoreFault::kRefused:
      return "record refused";
  }
  return "";
}

}  // namespace vt::daemon
