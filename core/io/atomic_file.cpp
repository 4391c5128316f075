#include "core/io/atomic_file.h"

#include "core/error.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <random>

namespace heft {

namespace fs = std::filesystem;

namespace {

std::string reason() { return std::strerror(errno); }

// The file the bytes are meant for: a symlink's (final) target, checked to be a regular file or absent.
fs::path destination(const std::string& path) {
    std::error_code ec;
    fs::path p = path;
    if (fs::is_symlink(fs::symlink_status(p, ec))) {
        p = fs::weakly_canonical(p, ec);
        if (ec) throw Error(path + ": cannot follow the symlink (" + ec.message() + ")");
    }
    auto st = fs::status(p, ec);
    if (fs::exists(st) && !fs::is_regular_file(st))
        throw Error(path + ": is not a regular file (a device, a FIFO or a folder); write to a file instead");
    return p;
}

}  // namespace

void checkWritable(const std::string& path) {
    if (path.empty()) throw Error("an output path is empty");
    fs::path folder = destination(path).parent_path();
    if (folder.empty()) folder = ".";
    std::error_code ec;
    if (!fs::is_directory(folder, ec)) throw Error(path + ": cannot be written: its folder does not exist");
    if (::access(folder.c_str(), W_OK) != 0) throw Error(path + ": cannot be written: its folder is not writable");
}

void writeFileAtomically(const std::string& path, std::string_view bytes) {
    if (path.empty()) throw Error("an output path is empty");
    const fs::path target = destination(path);
    fs::path folder = target.parent_path();
    if (folder.empty()) folder = ".";
    std::random_device rd;
    // Appended piece by piece: GCC 12 warns falsely (-Wrestrict, bug 105329) on "." + string.
    std::string name = ".";
    name += target.filename().string();
    name += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(rd());
    const fs::path tmp = folder / name;
    int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0) throw Error(path + ": cannot write here (" + reason() + ")");
    auto fail = [&](const std::string& what) {
        std::string why = reason();
        if (fd >= 0) ::close(fd);
        ::unlink(tmp.c_str());
        throw Error(path + ": " + what + " (" + why + "); nothing was changed");
    };
    // Keep the permissions of the file it replaces.
    struct stat old {};
    if (::stat(target.c_str(), &old) == 0) ::fchmod(fd, old.st_mode & 07777);
    for (size_t done = 0; done < bytes.size();) {
        ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            if (n == 0) errno = ENOSPC;
            fail("writing failed");
        }
        done += size_t(n);
    }
    if (::fsync(fd) != 0) fail("writing failed");
    int closed = ::close(fd);
    fd = -1;
    if (closed != 0) fail("writing failed");
    if (::rename(tmp.c_str(), target.c_str()) != 0) fail("cannot replace it");
}

}  // namespace heft
