// The loop's own core (base/loop_core.h): with two or more cores the loop's thread is pinned to
// the last one and a thread that asks keeps off it; the cores come back when the loop ends; with
// one core nothing changes.
#include "base/loop_core.h"

#include <gtest/gtest.h>
#include <sched.h>

#include <thread>

namespace vt {
namespace {

cpu_set_t ThisThreadsCores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  EXPECT_EQ(sched_getaffinity(0, sizeof set, &set), 0);
  return set;
}

// The cores a thread started now has once it asked to keep off the loop's core.
cpu_set_t CoresOfAThreadThatKeepsOff() {
  cpu_set_t seen;
  std::thread([&] {
    StayOffTheLoopCore();
    seen = ThisThreadsCores();
  }).join();
  return seen;
}

int LastCore(const cpu_set_t& set) {
  for (int core = CPU_SETSIZE - 1; core >= 0; --core) {
    if (CPU_ISSET(core, &set)) return core;
  }
  return -1;
}

TEST(LoopCore, TheLoopKeepsTheLastCoreAndTheOtherThreadsTheRest) {
  const cpu_set_t allowed = ThisThreadsCores();
  if (CPU_COUNT(&allowed) < 2) GTEST_SKIP() << "one core: nothing to reserve";
  const int last = LastCore(allowed);
  cpu_set_t others = allowed;
  CPU_CLR(last, &others);
  {
    const LoopCore loop;
    ASSERT_TRUE(loop.reserved());
    EXPECT_EQ(loop.core(), last);
    const cpu_set_t pinned = ThisThreadsCores();
    EXPECT_EQ(CPU_COUNT(&pinned), 1);
    EXPECT_TRUE(CPU_ISSET(last, &pinned));
    const cpu_set_t other = CoresOfAThreadThatKeepsOff();
    EXPECT_TRUE(CPU_EQUAL(&other, &others)) << "a thread that keeps off runs on the rest";
    EXPECT_NE(loop.Describe().find("core " + std::to_string(last)), std::string::npos)
        << loop.Describe();
  }
  const cpu_set_t after = ThisThreadsCores();
  EXPECT_TRUE(CPU_EQUAL(&after, &allowed)) << "the loop's thread gets its cores back";
  const cpu_set_t later = CoresOfAThreadThatKeepsOff();
  EXPECT_TRUE(CPU_EQUAL(&later, &allowed)) << "with no loop holding a core, nothing moves";
}

TEST(LoopCore, OnOneCoreNothingIsReserved) {
  const cpu_set_t allowed = ThisThreadsCores();
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(LastCore(allowed), &one);
  ASSERT_EQ(sched_setaffinity(0, sizeof one, &one), 0);
  {
    const LoopCore loop;
    EXPECT_FALSE(loop.reserved());
    EXPECT_EQ(loop.core(), -1);
    EXPECT_EQ(loop.Describe(), "the loop shares its cores with the other threads");
    const cpu_set_t other = CoresOfAThreadThatKeepsOff();
    EXPECT_TRUE(CPU_EQUAL(&other, &one)) << "a thread started here keeps the core it inherited";
  }
  ASSERT_EQ(sched_setaffinity(0, sizeof allowed, &allowed), 0);
}

}  // namespace
}  // namespace vt
