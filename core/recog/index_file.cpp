#include "core/recog/index_file.h"

#include "core/db/sql_connection.h"
#include "core/io/checksum.h"
#include "core/recog/kdtree_file.h"

#include <nlohmann/json.hpp>
#include <opencv2/flann.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string_view>

namespace heft {

namespace {

// Opens `path` for reading only when it is a regular file: O_NONBLOCK so that a FIFO put there
// cannot block the open, fstat on what was opened so that a symlink to /dev/zero (endless bytes)
// or to a folder is refused rather than read. -1 when it is absent or not a regular file.
int openRegularFile(const std::string& path, off_t& size) {
    int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
    if (fd < 0) return -1;
    struct stat st {};
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        ::close(fd);
        return -1;
    }
    size = st.st_size;
    return fd;
}

bool checksumOfFile(const std::string& path, uint64_t& out) {
    off_t size = 0;
    int fd = openRegularFile(path, size);
    if (fd < 0) return false;
    Checksum c;
    std::vector<unsigned char> buffer(1 << 20);
    off_t done = 0;
    bool ok = true;
    // At most the size fstat gave: a file that grows while it is read is not the one checked.
    while (done < size) {
        ssize_t n = ::read(fd, buffer.data(), size_t(std::min<off_t>(off_t(buffer.size()), size - done)));
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            ok = false;
            break;
        }
        c.add(buffer.data(), size_t(n));
        done += n;
    }
    ::close(fd);
    if (!ok) return false;
    out = c.value();
    return true;
}

// The key file is a few hundred bytes; anything beyond 64 KiB is not one.
bool readKeyFile(const std::string& path, std::string& out) {
    constexpr off_t kMaxKeyBytes = 64 * 1024;
    off_t size = 0;
    int fd = openRegularFile(path, size);
    if (fd < 0) return false;
    bool ok = size <= kMaxKeyBytes;
    out.assign(ok ? size_t(size) : 0, '\0');
    for (size_t done = 0; ok && done < out.size();) {
        ssize_t n = ::read(fd, out.data() + done, out.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) ok = false;
        else done += size_t(n);
    }
    ::close(fd);
    return ok;
}

bool isRegularFile(const std::string& path) {
    off_t size = 0;
    int fd = openRegularFile(path, size);
    if (fd >= 0) ::close(fd);
    return fd >= 0;
}

// `NAME.tmp-PID` beside the index, left by a process killed while it wrote (kill -9, a crash):
// removed once that process is gone. A live writer's temporary is left alone.
void removeStaleTemporaries(const std::string& indexPath) {
    namespace fs = std::filesystem;
    const fs::path index(indexPath);
    fs::path folder = index.parent_path();
    if (folder.empty()) folder = ".";
    const std::string prefix = index.filename().string() + ".tmp-";
    std::error_code ec;
    for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (name.compare(0, prefix.size(), prefix) != 0) continue;
        const std::string pidText = name.substr(prefix.size());
        if (pidText.empty() || pidText.find_first_not_of("0123456789") != std::string::npos || pidText.size() > 9) continue;
        const pid_t pid = pid_t(std::stol(pidText));
        if (pid <= 0 || (::kill(pid, 0) != 0 && errno == ESRCH)) {
            std::error_code removeError;
            fs::remove(it->path(), removeError);
        }
    }
}

std::string keyPath(const IndexFile& f) { return f.path + ".json"; }

nlohmann::json keyJson(const IndexKey& k, uint64_t fileChecksum) {
    // Checksums as text: JSON numbers lose 64-bit integers in other readers.
    return {{"format", "heft-flann-index/1"}, {"database_revision", k.revision}, {"rows", k.rows}, {"cols", k.cols},
            {"data_checksum", std::to_string(k.dataChecksum)}, {"trees", k.trees}, {"seed", std::to_string(k.seed)},
            {"file_checksum", std::to_string(fileChecksum)}};
}

// FLANN reads a file cut short or garbled as far as it goes and may answer "loaded": behind a key
// that matches (written by another build, or forged) such trees fail the first search with an
// assertion, or answer wrongly. Rows of the data, searched for, must be found at distance 0
// (a tree's descent with a point it holds ends in that point's leaf), or the file is not used.
bool findsItsOwnRows(cv::flann::Index& index, const cv::Mat& data) {
    constexpr int kProbes = kIndexProbeRows;
    const int probes = std::min(kProbes, data.rows);
    cv::Mat queries(probes, data.cols, data.type());
    for (int i = 0; i < probes; ++i) data.row(int(int64_t(i) * data.rows / probes)).copyTo(queries.row(i));
    try {
        cv::Mat indices, distances;
        index.knnSearch(queries, indices, distances, 1, cv::flann::SearchParams(32));
        for (int i = 0; i < probes; ++i) {
            const int found = indices.at<int>(i, 0);
            if (found < 0 || found >= data.rows || distances.at<float>(i, 0) != 0) return false;
        }
        return true;
    } catch (const std::exception&) {
        return false;
    }
}

}  // namespace

