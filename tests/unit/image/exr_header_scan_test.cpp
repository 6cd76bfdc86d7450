// exr_header_scan: a header attribute that claims more bytes than the file holds is refused
// before OpenEXR allocates them (tripla_fuzz_exr_part's finding); valid files pass.
#include "image/exr_header_scan.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "image/exr_io.h"

namespace tripla {
namespace {

namespace fs = std::filesystem;

constexpr std::uint64_t kNoLimit = ~std::uint64_t{0};

class ExrHeaderScan : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() /
               ("tripla_exr_scan_" + std::to_string(::getpid()) + "_" + info->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    /// A valid 2 x 2 RGB EXR with a string attribute "note" of `note` characters.
    fs::path write_valid(const std::string& note) const {
        const fs::path p = dir_ / ("valid-" + std::to_string(note.size()) + ".exr");
        write_exr(p, Image(2, 2, {"R", "G", "B"}), std::vector<ImageAttribute>{{"note", note}});
        return p;
    }
    static std::string bytes_of(const fs::path& p) {
        std::ifstream f(p, std::ios::binary);
        return {std::istreambuf_iterator<char>(f), {}};
    }
    fs::path write_bytes(const std::string& name, const std::string& bytes) const {
        const fs::path p = dir_ / name;
        std::ofstream(p, std::ios::binary) << bytes;
        return p;
    }
    /// The file with the size field of attribute `name` (of type `type`) set to `size`.
    static std::string with_size(std::string bytes, const std::string& name, const std::string& type,
                                 std::int32_t size) {
        const std::string key = name + '\0' + type + '\0';
        const std::size_t at = bytes.find(key);
        EXPECT_NE(at, std::string::npos) << name;
        const auto u = static_cast<std::uint32_t>(size);
        for (int i = 0; i < 4; ++i)
            bytes[at + key.size() + static_cast<std::size_t>(i)] = static_cast<char>((u >> (8 * i)) & 0xffu);
        return bytes;
    }
    fs::path dir_;
};

TEST_F(ExrHeaderScan, ValidFilesPass) {
    EXPECT_EQ(exr_header_overclaim(write_valid("a render"), kNoLimit), std::nullopt);
    EXPECT_EQ(exr_header_overclaim(write_valid(std::string(100000, 'x')), kNoLimit), std::nullopt);
}

TEST_F(ExrHeaderScan, AnAttributeClaimingMoreThanTheFileIsNamed) {
    const std::string valid = bytes_of(write_valid("a render"));
    // 2 GB claimed by a file of a few hundred bytes: OpenEXR 3.1 would resize a string to it.
    const fs::path p = write_bytes("claims.exr", with_size(valid, "note", "string", 0x7ff00000));
    const auto reason = exr_header_overclaim(p, kNoLimit);
    ASSERT_TRUE(reason.has_value());
    EXPECT_NE(reason->find("'note' (string) claims 2146435072 bytes"), std::string::npos) << *reason;
    // The reader refuses it with the file's name, before reading any value.
    try {
        read_exr(p);
        FAIL() << "read_exr accepted an attribute larger than the file";
    } catch (const ImageIoError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find(p.string() + ": cannot read as OpenEXR: header attribute 'note'"),
                  std::string::npos)
            << what;
    }
}

TEST_F(ExrHeaderScan, NegativeAndOneByteTooLargeSizesAreRefused) {
    const std::string valid = bytes_of(write_valid("abcd"));
    EXPECT_TRUE(exr_header_overclaim(write_bytes("neg.exr", with_size(valid, "note", "string", -1)), kNoLimit));
    // Exactly the bytes left after the size field passes; one more does not.
    const std::string key = std::string("note") + '\0' + "string" + '\0';
    const auto left = static_cast<std::int32_t>(valid.size() - (valid.find(key) + key.size() + 4));
    EXPECT_EQ(exr_header_overclaim(write_bytes("fits.exr", with_size(valid, "note", "string", left)), kNoLimit),
              std::nullopt);
    EXPECT_TRUE(exr_header_overclaim(write_bytes("over.exr", with_size(valid, "note", "string", left + 1)), kNoLimit));
}

TEST_F(ExrHeaderScan, NonExrAndTruncatedInputIsLeftToOpenExr) {
    EXPECT_EQ(exr_header_overclaim(write_bytes("text.exr", "not an image"), kNoLimit), std::nullopt);
    const std::string valid = bytes_of(write_valid("a render"));
    EXPECT_EQ(exr_header_overclaim(write_bytes("cut.exr", valid.substr(0, 20)), kNoLimit), std::nullopt);
    EXPECT_EQ(exr_header_overclaim(dir_ / "missing.exr", kNoLimit), std::nullopt);
}

}  // namespace
}  // namespace tripla
