// SQLite recordings in the rosbag2 "sqlite3" layout (schema version 3, as
// ROS 2 Humble writes it), plus mapunc's `message_stamps` table.
//
// Durability: the database runs in WAL mode and messages are committed in
// batches (every kBatchMessages messages or kBatchInterval, whichever comes
// first, and on Flush()). Every commit is followed by a passive checkpoint,
// which copies the committed pages from the WAL into the .db3 itself: a
// process killed mid-recording leaves a .db3 that, alone (copied without its
// -wal, as a bag is when someone copies "the recording"), opens and holds
// every batch committed before the last one, and with its WAL everything up
// to the last commit. SQLite's own autocheckpoint (1000 pages, ~4 MB) left 41 %
// of a killed recording's rows in the WAL only. A clean close also returns to
// a single-file database that ROS 2 bag tooling opens directly.
#include "recording/bag.hpp"

#include <sqlite3.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <stdexcept>

namespace mapunc {
namespace {

constexpr int kBatchMessages = 200;
constexpr auto kBatchInterval = std::chrono::milliseconds(250);

std::runtime_error SqlError(sqlite3* db, const std::string& path, const std::string& what) {
  return std::runtime_error("recording " + path + ": " + what + ": " +
                            (db ? sqlite3_errmsg(db) : "cannot allocate sqlite handle"));
}

void Exec(sqlite3* db, const std::string& path, const char* sql) {
  char* err = nullptr;
  if (sqlite3_exec(db, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    std::string msg = err ? err : "unknown error";
    sqlite3_free(err);
    throw std::runtime_error("recording " + path + ": '" + sql + "': " + msg);
  }
}

sqlite3_stmt* Prepare(sqlite3* db, const std::string& path, const char* sql) {
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(db, sql, -1, &stmt, nullptr) != SQLITE_OK)
    throw SqlError(db, path, std::string("preparing '") + sql + "'");
  return stmt;
}

bool HasTable(sqlite3* db, const char* name) {
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(db, "SELECT 1 FROM sqlite_master WHERE type='table' AND name=?", -1, &stmt,
                         nullptr) != SQLITE_OK)
    return false;
  sqlite3_bind_text(stmt, 1, name, -1, SQLITE_TRANSIENT);
  const bool found = sqlite3_step(stmt) == SQLITE_ROW;
  sqlite3_finalize(stmt);
  return found;
}

const char* const kSchema = R"sql(
CREATE TABLE schema(schema_version INTEGER PRIMARY KEY, ros_distro TEXT NOT NULL);
INSERT INTO schema VALUES(3, 'humble');
CREATE TABLE metadata(id INTEGER PRIMARY KEY, metadata_version INTEGER NOT NULL,
                      metadata TEXT NOT NULL);
CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL,
                    serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL);
CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL,
                      timestamp INTEGER NOT NULL, data BLOB NOT NULL);
CREATE INDEX timestamp_idx ON messages (timestamp ASC);
CREATE TABLE message_stamps(message_id INTEGER PRIMARY KEY, source_stamp_ns INTEGER NOT NULL);
)sql";

}  // namespace

// ---------------------------------------------------------------- writer

struct BagWriter::Impl {
  std::string path;
  sqlite3* db = nullptr;
  sqlite3_stmt* insert_topic = nullptr;
  sqlite3_stmt* insert_message = nullptr;
  sqlite3_stmt* insert_stamp = nullptr;
  std::map<std::string, int64_t> topic_ids;
  bool in_transaction = false;
  int pending = 0;
  std::chrono::steady_clock::time_point last_commit = std::chrono::steady_clock::now();

  void Begin() {
    if (in_transaction) return;
    Exec(db, path, "BEGIN");
    in_transaction = true;
  }
  void Commit() {
    if (!in_transaction) return;
    Exec(db, path, "COMMIT");
    in_transaction = false;
    // PASSIVE never waits for readers (a reader open on the recording only
    // holds back the frames it still needs; the next batch copies them).
    sqlite3_wal_checkpoint_v2(db, nullptr, SQLITE_CHECKPOINT_PASSIVE, nullptr, nullptr);
    pending = 0;
    last_commit = std::chrono::steady_clock::now();
  }
  void Close() noexcept {
    if (!db) return;
    try {
      Commit();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s\n", e.what());
    }
    sqlite3_finalize(insert_topic);
    sqlite3_finalize(insert_message);
    sqlite3_finalize(insert_stamp);
    // Back to a single self-contained file (checkpoints and removes the WAL).
    sqlite3_exec(db, "PRAGMA journal_mode=DELETE", nullptr, nullptr, nullptr);
    sqlite3_close(db);
    db = nullptr;
  }
};

