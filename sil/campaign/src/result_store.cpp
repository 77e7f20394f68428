#include "campaign/result_store.hpp"

#include <sqlite3.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <stdexcept>

#include "report/campaign_report.hpp"

namespace sftc::sil {
namespace {

// The schema (README "Campaigns"). A metric that is NaN is stored as NULL (SQLite has no NaN).
std::string schema() {
  std::string runs =
      "CREATE TABLE IF NOT EXISTS runs (\n"
      "  run_id TEXT PRIMARY KEY, ord INTEGER NOT NULL, scenario TEXT NOT NULL,\n"
      "  controller TEXT NOT NULL, seed INTEGER, point TEXT NOT NULL, tau_s REAL, period_s REAL,\n"
      "  duration_s REAL, finite INTEGER NOT NULL, fault_corners INTEGER NOT NULL,\n"
      "  pass INTEGER NOT NULL, goals_failed TEXT NOT NULL,";
  for (const MetricAxis& a : metric_axes()) {
    const std::string n = a.name;
    runs += "\n  " + n + "_rms REAL, " + n + "_peak REAL, passive_" + n + "_rms REAL, passive_" +
            n + "_peak REAL, ratio_" + n + " REAL,";
  }
  runs +=
      "\n  has_recovery INTEGER NOT NULL, recovery_heave_s REAL, recovery_pitch_s REAL,"
      " recovery_roll_s REAL,\n  has_ride INTEGER NOT NULL, has_conventional INTEGER NOT NULL,"
      " has_locked INTEGER NOT NULL,\n  reproduce TEXT NOT NULL);\n";
  return runs +
         "CREATE TABLE IF NOT EXISTS criteria (\n"
         "  run_id TEXT NOT NULL, k INTEGER NOT NULL, name TEXT NOT NULL, value REAL,\n"
         "  conventional REAL, locked REAL, PRIMARY KEY (run_id, name));\n";
}

std::vector<std::string> run_columns() {
  std::vector<std::string> c{"run_id",        "ord",   "scenario",    "controller", "seed",
                             "point",         "tau_s", "period_s",    "duration_s", "finite",
                             "fault_corners", "pass",  "goals_failed"};
  for (const MetricAxis& a : metric_axes()) {
    const std::string n = a.name;
    for (const std::string& s :
         {n + "_rms", n + "_peak", "passive_" + n + "_rms", "passive_" + n + "_peak", "ratio_" + n})
      c.push_back(s);
  }
  for (const char* s : {"has_recovery", "recovery_heave_s", "recovery_pitch_s", "recovery_roll_s",
                        "has_ride", "has_conventional", "has_locked", "reproduce"})
    c.emplace_back(s);
  return c;
}

class Stmt {
 public:
  Stmt(sqlite3* db, const std::string& sql) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s_, nullptr) != SQLITE_OK)
      throw std::runtime_error(std::string("sqlite: ") + sqlite3_errmsg(db) + " in: " + sql);
  }
  ~Stmt() { sqlite3_finalize(s_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  sqlite3_stmt* get() const { return s_; }
  void bind(int i, double v) {
    if (std::isnan(v))
      sqlite3_bind_null(s_, i);
    else
      sqlite3_bind_double(s_, i, v);
  }
  void bind_int(int i, long long v) { sqlite3_bind_int64(s_, i, v); }
  void bind_null(int i) { sqlite3_bind_null(s_, i); }
  void bind_text(int i, const std::string& v) {
    sqlite3_bind_text(s_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
  }
  double real(int i) const {
    return sqlite3_column_type(s_, i) == SQLITE_NULL ? std::nan("") : sqlite3_column_double(s_, i);
  }
  bool null(int i) const { return sqlite3_column_type(s_, i) == SQLITE_NULL; }
  long long integer(int i) const { return sqlite3_column_int64(s_, i); }
  std::string text(int i) const {
    const auto* t = sqlite3_column_text(s_, i);
    return t == nullptr ? std::string() : std::string(reinterpret_cast<const char*>(t));
  }

 private:
  sqlite3_stmt* s_ = nullptr;
};

}  // namespace

ResultStore::ResultStore(const std::string& path, bool exclusive) : path_(path) {
  if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) !=
      SQLITE_OK) {
    const std::string msg = db_ != nullptr ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    throw std::runtime_error(path + ": cannot open: " + msg);
  }
  // Another process on the same file (a mistaken second worker of the shard) waits, not fails;
  // WAL: a commit is one append, and a killed process leaves only whole transactions.
  sqlite3_busy_timeout(db_, 60000);
  if (exclusive) exec("PRAGMA locking_mode=EXCLUSIVE");
  exec("PRAGMA journal_mode=WAL");
  exec("PRAGMA synchronous=NORMAL");
  // A bounded page cache (256 KiB, SQLite's default is 2 MiB per connection): the report reads
  // every group through it, and its growth toward the default cap was most of a big campaign's
  // memory growth.
  exec("PRAGMA cache_size=-256");
  exec(schema().c_str());
}

