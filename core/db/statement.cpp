#include "core/db/statement.h"

#include "core/error.h"

namespace heft::db {

int Statement::column(std::string_view name) const {
    for (int c = 0, n = c_->columnCount(); c < n; ++c)
        if (c_->columnName(c) == name) return c;
    throw Error("no column '" + std::string(name) + "' in \"" + c_->sql() + "\"");
}

ReadSnapshot::ReadSnapshot(SqlConnection* db) : db_(db), own_(!db->inTransaction()) {
    if (own_) db_->beginRead();
}

ReadSnapshot::~ReadSnapshot() {
    if (!own_) return;
    try {
        db_->commit();  // a read: nothing to commit
    } catch (...) {
        db_->rollback();
    }
}

}  // namespace heft::db
