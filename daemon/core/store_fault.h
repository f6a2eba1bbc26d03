// Why the session store did not take a write, in the words the kiosk and the journal use, from
// SQLite's result code (RELIABILITY.md, "Faults"). The disk, its permissions and another
// program's lock pass, so a write that met one is kept and retried; anything else is the record
// itself being refused (a constraint), which no retry changes.
#pragma once

#include <optional>
#include <string_view>

#include "config/message_id.h"

namespace vt::daemon {

enum class StoreFault {
  kNone,        // the write was taken
  kDiskFull,    // SQLITE_FULL: no room on the disk (ENOSPC) or the database's page limit
  kReadOnly,    // SQLITE_READONLY: the database or its folder cannot be written
  kDiskError,   // SQLITE_IOERR: a read, write or sync of the files failed (EIO, EROFS, ...)
  kCannotOpen,  // SQLITE_CANTOPEN: a file of the database (its -wal, -shm) cannot be opened
  kBusy,        // SQLITE_BUSY or SQLITE_LOCKED: another connection held the lock past the timeout
  kRefused,     // any other failure: the store refuses this record, retrying cannot help
};

// The fault of a write that failed with SQLite's (extended or primary) result code
// `sqlite_code`: kRefused for a code not listed above (SQLITE_CONSTRAINT), and for 0 (SQLITE_OK:
// the failure was not SQLite's, e.g. a missing parent row). Never kNone.
StoreFault ClassifyStoreError(int sqlite_code);

// Whether a write that met `fault` is kept and tried again (every fault but kNone and kRefused).
bool IsRetried(StoreFault fault);

// The catalogue's message naming `fault` (kStoreDiskFull, ...), which the kiosk's notice says in
// its language; none for kNone.
std::optional<config::MessageId> StoreFaultMessage(StoreFault fault);

// That message in built-in English, for the journal and STATUS=: a short lower-case phrase, "disk
// full", "storage is read-only", "disk error", "database cannot be opened", "database busy",
// "record refused"; empty for kNone.
std::string_view StoreFaultText(StoreFault fault);

}  // namespace vt::daemon