ResultStore::~ResultStore() {
  sqlite3_close(db_);
}

void ResultStore::exec(const char* sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err != nullptr ? err : "error";
    sqlite3_free(err);
    throw std::runtime_error(path_ + ": " + msg);
  }
}

void ResultStore::insert(const CampaignRun& r, std::size_t ord) {
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto cols = run_columns();
  std::string sql = "INSERT OR REPLACE INTO runs (";
  std::string marks;
  for (std::size_t i = 0; i < cols.size(); ++i) {
    sql += (i ? "," : "") + cols[i];
    marks += i ? ",?" : "?";
  }
  sql += ") VALUES (" + marks + ")";
  std::string failed;
  for (const GoalCheck& g : run_goals(r))
    if (!g.pass) failed += (failed.empty() ? "" : ",") + g.goal;
  exec("BEGIN IMMEDIATE");
  try {
    Stmt s(db_, sql);
    int i = 1;
    s.bind_text(i++, r.id);
    s.bind_int(i++, static_cast<long long>(ord));
    s.bind_text(i++, r.scenario);
    s.bind_text(i++, r.controller);
    if (r.seed)
      s.bind_int(i++, static_cast<long long>(*r.seed));
    else
      s.bind_null(i++);
    s.bind_text(i++, r.point);
    s.bind(i++, r.tau_s);
    s.bind(i++, r.period_s);
    s.bind(i++, r.duration_s);
    s.bind_int(i++, r.finite ? 1 : 0);
    s.bind_int(i++, r.fault_corners);
    s.bind_int(i++, failed.empty() ? 1 : 0);
    s.bind_text(i++, failed);
    for (const MetricAxis& a : metric_axes()) {
      s.bind(i++, (r.metrics.*a.member).rms);
      s.bind(i++, (r.metrics.*a.member).peak);
      s.bind(i++, (r.passive.*a.member).rms);
      s.bind(i++, (r.passive.*a.member).peak);
      s.bind(i++, (r.metrics.*a.member).rms / (r.passive.*a.member).rms);
    }
    s.bind_int(i++, r.recovery ? 1 : 0);
    for (const auto* v :
         {r.recovery ? &r.recovery->heave : nullptr, r.recovery ? &r.recovery->pitch : nullptr,
          r.recovery ? &r.recovery->roll : nullptr}) {
      if (v != nullptr && *v)
        s.bind(i++, **v);
      else
        s.bind_null(i++);  // never recovered, or no faults (has_recovery = 0)
    }
    s.bind_int(i++, r.ride ? 1 : 0);
    s.bind_int(i++, r.ride_conventional ? 1 : 0);
    s.bind_int(i++, r.ride_locked ? 1 : 0);
    s.bind_text(i++, r.reproduce);
    if (sqlite3_step(s.get()) != SQLITE_DONE)
      throw std::runtime_error(path_ + ": " + sqlite3_errmsg(db_));
    if (r.ride) {
      Stmt del(db_, "DELETE FROM criteria WHERE run_id = ?");
      del.bind_text(1, r.id);
      sqlite3_step(del.get());
      Stmt c(db_,
             "INSERT INTO criteria (run_id, k, name, value, conventional, locked) "
             "VALUES (?,?,?,?,?,?)");
      for (std::size_t k = 0; k < r.ride->size(); ++k) {
        sqlite3_reset(c.get());
        c.bind_text(1, r.id);
        c.bind_int(2, static_cast<long long>(k));
        c.bind_text(3, (*r.ride)[k].first);
        c.bind(4, (*r.ride)[k].second);
        const auto ref = [&](const std::optional<FlatCriteria>& f) {
          return f && k < f->size() ? (*f)[k].second : std::nan("");
        };
        c.bind(5, ref(r.ride_conventional));
        c.bind(6, ref(r.ride_locked));
        if (sqlite3_step(c.get()) != SQLITE_DONE)
          throw std::runtime_error(path_ + ": " + sqlite3_errmsg(db_));
      }
    }
    exec("COMMIT");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

std::set<std::string> ResultStore::ids() {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::set<std::string> out;
  Stmt s(db_, "SELECT run_id FROM runs");
  while (sqlite3_step(s.get()) == SQLITE_ROW) out.insert(s.text(0));
  return out;
}

namespace {

std::string select_runs() {
  const auto cols = run_columns();
  std::string sql = "SELECT ";
  for (std::size_t i = 0; i < cols.size(); ++i) sql += (i ? "," : "") + cols[i];
  return sql + " FROM runs";
}

/// The current row of a select_runs() statement (criteria not read: the flags say which exist).
CampaignRun read_run(const Stmt& s) {
  CampaignRun r;
  int i = 0;
  r.id = s.text(i++);
  ++i;  // ord
  r.scenario = s.text(i++);
  r.controller = s.text(i++);
  if (!s.null(i)) r.seed = static_cast<std::uint64_t>(s.integer(i));
  ++i;
  r.point = s.text(i++);
  r.tau_s = s.real(i++);
  r.period_s = s.real(i++);
  r.duration_s = s.real(i++);
  r.finite = s.integer(i++) != 0;
  r.fault_corners = static_cast<int>(s.integer(i++));
  i += 2;  // pass, goals_failed: derived
  for (const MetricAxis& a : metric_axes()) {
    (r.metrics.*a.member).rms = s.real(i++);
    (r.metrics.*a.member).peak = s.real(i++);
    (r.passive.*a.member).rms = s.real(i++);
    (r.passive.*a.member).peak = s.real(i++);
    ++i;  // ratio: derived
  }
  if (s.integer(i++) != 0) {
    Recovery rec;
    for (auto* v : {&rec.heave, &rec.pitch, &rec.roll}) {
      if (!s.null(i)) *v = s.real(i);
      ++i;
    }
    r.recovery = rec;
  } else {
    i += 3;
  }
  const bool ride = s.integer(i++) != 0, conv = s.integer(i++) != 0, locked = s.integer(i++) != 0;
  if (ride) r.ride = FlatCriteria{};
  if (conv) r.ride_conventional = FlatCriteria{};
  if (locked) r.ride_locked = FlatCriteria{};
  r.reproduce = s.text(i++);
  return r;
}

const char* const kGroupWhere = " WHERE scenario = ?1 AND controller = ?2 AND point = ?3";
const char* const kGroupOrder = " ORDER BY COALESCE(seed, 0), ord";

void bind_group(Stmt& s, const CampaignGroup& g) {
  s.bind_text(1, g.scenario);
  s.bind_text(2, g.controller);
  s.bind_text(3, g.point);
}

}  // namespace

bool ResultStore::has(const std::string& id) {
  const std::lock_guard<std::mutex> lock(mutex_);
  Stmt s(db_, "SELECT 1 FROM runs WHERE run_id = ?");
  s.bind_text(1, id);
  return sqlite3_step(s.get()) == SQLITE_ROW;
}

std::size_t ResultStore::count() {
  const std::lock_guard<std::mutex> lock(mutex_);
  Stmt s(db_, "SELECT count(*) FROM runs");
  sqlite3_step(s.get());
  return static_cast<std::size_t>(s.integer(0));
}

std::vector<CampaignGroup> ResultStore::groups() {
  std::vector<CampaignGroup> out;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    Stmt s(db_,
           "SELECT scenario, controller, point, count(*), sum(finite), max(COALESCE(seed, 0)), "
           "min(ord) AS o FROM runs GROUP BY scenario, controller, point ORDER BY o");
    while (sqlite3_step(s.get()) == SQLITE_ROW) {
      CampaignGroup g;
      g.scenario = s.text(0);
      g.controller = s.text(1);
      g.point = s.text(2);
      g.runs = static_cast<std::size_t>(s.integer(3));
      g.finite = static_cast<std::size_t>(s.integer(4));
      g.last_seed = static_cast<std::uint64_t>(s.integer(5));
      out.push_back(std::move(g));
    }
    Stmt first(db_, select_runs() + kGroupWhere + kGroupOrder + " LIMIT 1");
    for (CampaignGroup& g : out) {
      sqlite3_reset(first.get());
      bind_group(first, g);
      if (sqlite3_step(first.get()) == SQLITE_ROW) g.first = read_run(first);
    }
  }
  return out;
}

void ResultStore::each_run(const std::function<void(const CampaignRun&)>& f) {
  const std::lock_guard<std::mutex> lock(mutex_);
  Stmt s(db_, select_runs() + " ORDER BY ord");
  while (sqlite3_step(s.get()) == SQLITE_ROW) f(read_run(s));
}

void ResultStore::each_run(const CampaignGroup& g,
                           const std::function<void(const CampaignRun&)>& f) {
  const std::lock_guard<std::mutex> lock(mutex_);
  Stmt s(db_, select_runs() + kGroupWhere + kGroupOrder);
  bind_group(s, g);
  while (sqlite3_step(s.get()) == SQLITE_ROW) f(read_run(s));
}

void ResultStore::each_sorted(const CampaignGroup& g, const RunValue& v, bool finite_only,
                              const std::function<void(double, const std::string&)>& f) {
  const std::lock_guard<std::mutex> lock(mutex_);
  static const char* const kRecovery[3] = {"recovery_heave_s", "recovery_pitch_s",
                                           "recovery_roll_s"};
  std::string value, from = " FROM runs r";
  switch (v.kind) {
    case RunValue::Kind::kRmsRatio:
      value = std::string("r.ratio_") + metric_axes().at(v.axis).name;
      break;
    case RunValue::Kind::kPassiveRms:
      value = std::string("r.passive_") + metric_axes().at(v.axis).name + "_rms";
      break;
    case RunValue::Kind::kRecovery:
      // NULL with has_recovery = 1 is "never": +inf (1e999), after every time.
      value = std::string("CASE WHEN r.has_recovery = 0 THEN NULL ELSE COALESCE(r.") +
              kRecovery[v.axis] + ", 1e999) END";
      break;
    case RunValue::Kind::kRide:
    case RunValue::Kind::kRideRatio:
      from += " LEFT JOIN criteria c ON c.run_id = r.run_id AND c.name = ?4";
      // As the double division: x / 0 is ±inf, 0 / 0 NaN (SQL gives NULL for both).
      value = v.kind == RunValue::Kind::kRide
                  ? "c.value"
                  : "CASE WHEN r.has_conventional = 0 THEN NULL WHEN c.conventional = 0 THEN "
                    "(CASE WHEN c.value > 0 THEN 1e999 WHEN c.value < 0 THEN -1e999 END) "
                    "ELSE c.value / c.conventional END";
      break;
  }
  Stmt s(db_, "SELECT v, id FROM (SELECT " + value +
                  " AS v, r.run_id AS id, COALESCE(r.seed, 0) AS sd, r.ord AS o" + from +
                  " WHERE r.scenario = ?1 AND r.controller = ?2 AND r.point = ?3" +
                  (finite_only ? " AND r.finite = 1" : "") + ") ORDER BY v IS NULL, v, sd, o");
  bind_group(s, g);
  if (v.kind == RunValue::Kind::kRide || v.kind == RunValue::Kind::kRideRatio)
    s.bind_text(4, v.criterion);
  while (sqlite3_step(s.get()) == SQLITE_ROW) f(s.real(0), s.text(1));
}

void merge_results(const std::vector<std::string>& inputs, const std::string& out) {
  namespace fs = std::filesystem;
  const std::string partial = out + ".partial";
  std::error_code ec;
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) fs::remove(partial + suffix, ec);
  {
    ResultStore store(partial);  // the schema
    (void)store;
  }
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(partial.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK) {
    sqlite3_close(db);
    throw std::runtime_error(partial + ": cannot open");
  }
  sqlite3_busy_timeout(db, 60000);
  sqlite3_exec(db, "PRAGMA cache_size=-256", nullptr, nullptr, nullptr);  // as ResultStore's
  const auto exec = [&](const std::string& sql) {
    char* err = nullptr;
    if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
      const std::string msg = err != nullptr ? err : "error";
      sqlite3_free(err);
      sqlite3_close(db);
      throw std::runtime_error(partial + ": " + msg + " (" + sql.substr(0, 60) + ")");
    }
  };
  for (const std::string& in : inputs) {
    std::string lit = "'";
    for (char ch : in) lit += ch == '\'' ? std::string("''") : std::string(1, ch);
    lit += "'";
    exec("ATTACH DATABASE " + lit + " AS src");
    exec("BEGIN");
    exec("INSERT OR IGNORE INTO main.runs SELECT * FROM src.runs");
    exec("INSERT OR IGNORE INTO main.criteria SELECT * FROM src.criteria");
    exec("COMMIT");
    exec("DETACH DATABASE src");
  }
  // The report's reads: a group's runs in seed order, every run in plan order.
  exec("CREATE INDEX IF NOT EXISTS runs_group ON runs (scenario, controller, point, seed, ord)");
  exec("CREATE INDEX IF NOT EXISTS runs_ord ON runs (ord)");
  exec("PRAGMA journal_mode=DELETE");  // one self-contained file
  sqlite3_close(db);
  fs::rename(partial, out, ec);
  if (ec) throw std::runtime_error(out + ": cannot rename " + partial + ": " + ec.message());
}

}  // namespace sftc::sil
