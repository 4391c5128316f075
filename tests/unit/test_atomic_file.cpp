// Output files that never lie (core/io/atomic_file.h): whole or not at all, a symlink written
// through, a device refused, a failed write leaving the old file and no temporary behind.
#include "core/error.h"
#include "core/io/atomic_file.h"
#include "test_support.h"

#include <sys/resource.h>

#include <csignal>

using namespace heft;
namespace fs = std::filesystem;

namespace {

std::string read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), {});
}

size_t filesIn(const fs::path& dir) {
    size_t n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
    return n;
}

}  // namespace

TEST(AtomicFile, WritesAndReplacesWhole) {
    auto dir = test::scratchDir("atomic");
    auto f = dir / "out.json";
    writeFileAtomically(f.string(), "first");
    writeFileAtomically(f.string(), "second");
    EXPECT_EQ(read(f), "second");
    EXPECT_EQ(filesIn(dir), 1u) << "no temporary left behind";
}

TEST(AtomicFile, WritesThroughASymlink) {
    auto dir = test::scratchDir("atomic-link");
    fs::create_directories(dir / "real");
    writeFileAtomically((dir / "real/target.json").string(), "old");
    fs::create_symlink(dir / "real/target.json", dir / "link.json");
    writeFileAtomically((dir / "link.json").string(), "new");
    EXPECT_TRUE(fs::is_symlink(dir / "link.json")) << "the link must stay a link";
    EXPECT_EQ(read(dir / "real/target.json"), "new");
}

TEST(AtomicFile, RefusesDevicesAndFolders) {
    auto dir = test::scratchDir("atomic-dev");
    for (std::string p : {std::string("/dev/full"), std::string("/dev/null"), dir.string()}) {
        try {
            writeFileAtomically(p, "x");
            FAIL() << p << " accepted";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
        }
    }
    EXPECT_THROW(writeFileAtomically((dir / "no/such/folder/x.json").string(), "x"), Error);
}

TEST(AtomicFile, AFailedWriteKeepsTheOldFileAndLeavesNoTemporary) {
    auto dir = test::scratchDir("atomic-full");
    auto f = dir / "out.json";
    writeFileAtomically(f.string(), "the old contents");
    // A file-size limit makes write() fail as a full disk would (SIGXFSZ ignored: EFBIG instead).
    rlimit old{};
    ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
    auto previous = std::signal(SIGXFSZ, SIG_IGN);
    rlimit small = old;
    small.rlim_cur = 4;
    ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
    std::string why;
    try {
        writeFileAtomically(f.string(), std::string(1000, 'x'));
    } catch (const Error& e) {
        why = e.what();
    }
    setrlimit(RLIMIT_FSIZE, &old);
    std::signal(SIGXFSZ, previous);
    EXPECT_NE(why.find(f.string()), std::string::npos) << why;
    EXPECT_NE(why.find("nothing was changed"), std::string::npos) << why;
    EXPECT_EQ(read(f), "the old contents");
    EXPECT_EQ(filesIn(dir), 1u) << "no temporary left behind";
}
