// A SQLite VFS for the store's fault tests (store_fault_test.cc): the
// default VFS with failures and slow syncs injected on demand.
#pragma once

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <atomic>
#include <condition_variable>
#include <mutex>

namespace vt::daemon {

// A VFS named kName over the default one: while a fault is set, every xWrite and xTruncate of a
// file opened through it returns `write_code`, every xSync `sync_code`, every xOpen `open_code`
// (0: that call works); while syncs are held, every xSync waits until they are let go (a disk
// that takes its time). Registered once, never the default, so only a store opened with
// vfs = kName meets the faults.
class FaultVfs {
 public:
  static constexpr const char* kName = "vt-fault";

  static void Register() {
    static const bool registered = [] {
      sqlite3_vfs* real = sqlite3_vfs_find(nullptr);
      static sqlite3_vfs vfs{};
      vfs.iVersion = 2;
      vfs.szOsFile = static_cast<int>(sizeof(File)) + real->szOsFile;
      vfs.mxPathname = real->mxPathname;
      vfs.zName = kName;
      vfs.pAppData = real;
      vfs.xOpen = Open;
      vfs.xDelete = [](sqlite3_vfs* v, const char* name, int sync) {
        return Real(v)->xDelete(Real(v), name, sync);
      };
      vfs.xAccess = [](sqlite3_vfs* v, const char* name, int flags, int* out) {
        return Real(v)->xAccess(Real(v), name, flags, out);
      };
      vfs.xFullPathname = [](sqlite3_vfs* v, const char* name, int n, char* out) {
        return Real(v)->xFullPathname(Real(v), name, n, out);
      };
      vfs.xDlOpen = [](sqlite3_vfs* v, const char* name) {
        return Real(v)->xDlOpen(Real(v), name);
      };
      vfs.xDlError = [](sqlite3_vfs* v, int n, char* out) { Real(v)->xDlError(Real(v), n, out); };
      vfs.xDlSym = [](sqlite3_vfs* v, void* handle, const char* symbol) {
        return Real(v)->xDlSym(Real(v), handle, symbol);
      };
      vfs.xDlClose = [](sqlite3_vfs* v, void* handle) { Real(v)->xDlClose(Real(v), handle); };
      vfs.xRandomness = [](sqlite3_vfs* v, int n, char* out) {
        return Real(v)->xRandomness(Real(v), n, out);
      };
      vfs.xSleep = [](sqlite3_vfs* v, int us) { return Real(v)->xSleep(Real(v), us); };
      vfs.xCurrentTime = [](sqlite3_vfs* v, double* out) {
        return Real(v)->xCurrentTime(Real(v), out);
      };
      vfs.xGetLastError = [](sqlite3_vfs* v, int n, char* out) {
        return Real(v)->xGetLastError(Real(v), n, out);
      };
      vfs.xCurrentTimeInt64 = [](sqlite3_vfs* v, sqlite3_int64* out) {
        return Real(v)->xCurrentTimeInt64(Real(v), out);
      };
      return sqlite3_vfs_register(&vfs, /*makeDflt=*/0) == SQLITE_OK;
    }();
    ASSERT_TRUE(registered);
  }

  // Sets the codes returned from now on (0, 0, 0: no fault).
  static void Set(int write_code, int sync_code = 0, int open_code = 0) {
    write_code_ = write_code;
    sync_code_ = sync_code;
    open_code_ = open_code;
  }
  static void Clear() {
    Set(0, 0, 0);
    LetSyncsGo();
  }
  // From now on every xSync waits, until LetSyncsGo().
  static void HoldSyncs() {
    const std::lock_guard<std::mutex> lock(gate_mutex_);
    holding_ = true;
  }
  static void LetSyncsGo() {
    {
      const std::lock_guard<std::mutex> lock(gate_mutex_);
      holding_ = false;
    }
    gate_.notify_all();
  }
  // Whether an xSync is waiting now.
  static bool SyncWaiting() { return syncs_waiting_ > 0; }
  // Calls failed on purpose since the process started.
  static int injected() { return injected_; }

 private:
  // The file: our methods, then the default VFS's file in the same allocation.
  struct File {
    sqlite3_file base;
    sqlite3_file* real;
  };

  static sqlite3_vfs* Real(sqlite3_vfs* vfs) { return static_cast<sqlite3_vfs*>(vfs->pAppData); }
  static sqlite3_file* Real(sqlite3_file* file) { return reinterpret_cast<File*>(file)->real; }
  static int Fail(int code) {
    ++injected_;
    return code;
  }

