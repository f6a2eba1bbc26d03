// Reading back what a test's service or daemon stored: every repetition of every session.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "daemon/store/session_store.h"

namespace vt::daemon::test_fixture {

// Every repetition of every exercise of every session in `store`, in id order.
inline std::vector<Stored<RepetitionRecord>> AllRepetitions(SessionStore* store) {
  std::vector<Stored<RepetitionRecord>> all;
  auto sessions = store->Sessions();
  EXPECT_TRUE(sessions.ok());
  if (!sessions.ok()) return all;
  for (const StoredSession& s : *sessions) {
    auto exercises = store->Exercises(s.id);
    if (!exercises.ok()) continue;
    for (const auto& e : *exercises) {
      auto reps = store->Repetitions(e.id);
      if (reps.ok()) all.insert(all.end(), reps->begin(), reps->end());
    }
  }
  return all;
}

// The same of the database at `db`, opened for the call.
inline std::vector<Stored<RepetitionRecord>> AllRepetitions(const std::string& db) {
  auto store = SessionStore::Open(db);
  EXPECT_TRUE(store.ok()) << (store.ok() ? "" : store.error().Message());
  if (!store.ok()) return {};
  return AllRepetitions(&*store);
}

}  // namespace vt::daemon::test_fixture