IndexFile indexFileBeside(const std::string& databasePath, int64_t revision) {
    if (!db::isServerUri(databasePath)) return {databasePath + ".flann", revision};
    // A server's index is cached in the user's cache folder, named by the server and database
    // (the URI without its password), so each robot keeps its own copy.
    const char* xdg = std::getenv("XDG_CACHE_HOME");
    const char* home = std::getenv("HOME");
    std::filesystem::path dir = xdg && *xdg ? std::filesystem::path(xdg) / "heft"
                                : std::filesystem::path(home && *home ? home : "/tmp") / ".cache" / "heft";
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);  // when it cannot be made, saving fails and the index is rebuilt
    Checksum c;
    const std::string name = db::displayName(databasePath);
    c.add(name.data(), name.size());
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(c.value()));
    return {(dir / ("server-" + std::string(hex) + ".flann")).string(), revision};
}

std::string IndexFile::beside(const std::string& suffix) const {
    constexpr std::string_view kFlann = ".flann";
    const bool flann = path.size() >= kFlann.size() && path.compare(path.size() - kFlann.size(), kFlann.size(), kFlann) == 0;
    return (flann ? path.substr(0, path.size() - kFlann.size()) : path) + suffix;
}

uint64_t checksumOf(const cv::Mat& data) {
    Checksum c;
    if (data.isContinuous()) c.add(data.ptr(), data.total() * data.elemSize());
    else
        for (int r = 0; r < data.rows; ++r) c.add(data.ptr(r), size_t(data.cols) * data.elemSize());
    return c.value();
}

std::unique_ptr<cv::flann::Index> loadIndexFile(const IndexFile& file, const IndexKey& key, const cv::Mat& data) {
    try {
        removeStaleTemporaries(file.path);
        removeStaleTemporaries(keyPath(file));
        std::string keyText;
        if (!readKeyFile(keyPath(file), keyText)) return nullptr;
        nlohmann::json stored = nlohmann::json::parse(keyText, nullptr, false);
        if (stored.is_discarded() || !stored.is_object() || !stored.contains("file_checksum")) return nullptr;
        uint64_t fileChecksum = 0;
        if (!checksumOfFile(file.path, fileChecksum)) return nullptr;
        if (stored != keyJson(key, fileChecksum)) return nullptr;  // stale, other parameters, or altered
        if (!isRegularFile(file.path)) return nullptr;  // swapped since the checksum: FLANN opens by name
        // What FLANN's own reader would trust: its counts and pointers (kdtree_file.h).
        if (!kdTreeFileProblem(file.path, data.rows, data.cols, key.trees).empty()) return nullptr;
        auto index = std::make_unique<cv::flann::Index>();
        if (!index->load(data, file.path)) return nullptr;
        if (!findsItsOwnRows(*index, data)) return nullptr;
        return index;
    } catch (const std::exception&) {
        return nullptr;  // FLANN refused the file: build anew
    }
}

bool saveIndexFile(cv::flann::Index& index, const IndexFile& file, const IndexKey& key) {
    const std::string temporary = file.path + ".tmp-" + std::to_string(::getpid());
    std::error_code ec;
    removeStaleTemporaries(file.path);
    removeStaleTemporaries(keyPath(file));
    try {
        index.save(temporary);
        uint64_t fileChecksum = 0;
        if (!checksumOfFile(temporary, fileChecksum)) throw std::runtime_error("unreadable");
        std::filesystem::rename(temporary, file.path);
        // The key as its own temporary renamed into place, not written through what is there: a
        // symlink or a FIFO in its place is replaced, as the index itself is.
        const std::string keyTemporary = keyPath(file) + ".tmp-" + std::to_string(::getpid());
        {
            std::ofstream out(keyTemporary, std::ios::binary | std::ios::trunc);
            out << keyJson(key, fileChecksum).dump(1) << "\n";
            out.close();
            if (!out) {
                std::filesystem::remove(keyTemporary, ec);
                throw std::runtime_error("unwritable");
            }
        }
        std::filesystem::rename(keyTemporary, keyPath(file), ec);
        if (ec) {
            std::filesystem::remove(keyTemporary, ec);
            throw std::runtime_error("unwritable");
        }
        return true;
    } catch (const std::exception&) {
        std::filesystem::remove(temporary, ec);
        return false;
    }
}

}  // namespace heft
