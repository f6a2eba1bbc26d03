#include "daemon/core/pending_writes.h"

#include <type_traits>
#include <utility>

namespace vt::daemon {

bool PendingWrites::Push(PendingWrite write) {
  if (writes_.size() >= capacity_) return false;
  writes_.push_back(std::move(write));
  return true;
}

int64_t PendingWrites::RowId(int64_t key) const {
  const auto found = row_ids_.find(key);
  return found == row_ids_.end() ? 0 : found->second;
}

Result<int64_t> PendingWrites::WriteOne(SessionStore* store, const PendingWrite& write,
                                        int64_t parent_id) {
  return std::visit(
      [&](const auto& record) -> Result<int64_t> {
        using Record = std::decay_t<decltype(record)>;
        if constexpr (std::is_same_v<Record, SessionRecord>) {
          return store->BeginSession(record);
        } else if constexpr (std::is_same_v<Record, ExerciseRecord>) {
          ExerciseRecord resolved = record;
          resolved.session_id = parent_id;
          return store->BeginExercise(resolved);
        } else if constexpr (std::is_same_v<Record, RepetitionRecord>) {
          RepetitionRecord resolved = record;
          resolved.exercise_id = parent_id;
          return store->AddRepetition(resolved);
        } else if constexpr (std::is_same_v<Record, EventRecord>) {
          EventRecord resolved = record;
          resolved.session_id = parent_id;
          return store->AddEvent(resolved);
        } else {
          static_assert(std::is_same_v<Record, SessionEnd>);
          auto ended = store->EndSession(parent_id, record);
          if (!ended) return ended.error();
          return parent_id;
        }
      },
      write.record);
}

FlushResult PendingWrites::Flush(SessionStore* store) {
  FlushResult result;
  while (!writes_.empty()) {
    const PendingWrite& write = writes_.front();
    int64_t parent_id = 0;
    if (write.parent_key != 0) {
      parent_id = RowId(write.parent_key);
      if (parent_id == 0) {  // its session or exercise was dropped: so is it
        ++result.dropped;
        writes_.pop_front();
        continue;
      }
    }
    auto id = WriteOne(store, write, parent_id);
    if (!id) {
      const StoreFault fault = ClassifyStoreError(store->last_error_code());
      if (IsRetried(fault)) {
        result.fault = fault;
        result.error = id.error();
        return result;
      }
      ++result.dropped;
      result.refused.push_back(id.error());
      writes_.pop_front();
      continue;
    }
    if (write.key != 0) row_ids_[write.key] = *id;
    ++result.written;
    writes_.pop_front();
  }
  return result;
}

}  // namespace vt::daemon
