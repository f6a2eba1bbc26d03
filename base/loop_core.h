// The fixed-rate loop's own core (issue #21). On a machine with two or more cores the loop's
// thread keeps one to itself and the threads the daemon starts besides it (the display's, the
// store writer's, the speech's) run on the others. Why: on the 2-core development VM (Linux
// 6.18, EEVDF) every render-stage spike of the loop (1-10 ms in 1-8 % of ticks) was an
// involuntary context switch, and the task that took the core was the display thread, whether
// it ran at nice 10, SCHED_BATCH or SCHED_IDLE; a priority does not stop a 9 ms frame from being
// drawn on the loop's core, a core of its own does (BENCHMARKS.md, the sixteenth session).
// Real-time scheduling would need a privilege the kiosk user does not have.
//
// Threads inherit their creator's cores: those that third-party libraries start from the loop's
// thread (OpenNI's and libusb's, which deliver the frames the loop waits for) stay on the loop's
// core, and those that Mesa starts from the display thread stay off it.
#pragma once

#include <sched.h>

#include <mutex>
#include <string>

namespace vt {

namespace loop_core_detail {
// The cores the loop left, once one is reserved; read by the threads as they start.
inline std::mutex mutex;
inline bool reserved = false;
inline cpu_set_t others;

inline std::string CoreList(const cpu_set_t& set) {
  std::string list;
  for (int core = 0; core < CPU_SETSIZE; ++core) {
    if (!CPU_ISSET(core, &set)) continue;
    if (!list.empty()) list += ",";
    list += std::to_string(core);
  }
  return list;
}
}  // namespace loop_core_detail

// Owned by the loop for as long as it runs (one at a time in a process).
class LoopCore {
 public:
  // Pins the calling thread to the last core it may use and records the others, when it may use
  // two or more; otherwise changes nothing (reserved() is false).
  LoopCore() {
    namespace d = loop_core_detail;
    if (sched_getaffinity(0, sizeof allowed_, &allowed_) != 0 || CPU_COUNT(&allowed_) < 2) return;
    for (int core = CPU_SETSIZE - 1; core >= 0; --core) {
      if (CPU_ISSET(core, &allowed_)) {
        core_ = core;
        break;
      }
    }
    cpu_set_t loop;
    CPU_ZERO(&loop);
    CPU_SET(core_, &loop);
    if (sched_setaffinity(0, sizeof loop, &loop) != 0) {
      core_ = -1;
      return;
    }
    const std::lock_guard<std::mutex> lock(d::mutex);
    d::others = allowed_;
    CPU_CLR(core_, &d::others);
    d::reserved = true;
  }
  // Gives the thread back the cores it had; threads started since keep theirs.
  ~LoopCore() {
    if (!reserved()) return;
    namespace d = loop_core_detail;
    {
      const std::lock_guard<std::mutex> lock(d::mutex);
      d::reserved = false;
    }
    sched_setaffinity(0, sizeof allowed_, &allowed_);
  }
  LoopCore(const LoopCore&) = delete;
  LoopCore& operator=(const LoopCore&) = delete;

  bool reserved() const { return core_ >= 0; }
  // The loop's core, -1 when none is reserved.
  int core() const { return core_; }
  // For the journal: "the loop runs on core 1, the other threads on 0".
  std::string Describe() const {
    if (!reserved()) return "the loop shares its cores with the other threads";
    cpu_set_t others = allowed_;
    CPU_CLR(core_, &others);
    return "the loop runs on core " + std::to_string(core_) + ", the other threads on " +
           loop_core_detail::CoreList(others);
  }

 private:
  cpu_set_t allowed_{};
  int core_ = -1;
};

// Called first by each thread the daemon starts besides the loop: it moves to the cores the
// loop left. Nothing when no loop holds a core (one core, the virtual clock, tools and tests).
inline void StayOffTheLoopCore() {
  namespace d = loop_core_detail;
  cpu_set_t others;
  {
    const std::lock_guard<std::mutex> lock(d::mutex);
    if (!d::reserved) return;
    others = d::others;
  }
  sched_setaffinity(0, sizeof others, &others);
}

}  // namespace vt
