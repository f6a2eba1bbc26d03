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

std::optional<config::MessageId> StoreFaultMessage(StoreFault fault) {
  using config::MessageId;
  switch (fault) {
    case StoreFault::kNone:
      return std::nullopt;
    case StoreFault::kDiskFull:
      return MessageId::kStoreDiskFull;
    case StoreFault::kReadOnly:
      return MessageId::kStoreReadOnly;
    case StoreFault::kDiskError:
      return MessageId::kStoreDiskError;
    case StoreFault::kCannotOpen:
      return MessageId::kStoreCannotOpen;
    case StoreFault::kBusy:
      return MessageId::kStoreBusy;
    case StoreFault::kRefused:
      return MessageId::kStoreRefused;
  }
  return std::nullopt;
}

std::string_view StoreFaultText(StoreFault fault) {
  const std::optional<config::MessageId> message = StoreFaultMessage(fault);
  return message ? config::EnglishMessage(*message) : std::string_view();
}

}  // namespace vt::daemon