BagWriter::BagWriter(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  // A recording may be the first file of its directory (`mapunc map --out new/maps.db3`).
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  if (ec)
    throw std::runtime_error("recording " + path + ": cannot create its directory " +
                             parent.string() + ": " + ec.message());
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) ::unlink((path + suffix).c_str());
  if (sqlite3_open_v2(path.c_str(), &impl_->db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE,
                      nullptr) != SQLITE_OK) {
    std::runtime_error err = SqlError(impl_->db, path, "cannot create");
    sqlite3_close(impl_->db);
    impl_->db = nullptr;
    throw err;
  }
  try {
    Exec(impl_->db, path, "PRAGMA journal_mode=WAL");
    Exec(impl_->db, path, "PRAGMA synchronous=NORMAL");
    Exec(impl_->db, path, kSchema);
    impl_->insert_topic = Prepare(impl_->db, path,
                                  "INSERT INTO topics(name, type, serialization_format, "
                                  "offered_qos_profiles) VALUES(?, ?, ?, ?)");
    impl_->insert_message =
        Prepare(impl_->db, path, "INSERT INTO messages(topic_id, timestamp, data) VALUES(?, ?, ?)");
    impl_->insert_stamp = Prepare(
        impl_->db, path, "INSERT INTO message_stamps(message_id, source_stamp_ns) VALUES(?, ?)");
  } catch (...) {
    impl_->Close();
    throw;
  }
}

BagWriter::~BagWriter() { impl_->Close(); }

void BagWriter::AddTopic(const std::string& name, const std::string& type) {
  AddTopic(name, type, "");
}

