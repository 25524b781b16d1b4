#pragma once
/// \file StudyDbSql.h
/// Private to StudyDb*.cpp: the Qt SQL helpers the database, its schema and its import share.

#include <QSqlDatabase>
#include <QSqlError>
#include <QSqlQuery>
#include <QString>
#include <QVariant>
#include <initializer_list>
#include <string>

#include "viren/core/Error.h"
#include "viren/dicomnet/StudyDb.h"

namespace viren::dicomnet::sql {

/// The database's own words for a failure ("database or disk is full", "attempt to write a
/// readonly database"), as an IoError naming `what` and the file.
[[noreturn]] inline void fail(const QSqlError& e, const std::string& what,
                              const std::string& file) {
  std::string why = e.databaseText().toStdString();
  if (why.empty()) why = e.text().toStdString();
  throw IoError("study database " + file + ": " + what + " failed: " + why);
}

/// Runs one statement (no result rows wanted); IoError on failure.
inline void exec(QSqlDatabase& db, const QString& statement, const std::string& file) {
  QSqlQuery q(db);
  if (!q.exec(statement)) fail(q.lastError(), statement.left(60).toStdString(), file);
}

/// A prepared statement with positional values; IoError on failure.
inline void run(QSqlQuery& q, std::initializer_list<QVariant> values, const std::string& file) {
  int i = 0;
  for (const QVariant& v : values) q.bindValue(i++, v);
  if (!q.exec()) fail(q.lastError(), q.lastQuery().left(60).toStdString(), file);
}

inline void prepare(QSqlQuery& q, const QString& statement, const std::string& file) {
  if (!q.prepare(statement)) fail(q.lastError(), statement.left(60).toStdString(), file);
}

inline QString qs(const std::string& s) { return QString::fromStdString(s); }
inline std::string str(const QVariant& v) { return v.toString().toStdString(); }

}  // namespace viren::dicomnet::sql

namespace viren::dicomnet {

/// The open connection of one StudyDb (StudyDb.cpp opens and migrates it, StudyDbImport.cpp
/// fills it).
struct StudyDb::Impl {
  std::string file;
  std::string storage;
  QString connection;  ///< unique per StudyDb: Qt SQL connections are named per process
  QSqlDatabase db;
  int version = 0;
  bool readOnly = false;  ///< opened as an immutable file (a WAL database on a read-only medium)

  /// IoError for a database opened read-only, before any write is tried.
  void requireWritable(const std::string& what) const {
    if (readOnly)
      throw IoError("the study database " + file + " is on a read-only medium: cannot " + what);
  }
};

}  // namespace viren::dicomnet
