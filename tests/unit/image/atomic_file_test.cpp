// image/atomic_file.h: nothing exists under any name until a commit, several files commit
// together or not at all, --force replaces only regular files, and write errors name the
// reason.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "image/atomic_file.h"
#include "image/exr_io.h"

namespace tripla {
namespace {

namespace fs = std::filesystem;

struct ScratchDir {
    fs::path path;
    ScratchDir() {
        path = fs::temp_directory_path() / ("tripla-atomic-test-" + std::to_string(getpid()) + "-" +
                                            ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::create_directories(path);
    }
    ~ScratchDir() { fs::remove_all(path); }
    std::vector<std::string> names() const {
        std::vector<std::string> out;
        for (const auto& e : fs::directory_iterator(path)) out.push_back(e.path().filename().string());
        return out;
    }
};

std::vector<unsigned char> bytes_of(const std::string& s) { return {s.begin(), s.end()}; }

std::string read_text(const fs::path& p) {
    std::ifstream in(p);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(PendingFile, NothingIsNamedUntilCommit) {
    ScratchDir dir;
    {
        PendingFile f(dir.path / "a.txt", false);
        f.write(bytes_of(std::string(100000, 'x')));
        EXPECT_TRUE(dir.names().empty()) << dir.names().front();
    }  // destroyed without a commit
    EXPECT_TRUE(dir.names().empty());
    PendingFile f(dir.path / "a.txt", false);
    f.write(bytes_of("hello"));
    f.commit();
    EXPECT_EQ(dir.names(), std::vector<std::string>{"a.txt"});
    EXPECT_EQ(read_text(dir.path / "a.txt"), "hello");
}

TEST(PendingFile, NeverReplacesWithoutOverwrite) {
    ScratchDir dir;
    std::ofstream(dir.path / "a.txt") << "old";
    EXPECT_THROW(PendingFile(dir.path / "a.txt", false), ImageIoError);
    // A file that appears between the open and the commit is not replaced either.
    PendingFile f(dir.path / "b.txt", false);
    f.write(bytes_of("new"));
    std::ofstream(dir.path / "b.txt") << "raced";
    EXPECT_THROW(f.commit(), ImageIoError);
    EXPECT_EQ(read_text(dir.path / "b.txt"), "raced");
    EXPECT_EQ(dir.names().size(), 2u);
}

TEST(PendingFile, OverwriteReplacesOnlyRegularFiles) {
    ScratchDir dir;
    std::ofstream(dir.path / "a.txt") << "old";
    write_text_atomically(dir.path / "a.txt", "new", true);
    EXPECT_EQ(read_text(dir.path / "a.txt"), "new");
    ASSERT_EQ(::mkfifo((dir.path / "fifo").c_str(), 0600), 0);
    fs::create_symlink("/proc/self/fd/1", dir.path / "link");
    fs::create_directory(dir.path / "dir");
    for (const char* name : {"fifo", "link", "dir"}) {
        try {
            write_text_atomically(dir.path / name, "x", true);
            ADD_FAILURE() << name << " replaced";
        } catch (const ImageIoError& e) {
            const std::string m = e.what();
            EXPECT_TRUE(m.find("not a regular file") != std::string::npos || m.find("is a directory") != std::string::npos) << m;
        }
    }
    EXPECT_TRUE(fs::is_fifo(fs::symlink_status(dir.path / "fifo")));
    EXPECT_TRUE(fs::is_symlink(fs::symlink_status(dir.path / "link")));
    EXPECT_TRUE(fs::is_directory(dir.path / "dir"));
    EXPECT_EQ(dir.names().size(), 4u);  // a.txt and the three, no temporaries
}

TEST(CommitTogether, AFailureRemovesTheFilesItCreated) {
    ScratchDir dir;
    std::vector<PendingFile> files;
    files.emplace_back(dir.path / "image.exr", false);
    files.emplace_back(dir.path / "report.json", false);
    files[0].write(bytes_of("image"));
    files[1].write(bytes_of("report"));
    std::ofstream(dir.path / "report.json") << "someone else's";
    EXPECT_THROW(commit_together(files), ImageIoError);
    EXPECT_EQ(dir.names(), std::vector<std::string>{"report.json"});
    EXPECT_EQ(read_text(dir.path / "report.json"), "someone else's");
}

TEST(PendingFile, MissingDirectoryIsNamed) {
    ScratchDir dir;
    try {
        PendingFile f(dir.path / "no" / "x.exr", false);
        FAIL() << "opened";
    } catch (const ImageIoError& e) {
        EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
    }
}

// A write past RLIMIT_FSIZE with SIGXFSZ ignored (as tripla's main does) fails with the
// system's reason and leaves nothing; run in a child so the limit does not touch the test.
TEST(PendingFile, WriteErrorGivesTheReasonAndLeavesNothing) {
    ScratchDir dir;
    const auto child = [&] {
        std::signal(SIGXFSZ, SIG_IGN);
        const rlimit limit{4096, 4096};
        setrlimit(RLIMIT_FSIZE, &limit);
        try {
            write_text_atomically(dir.path / "big.exr", std::string(100000, 'x'), false);
        } catch (const ImageIoError& e) {
            std::fprintf(stderr, "%s\n", e.what());
            std::_Exit(fs::exists(dir.path / "big.exr") ? 2 : 0);
        }
        std::_Exit(1);
    };
    EXPECT_EXIT(child(), ::testing::ExitedWithCode(0),
                "big.exr: write failed after 4096 of 100000 bytes: File too large");
    EXPECT_TRUE(dir.names().empty());
}

}  // namespace
}  // namespace tripla
