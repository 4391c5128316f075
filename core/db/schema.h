#pragma once
// The object database's schema as forward migrations: migration k takes a database from
// user_version k to k+1, so a file written by any earlier Heft opens in this one.
#include "core/db/sql_connection.h"

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace heft::db {

// 'HEFT' in PRAGMA application_id marks a Heft database.
constexpr int32_t kApplicationId = 0x48454654;

// migrations()[k] is the SQL from version k to k+1; the current version is migrations().size().
const std::vector<std::string_view>& migrations();
inline int currentSchemaVersion() { return int(migrations().size()); }
// Migration k as the store's dialect writes it.
std::string migrationSql(size_t k, Dialect dialect);

}  // namespace heft::db