void BagWriter::AddTopic(const std::string& name, const std::string& type,
                         const std::string& offered_qos_profiles) {
  if (impl_->topic_ids.count(name)) return;
  sqlite3_stmt* s = impl_->insert_topic;
  sqlite3_reset(s);
  sqlite3_bind_text(s, 1, name.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(s, 2, type.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(s, 3, "cdr", -1, SQLITE_STATIC);
  sqlite3_bind_text(s, 4, offered_qos_profiles.c_str(), -1, SQLITE_TRANSIENT);
  if (sqlite3_step(s) != SQLITE_DONE)
    throw SqlError(impl_->db, impl_->path, "adding topic " + name);
  impl_->topic_ids[name] = sqlite3_last_insert_rowid(impl_->db);
}

bool BagWriter::Write(const BagMessage& message) {
  auto it = impl_->topic_ids.find(message.topic);
  if (it == impl_->topic_ids.end()) return false;
  try {
    impl_->Begin();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return false;
  }
  sqlite3_stmt* m = impl_->insert_message;
  sqlite3_reset(m);
  sqlite3_bind_int64(m, 1, it->second);
  sqlite3_bind_int64(m, 2, message.receive_time_ns);
  // An empty vector's data() may be null; SQLite would then store NULL.
  static const uint8_t kEmpty = 0;
  sqlite3_bind_blob(m, 3, message.data.empty() ? &kEmpty : message.data.data(),
                    static_cast<int>(message.data.size()), SQLITE_STATIC);
  if (sqlite3_step(m) != SQLITE_DONE) return false;
  const int64_t id = sqlite3_last_insert_rowid(impl_->db);
  sqlite3_stmt* s = impl_->insert_stamp;
  sqlite3_reset(s);
  sqlite3_bind_int64(s, 1, id);
  sqlite3_bind_int64(s, 2, message.source_stamp_ns);
  if (sqlite3_step(s) != SQLITE_DONE) return false;
  ++impl_->pending;
  if (impl_->pending >= kBatchMessages ||
      std::chrono::steady_clock::now() - impl_->last_commit >= kBatchInterval) {
    try {
      impl_->Commit();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return false;
    }
  }
  return true;
}

void BagWriter::Flush() { impl_->Commit(); }

const std::string& BagWriter::path() const { return impl_->path; }

// ---------------------------------------------------------------- reader

struct BagReader::Impl {
  std::string path;
  sqlite3* db = nullptr;
  bool has_stamps = false;
};

BagReader::BagReader(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  if (::access(path.c_str(), R_OK) != 0)
    throw std::runtime_error("recording " + path + ": cannot open (missing or unreadable)");
  // Read-write open (never created) so SQLite can recover a WAL left by an
  // interrupted recording; fall back to read-only on a read-only file.
  int rc = sqlite3_open_v2(path.c_str(), &impl_->db, SQLITE_OPEN_READWRITE, nullptr);
  if (rc != SQLITE_OK) {
    sqlite3_close(impl_->db);
    impl_->db = nullptr;
    rc = sqlite3_open_v2(path.c_str(), &impl_->db, SQLITE_OPEN_READONLY, nullptr);
  }
  if (rc != SQLITE_OK) {
    std::runtime_error err = SqlError(impl_->db, path, "cannot open");
    sqlite3_close(impl_->db);
    impl_->db = nullptr;
    throw err;
  }
  sqlite3_busy_timeout(impl_->db, 2000);
  if (!HasTable(impl_->db, "topics") || !HasTable(impl_->db, "messages")) {
    sqlite3_close(impl_->db);
    impl_->db = nullptr;
    throw std::runtime_error("recording " + path +
                             ": not a bag (no 'topics' and 'messages' tables)");
  }
  impl_->has_stamps = HasTable(impl_->db, "message_stamps");
}

BagReader::~BagReader() {
  if (impl_->db) sqlite3_close(impl_->db);
}

std::vector<BagTopic> BagReader::Topics() const {
  std::vector<BagTopic> topics;
  sqlite3_stmt* s = Prepare(impl_->db, impl_->path,
                            "SELECT id, name, type, serialization_format FROM topics ORDER BY id");
  while (sqlite3_step(s) == SQLITE_ROW) {
    BagTopic t;
    t.id = sqlite3_column_int64(s, 0);
    t.name = reinterpret_cast<const char*>(sqlite3_column_text(s, 1));
    t.type = reinterpret_cast<const char*>(sqlite3_column_text(s, 2));
    t.serialization_format = reinterpret_cast<const char*>(sqlite3_column_text(s, 3));
    topics.push_back(std::move(t));
  }
  sqlite3_finalize(s);
  return topics;
}

void BagReader::ForEach(const std::string& topic,
                        const std::function<void(const BagMessage&)>& fn) const {
  ForEachInRange(topic, INT64_MIN, INT64_MAX, fn);
}

void BagReader::ForEachInRange(const std::string& topic, int64_t begin_ns, int64_t end_ns,
                               const std::function<void(const BagMessage&)>& fn) const {
  std::string sql = "SELECT t.name, m.timestamp, ";
  sql += impl_->has_stamps ? "COALESCE(s.source_stamp_ns, 0)" : "0";
  sql += ", m.data FROM messages m JOIN topics t ON t.id = m.topic_id ";
  if (impl_->has_stamps) sql += "LEFT JOIN message_stamps s ON s.message_id = m.id ";
  sql += "WHERE m.timestamp >= ?1 AND m.timestamp < ?2 ";
  if (!topic.empty()) sql += "AND t.name = ?3 ";
  sql += "ORDER BY m.timestamp, m.id";
  sqlite3_stmt* s = Prepare(impl_->db, impl_->path, sql.c_str());
  sqlite3_bind_int64(s, 1, begin_ns);
  sqlite3_bind_int64(s, 2, end_ns);
  if (!topic.empty()) sqlite3_bind_text(s, 3, topic.c_str(), -1, SQLITE_TRANSIENT);
  BagMessage msg;
  int rc;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    msg.topic = reinterpret_cast<const char*>(sqlite3_column_text(s, 0));
    msg.receive_time_ns = sqlite3_column_int64(s, 1);
    msg.source_stamp_ns = sqlite3_column_int64(s, 2);
    const auto* blob = static_cast<const uint8_t*>(sqlite3_column_blob(s, 3));
    const int n = sqlite3_column_bytes(s, 3);
    msg.data.assign(blob, blob + n);
    fn(msg);
  }
  sqlite3_finalize(s);
  if (rc != SQLITE_DONE) throw SqlError(impl_->db, impl_->path, "reading messages");
}

int64_t BagReader::Count(const std::string& topic) const {
  const char* sql = topic.empty() ? "SELECT COUNT(*) FROM messages"
                                  : "SELECT COUNT(*) FROM messages m JOIN topics t ON t.id = "
                                    "m.topic_id WHERE t.name = ?1";
  sqlite3_stmt* s = Prepare(impl_->db, impl_->path, sql);
  if (!topic.empty()) sqlite3_bind_text(s, 1, topic.c_str(), -1, SQLITE_TRANSIENT);
  int64_t n = 0;
  if (sqlite3_step(s) == SQLITE_ROW) n = sqlite3_column_int64(s, 0);
  sqlite3_finalize(s);
  return n;
}

}  // namespace mapunc
