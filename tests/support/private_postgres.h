#pragma once
// A private PostgreSQL cluster for one test process: initdb and pg_ctl into a scratch folder,
// listening only on a Unix socket there (no TCP port, nothing of the machine's own server), one
// superuser `heft` with trust on that socket, and one role `secret` that needs its password.
// Stopped (immediate) and removed when the object goes. PostgreSQL refuses to run as root (CI
// runs as root), so there it runs as Debian's `postgres` user. Tests skip when initdb is absent.
// No test framework here (GoogleTest and Qt Test use it alike); HEFT_PRIVATE_POSTGRES below is
// GoogleTest's way in.
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace heft::test {

class PrivatePostgres {
public:
    // The newest installed server's programs, or empty.
    static std::filesystem::path binDir() {
        std::vector<std::filesystem::path> found;
        std::error_code ec;
        for (const auto& e : std::filesystem::directory_iterator("/usr/lib/postgresql", ec))
            if (std::filesystem::exists(e.path() / "bin" / "initdb")) found.push_back(e.path() / "bin");
        std::sort(found.begin(), found.end());
        return found.empty() ? std::filesystem::path() : found.back();
    }

    // Starts the cluster; `error` says why it could not (the caller skips or fails with it).
    static std::optional<PrivatePostgres> start(std::string& error) {
        PrivatePostgres pg;
        pg.bin_ = binDir();
        if (pg.bin_.empty()) {
            error = "no PostgreSQL server installed (/usr/lib/postgresql/*/bin/initdb; packaging/install-deps.sh installs it)";
            return std::nullopt;
        }
        std::string pattern = (std::filesystem::temp_directory_path() / "heft-pg-XXXXXX").string();
        if (!::mkdtemp(pattern.data())) {
            error = "cannot make a folder under " + std::filesystem::temp_directory_path().string();
            return std::nullopt;
        }
        pg.dir_ = pattern;
        std::filesystem::permissions(pg.dir_, std::filesystem::perms::all);  // the server's user writes here
        pg.asUser_ = ::geteuid() == 0 ? "runuser -u postgres -- " : "";
        const std::string data = (pg.dir_ / "data").string(), sock = pg.dir_.string();
        if (!pg.run("initdb -D " + data + " -U heft --auth=trust -E UTF8 --no-sync --no-instructions", error)) return std::nullopt;
        // Before the trust line: the password role, so that a wrong password is refused.
        {
            const auto hba = pg.dir_ / "data" / "pg_hba.conf";
            std::ifstream in(hba);
            std::string rest((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
            in.close();
            std::ofstream out(hba, std::ios::trunc);
            out << "local all secret scram-sha-256\n" << rest;
        }
        const std::string options = "-c listen_addresses='' -c unix_socket_directories='" + sock +
                                    "' -c fsync=off -c max_connections=60 -c shared_buffers=32MB";
        if (!pg.run("pg_ctl -D " + data + " -l " + (pg.dir_ / "server.log").string() + " -w -t 60 -o \"" + options + "\" start",
                    error))
            return std::nullopt;
        pg.running_ = true;
        if (!pg.psql("postgres", "CREATE ROLE secret LOGIN SUPERUSER PASSWORD 'right-password'", error)) return std::nullopt;
        return pg;
    }

    PrivatePostgres(PrivatePostgres&& o) noexcept
        : bin_(std::move(o.bin_)), dir_(std::move(o.dir_)), asUser_(std::move(o.asUser_)), running_(o.running_) {
        o.running_ = false;
        o.dir_.clear();
    }
    PrivatePostgres& operator=(PrivatePostgres&&) = delete;
    ~PrivatePostgres() {
        std::string ignored;
        if (running_) run("pg_ctl -D " + (dir_ / "data").string() + " -m immediate -w stop", ignored);
        std::error_code ec;
        if (!dir_.empty() && !std::getenv("HEFT_KEEP_TEST_FILES")) std::filesystem::remove_all(dir_, ec);
    }

    // A new, empty database and its URI (user heft, no password, the private socket); throws
    // std::runtime_error with psql's words when it cannot.
    std::string createDatabase(const std::string& name) {
        std::string error;
        if (!psql("postgres", "CREATE DATABASE " + name, error)) throw std::runtime_error(error);
        return uri(name);
    }
    std::string uri(const std::string& database, const std::string& user = "heft") const {
        return "postgresql://" + user + "@/" + database + "?host=" + dir_.string();
    }
    const std::filesystem::path& socketDir() const { return dir_; }
    // Runs SQL on a database as heft (behind Heft's back, as the SQLite tests' sql() does).
    bool psql(const std::string& database, const std::string& sql, std::string& error) const {
        return run("psql -X -q -v ON_ERROR_STOP=1 -h " + dir_.string() + " -U heft -d " + database + " -c \"" + sql + "\"",
                   error);
    }

private:
    PrivatePostgres() = default;
    bool run(const std::string& command, std::string& error) const {
        const std::string log = (dir_ / "command.log").string();
        const std::string line = asUser_ + (bin_ / command).string() + " >" + log + " 2>&1";
        if (std::system(line.c_str()) == 0) return true;
        std::ifstream in(log);
        error = line + ":\n" + std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        return false;
    }
    std::filesystem::path bin_, dir_;
    std::string asUser_;
    bool running_ = false;
};

}  // namespace heft::test

// GoogleTest: starts the cluster, or skips the test where no server is installed (saying so); a
// server that is installed and does not start fails the test.
#define HEFT_PRIVATE_POSTGRES(var)                                                     \
    std::string var##Error;                                                            \
    auto var##Started = heft::test::PrivatePostgres::start(var##Error);                \
    if (!var##Started && heft::test::PrivatePostgres::binDir().empty())                \
        GTEST_SKIP() << "private PostgreSQL: " << var##Error;                          \
    if (!var##Started) FAIL() << "private PostgreSQL did not start: " << var##Error;   \
    heft::test::PrivatePostgres& var = *var##Started
