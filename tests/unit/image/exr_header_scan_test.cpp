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

TEST_F(ExrHeaderScan, AttributesOverTheBudgetAreRefusedNamingIt) {
    const fs::path p = write_valid(std::string(100000, 'x'));
    EXPECT_EQ(exr_header_overclaim(p, 1 << 20), std::nullopt);
    const auto reason = exr_header_overclaim(p, 50000);
    ASSERT_TRUE(reason.has_value());
    EXPECT_NE(reason->find("header attribute 'note' (string) claims 98 KiB, bringing what the header "
                           "makes OpenEXR allocate to"),
              std::string::npos)
        << *reason;
    EXPECT_NE(reason->find("over the memory limit of 49 KiB (--max-memory)"), std::string::npos) << *reason;
}

TEST_F(ExrHeaderScan, OffsetTablesLargerThanTheFileAreRefused) {
    std::string bytes = bytes_of(write_valid("a render"));
    // dataWindow (0, 0) - (1, 2^30 + 1): 2^26 + 1 chunks of 16 ZIP lines, a 512 MiB offset table.
    const std::string key = std::string("dataWindow") + '\0' + "box2i" + '\0';
    const std::size_t at = bytes.find(key);
    ASSERT_NE(at, std::string::npos);
    const std::size_t y_max = at + key.size() + 4 + 12;
    bytes[y_max + 3] = 0x40;
    const auto reason = exr_header_overclaim(write_bytes("tall.exr", bytes), kNoLimit);
    ASSERT_TRUE(reason.has_value());
    EXPECT_NE(reason->find("header attribute 'dataWindow' gives offset tables of 67108865 chunks (536870920 "
                           "bytes), but only"),
              std::string::npos)
        << *reason;
}

TEST_F(ExrHeaderScan, ClaimsInsideStringVectorsAndPreviewsAreRefused) {
    const std::string valid = bytes_of(write_valid("a render"));
    const auto with_attribute = [&](const std::string& name, const std::string& type, const std::string& value) {
        const auto size = static_cast<std::uint32_t>(value.size());
        std::string attribute = name + '\0' + type + '\0';
        for (int i = 0; i < 4; ++i) attribute.push_back(static_cast<char>((size >> (8 * i)) & 0xffu));
        return valid.substr(0, 8) + attribute + value + valid.substr(8);
    };
    // One element of 3 bytes passes; one claiming 2^31 - 1 bytes in a 12-byte value does not.
    EXPECT_EQ(exr_header_overclaim(write_bytes("sv.exr", with_attribute("names", "stringvector",
                                                                        std::string("\3\0\0\0abc", 7))),
                                   kNoLimit),
              std::nullopt);
    const auto sv = exr_header_overclaim(
        write_bytes("sv-claims.exr",
                    with_attribute("names", "stringvector", std::string("\xff\xff\xff\x7f" "abcdefgh", 12))),
        kNoLimit);
    ASSERT_TRUE(sv.has_value());
    EXPECT_NE(sv->find("'names' (stringvector) has an element claiming 2147483647 bytes"), std::string::npos) << *sv;
    // A 65535 x 65535 preview (16 GiB of RGBA8) in 8 bytes.
    const auto preview = exr_header_overclaim(
        write_bytes("preview.exr", with_attribute("preview", "preview", std::string("\xff\xff\0\0\xff\xff\0\0", 8))),
        kNoLimit);
    ASSERT_TRUE(preview.has_value());
    EXPECT_NE(preview->find("'preview' (preview) claims 65535 x 65535 pixels"), std::string::npos) << *preview;
}

