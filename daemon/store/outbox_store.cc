// The session store's outbox (outbox.h): the rows, their bound, and the encoder's calls inside
// the writes' transactions.
#include <sqlite3.h>

#include <algorithm>
#include <exception>
#include <utility>

#include "daemon/store/row_mapper.h"
#include "daemon/store/session_store.h"
#include "daemon/store/statement_use.h"

namespace vt::daemon {
namespace {

constexpr std::string_view kInsertOutbox =
    "INSERT INTO outbox (resource_type, resource_id, payload, created) VALUES (?1, ?2, ?3, ?4)";
constexpr std::string_view kCountRefused =
    "UPDATE outbox_state SET refused = refused + ?1 WHERE id = 1";
constexpr std::string_view kSelectOutbox =
    "SELECT seq, resource_type, resource_id, payload, created FROM outbox WHERE seq > ?1 "
    "ORDER BY seq LIMIT ?2";
constexpr std::string_view kDeleteOutbox = "DELETE FROM outbox WHERE seq = ?1";
constexpr std::string_view kSelectOutboxState =
    "SELECT pending, refused, (SELECT created FROM outbox ORDER BY seq LIMIT 1) "
    "FROM outbox_state WHERE id = 1";

}  // namespace

void SessionStore::SetOutboxEncoder(std::shared_ptr<const OutboxEncoder> encoder,
                                    int64_t capacity) {
  outbox_encoder_ = std::move(encoder);
  outbox_capacity_ = capacity < 1 ? 1 : capacity;
}

Result<int64_t> SessionStore::InsertOutboxEntries(std::span<const OutboxEntry> entries) {
  auto state = Outbox();
  if (!state) return state.error();
  const int64_t room = std::max<int64_t>(0, outbox_capacity_ - state->pending);
  const auto taken = std::min<int64_t>(room, static_cast<int64_t>(entries.size()));
  for (int64_t i = 0; i < taken; ++i) {
    const OutboxEntry& entry = entries[static_cast<size_t>(i)];
    auto statement = Statement(kInsertOutbox);
    if (!statement) return statement.error();
    rows::BindColumns bind(*statement);
    bind.Text(entry.resource_type).Text(entry.resource_id).Text(entry.payload).Text(entry.created);
    if (!bind.ok()) return DbError("cannot bind the outbox entry");
    if (auto done = StepDone(
            *statement, "add " + entry.resource_type + "/" + entry.resource_id + " to the outbox");
        !done) {
      return done.error();
    }
  }
  const int64_t refused = static_cast<int64_t>(entries.size()) - taken;
  if (refused > 0) {
    auto statement = Statement(kCountRefused);
    if (!statement) return statement.error();
    if (!rows::BindColumns(*statement).Int(refused).ok()) return DbError("cannot bind the count");
    if (auto done = StepDone(*statement, "count the entries the full outbox refused"); !done) {
      return done.error();
    }
  }
  return taken;
}

Status SessionStore::Enqueue(
    const std::function<std::vector<OutboxEntry>(const OutboxEncoder&)>& encode) {
  if (!outbox_encoder_) return {};
  std::vector<OutboxEntry> entries;
  bool encoded = true;
  try {
    entries = encode(*outbox_encoder_);
  } catch (const std::exception&) {
    // The record matters more than its copy for the fleet: it is stored, the loss is counted.
    encoded = false;
  }
  if (!encoded) {
    auto statement = Statement(kCountRefused);
    if (!statement) return statement.error();
    if (!rows::BindColumns(*statement).Int(1).ok()) return DbError("cannot bind the count");
    return StepDone(*statement, "count an entry that could not be encoded");
  }
  auto inserted = InsertOutboxEntries(entries);
  if (!inserted) return inserted.error();
  return {};
}

Result<int64_t> SessionStore::AddToOutbox(std::span<const OutboxEntry> entries) {
  return InTransaction("add to the outbox",
                       [&]() -> Result<int64_t> { return InsertOutboxEntries(entries); });
}

Result<std::vector<OutboxRow>> SessionStore::OutboxAfter(int64_t after_seq, int limit) {
  auto statement = Statement(kSelectOutbox);
  if (!statement) return statement.error();
  sqlite3_stmt* s = *statement;
  const StatementUse use(s);
  if (!rows::BindColumns(s).Int(after_seq).Int(limit < 1 ? 1 : limit).ok()) {
    return DbError("cannot bind the outbox query");
  }
  std::vector<OutboxRow> out;
  int rc;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    rows::ReadColumns row(s, 0);
    OutboxRow read;
    read.seq = row.Int();
    read.entry.resource_type = row.Text();
    read.entry.resource_id = row.Text();
    read.entry.payload = row.Text();
    read.entry.created = row.Text();
    out.push_back(std::move(read));
  }
  if (rc != SQLITE_DONE) return DbError("cannot read the outbox");
  return out;
}

Result<int64_t> SessionStore::DeleteFromOutbox(std::span<const int64_t> seqs) {
  return InTransaction("delete sent rows from the outbox", [&]() -> Result<int64_t> {
    int64_t deleted = 0;
    for (int64_t seq : seqs) {
      auto statement = Statement(kDeleteOutbox);
      if (!statement) return statement.error();
      if (!rows::BindColumns(*statement).Int(seq).ok()) return DbError("cannot bind the seq");
      if (auto done = StepDone(*statement, "delete outbox row " + std::to_string(seq)); !done) {
        return done.error();
      }
      deleted += sqlite3_changes(db_.get());
    }
    return deleted;
  });
}

Result<OutboxCounts> SessionStore::Outbox() {
  auto statement = Statement(kSelectOutboxState);
  if (!statement) return statement.error();
  sqlite3_stmt* s = *statement;
  const StatementUse use(s);
  if (sqlite3_step(s) != SQLITE_ROW) return DbError("cannot read the outbox's state");
  rows::ReadColumns row(s, 0);
  OutboxCounts counts;
  counts.pending = row.Int();
  counts.refused = row.Int();
  counts.oldest_created = row.Text();
  return counts;
}

}  // namespace vt::daemon
