#pragma once
// What the e2e tests of bad input check and touch: a refusal (exit 2 with an error naming the
// file or value), SQL run on a database behind Heft's back, a file's bytes before and after.
#include "cli_runner.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace heft::test {

// Exit code 2 and an error message on stderr that names `fragment`.
inline ::testing::AssertionResult refused(const CliResult& r, const std::string& fragment) {
    if (r.exitCode != 2) return ::testing::AssertionFailure() << "exit code " << r.exitCode << ", stderr: " << r.err;
    if (r.err.find(fragment) == std::string::npos)
        return ::testing::AssertionFailure() << "stderr does not name '" << fragment << "': " << r.err;
    if (r.err.find("error") == std::string::npos) return ::testing::AssertionFailure() << "no error in: " << r.err;
    return ::testing::AssertionSuccess();
}

inline void sql(const std::filesystem::path& db, const std::string& statements) {
    sqlite3* h = nullptr;
    ASSERT_EQ(sqlite3_open(db.c_str(), &h), SQLITE_OK);
    char* err = nullptr;
    int rc = sqlite3_exec(h, statements.c_str(), nullptr, nullptr, &err);
    std::string why = err ? err : "";
    sqlite3_free(err);
    sqlite3_close(h);
    ASSERT_EQ(rc, SQLITE_OK) << why;
}

inline std::string bytesOf(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace heft::test