TEST_F(ExrHeaderScan, ValuesEndWhereOpenExrStopsReadingThemNotAtTheirDeclaredSize) {
    // OpenEXR reads a channel list up to its empty name: an attribute after it is read even
    // when the list's declared size reaches past it (tripla_fuzz_exr's finding, input
    // tests/fuzz/corpus/exr/opaque_claims_808mb_after_chlist.exr).
    std::string bytes = bytes_of(write_valid("a render"));
    const std::string key = std::string("channels") + '\0' + "chlist" + '\0';
    const std::size_t at = bytes.find(key);
    ASSERT_NE(at, std::string::npos);
    const std::size_t size_at = at + key.size();
    std::uint32_t list = 0;
    for (int i = 0; i < 4; ++i)
        list |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[size_at + static_cast<std::size_t>(i)]))
                << (8 * i);
    std::string hidden = std::string("x") + '\0' + "opaquetype" + '\0';
    for (const std::uint32_t v : {808583168u})
        for (int i = 0; i < 4; ++i) hidden.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
    bytes.insert(size_at + 4 + list, hidden);
    const std::string grown = with_size(bytes, "channels", "chlist", static_cast<std::int32_t>(list + hidden.size()));
    const auto reason = exr_header_overclaim(write_bytes("hidden.exr", grown), kNoLimit);
    ASSERT_TRUE(reason.has_value());
    EXPECT_NE(reason->find("header attribute 'x' (opaquetype) claims 808583168 bytes"), std::string::npos) << *reason;
}

TEST_F(ExrHeaderScan, TileBuffersAreCountedWithoutADataWindow) {
    // A tiled file without dataWindow (OpenEXR's default header gives 64 x 64) whose tiles are
    // 16121864 x 8 half RGB pixels: OpenEXR allocates one tile's buffer, 774 MB, on opening
    // it (tripla_fuzz_exr's finding, input tests/fuzz/corpus/exr/tile_buffer_774mb.exr).
    std::string bytes = bytes_of(write_valid("a render"));
    const std::size_t window = bytes.find(std::string("dataWindow") + '\0');
    ASSERT_NE(window, std::string::npos);
    bytes[window + 9] = 'X';
    bytes[5] = static_cast<char>(bytes[5] | 0x02);  // the single-part tiled flag, 0x200
    std::string tiles = std::string("tiles") + '\0' + "tiledesc" + '\0' + std::string("\x09\0\0\0", 4);
    tiles += std::string("\x08\0\xf6\0\x08\0\0\0\0", 9);
    bytes.insert(8, tiles);
    bytes += std::string(64, '\0');  // room for the default window's 8 tile offsets
    const fs::path p = write_bytes("tiles.exr", bytes);
    const auto reason = exr_header_overclaim(p, std::uint64_t{64} << 20);
    ASSERT_TRUE(reason.has_value());
    EXPECT_NE(reason->find("header attributes 'tiles' and 'channels' give chunks of"), std::string::npos) << *reason;
    EXPECT_EQ(exr_header_overclaim(p, kNoLimit), std::nullopt);
}

TEST_F(ExrHeaderScan, LineBuffersHoldAWholeChunkEvenInAShorterImage) {
    // A data window 2^20 + 1 wide and 1 high, ZIP (16 lines per chunk): OpenEXR's buffers
    // hold 16 lines of it, 192 MiB for RGB floats, though the image has one (tripla_fuzz_exr's
    // finding, input tests/fuzz/corpus/exr/line_buffers_482mb.exr: PIZ, 327692 x 1).
    std::string bytes = bytes_of(write_valid("a render"));
    const std::string key = std::string("dataWindow") + '\0' + "box2i" + '\0';
    const std::size_t at = bytes.find(key);
    ASSERT_NE(at, std::string::npos);
    const std::size_t box = at + key.size() + 4;
    const std::string wide("\0\0\0\0\0\0\0\0\0\0\x10\0\0\0\0\0", 16);  // (0, 0) - (2^20, 0)
    bytes.replace(box, 16, wide);
    const fs::path p = write_bytes("wide.exr", bytes);
    const auto reason = exr_header_overclaim(p, std::uint64_t{64} << 20);
    ASSERT_TRUE(reason.has_value());
    EXPECT_NE(reason->find("header attributes 'dataWindow' and 'channels' give chunks of 192 MiB to decode"),
              std::string::npos)
        << *reason;
}

}  // namespace
}  // namespace tripla
