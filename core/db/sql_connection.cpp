#include "core/db/sql_connection.h"

#include "core/db/postgres_connection.h"
#include "core/db/sqlite_connection.h"

#include <regex>

namespace heft::db {

bool isServerUri(std::string_view database) {
    return database.rfind("postgresql://", 0) == 0 || database.rfind("postgres://", 0) == 0;
}

std::string displayName(std::string_view database) {
    std::string s(database);
    if (!isServerUri(s)) return s;
    // user:password@ -> user@, and a password=... parameter dropped
    s = std::regex_replace(s, std::regex(R"(^(postgres(ql)?://[^/@:]*):[^/@]*@)"), "$1@");
    s = std::regex_replace(s, std::regex(R"(([?&])password=[^&]*&?)"), "$1");
    while (!s.empty() && (s.back() == '&' || s.back() == '?')) s.pop_back();
    return s;
}

std::unique_ptr<SqlConnection> openConnection(const std::string& database, const ConnectionOptions& options) {
    if (isServerUri(database)) return openPostgres(database, options);
    return openSqlite(database, options);
}

}  // namespace heft::db
