// `heft db import`: an export read and checked, then imported into a database in one transaction.
#include "core/db/db_json.h"
#include "core/db/object_database.h"
#include "fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static heft::db::ObjectDatabase database((heft::fuzz::scratch() / "target.heftdb").string(),
                                             heft::db::ObjectDatabase::Access::ReadWrite);
    const std::string path = heft::fuzz::writeInput("export.json", {reinterpret_cast<const char*>(data), size});
    heft::fuzz::expectCleanRefusal([&] { database.import(heft::db::readJson(path)); }, heft::fuzz::scratch().string());
    return 0;
}
