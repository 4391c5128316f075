#pragma once
// Heft's own invariants over every row of an object database: what `db export`, `merge`,
// `recognize` and the window rely on (blob lengths against their counts, images that decode,
// JSON columns that parse, enums and numbers in range). `heft db check` reports them; import and
// merge run them inside their transaction and commit only when none is broken.
#include "core/db/sql_connection.h"

#include <string>
#include <vector>

namespace heft::db {

// One line per broken invariant, naming the table and row; empty when all hold.
std::vector<std::string> rowProblems(SqlConnection& db);

}  // namespace heft::db