  static int Open(sqlite3_vfs* vfs, const char* name, sqlite3_file* file, int flags,
                  int* out_flags) {
    File* f = reinterpret_cast<File*>(file);
    f->base.pMethods = nullptr;
    f->real = reinterpret_cast<sqlite3_file*>(f + 1);
    if (open_code_ != 0) return Fail(open_code_);
    const int rc = Real(vfs)->xOpen(Real(vfs), name, f->real, flags, out_flags);
    // SQLite calls xClose when pMethods is set, even after a failed open: mirror the real file.
    if (f->real->pMethods != nullptr) f->base.pMethods = &kMethods;
    return rc;
  }

  static int Close(sqlite3_file* f) { return Real(f)->pMethods->xClose(Real(f)); }
  static int Read(sqlite3_file* f, void* buffer, int n, sqlite3_int64 offset) {
    return Real(f)->pMethods->xRead(Real(f), buffer, n, offset);
  }
  static int Write(sqlite3_file* f, const void* buffer, int n, sqlite3_int64 offset) {
    if (write_code_ != 0) return Fail(write_code_);
    return Real(f)->pMethods->xWrite(Real(f), buffer, n, offset);
  }
  static int Truncate(sqlite3_file* f, sqlite3_int64 size) {
    if (write_code_ != 0) return Fail(write_code_);
    return Real(f)->pMethods->xTruncate(Real(f), size);
  }
  static int Sync(sqlite3_file* f, int flags) {
    {
      std::unique_lock<std::mutex> lock(gate_mutex_);
      ++syncs_waiting_;
      gate_.wait(lock, [] { return !holding_; });
      --syncs_waiting_;
    }
    if (sync_code_ != 0) return Fail(sync_code_);
    return Real(f)->pMethods->xSync(Real(f), flags);
  }
  static int FileSize(sqlite3_file* f, sqlite3_int64* size) {
    return Real(f)->pMethods->xFileSize(Real(f), size);
  }
  static int Lock(sqlite3_file* f, int level) { return Real(f)->pMethods->xLock(Real(f), level); }
  static int Unlock(sqlite3_file* f, int level) {
    return Real(f)->pMethods->xUnlock(Real(f), level);
  }
  static int CheckReservedLock(sqlite3_file* f, int* out) {
    return Real(f)->pMethods->xCheckReservedLock(Real(f), out);
  }
  static int FileControl(sqlite3_file* f, int op, void* arg) {
    return Real(f)->pMethods->xFileControl(Real(f), op, arg);
  }
  static int SectorSize(sqlite3_file* f) { return Real(f)->pMethods->xSectorSize(Real(f)); }
  static int DeviceCharacteristics(sqlite3_file* f) {
    return Real(f)->pMethods->xDeviceCharacteristics(Real(f));
  }
  static int ShmMap(sqlite3_file* f, int region, int size, int extend, void volatile** out) {
    return Real(f)->pMethods->xShmMap(Real(f), region, size, extend, out);
  }
  static int ShmLock(sqlite3_file* f, int offset, int n, int flags) {
    return Real(f)->pMethods->xShmLock(Real(f), offset, n, flags);
  }
  static void ShmBarrier(sqlite3_file* f) { Real(f)->pMethods->xShmBarrier(Real(f)); }
  static int ShmUnmap(sqlite3_file* f, int delete_flag) {
    return Real(f)->pMethods->xShmUnmap(Real(f), delete_flag);
  }

  // Version 2: the WAL's shared memory, no memory-mapped I/O (so every write is an xWrite).
  static constexpr sqlite3_io_methods kMethods = {2,
                                                  Close,
                                                  Read,
                                                  Write,
                                                  Truncate,
                                                  Sync,
                                                  FileSize,
                                                  Lock,
                                                  Unlock,
                                                  CheckReservedLock,
                                                  FileControl,
                                                  SectorSize,
                                                  DeviceCharacteristics,
                                                  ShmMap,
                                                  ShmLock,
                                                  ShmBarrier,
                                                  ShmUnmap,
                                                  nullptr,
                                                  nullptr};

  static inline std::atomic<int> write_code_{0};
  static inline std::atomic<int> sync_code_{0};
  static inline std::atomic<int> open_code_{0};
  static inline std::atomic<int> injected_{0};
  static inline std::mutex gate_mutex_;
  static inline std::condition_variable gate_;
  static inline bool holding_ = false;
  static inline std::atomic<int> syncs_waiting_{0};
};

// Clears the faults when a test ends, however it ends.
struct FaultScope {
  FaultScope() { FaultVfs::Register(); }
  ~FaultScope() { FaultVfs::Clear(); }
};

}  // namespace vt::daemon
