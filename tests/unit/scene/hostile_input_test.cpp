// The loader's defences against hostile input: nesting depth, file types and
// sizes, the memory budget, one decode per image, GLB version, float overflow, degenerate
// camera transforms, and one-line messages. The command-line side of the same cases is
// tests/app/hostile_input_test.sh.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "gltf_test_util.h"
#include "image/exr_io.h"
#include "scene/gltf_json_check.h"
#include "io/memory_budget.h"
#include "io/message_text.h"
#include "io/regular_file.h"

namespace tripla {
namespace {

using test::kSquare;
using test::TestGltf;

struct ScratchDir {
    std::filesystem::path path;
    ScratchDir() {
        path = std::filesystem::temp_directory_path() /
               ("tripla-hostile-test-" + std::to_string(getpid()) + "-" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
        std::filesystem::create_directories(path);
    }
    ~ScratchDir() { std::filesystem::remove_all(path); }
};

std::string message_of(const TestGltf& g, const LoadOptions& options = {}) {
    try {
        g.load(options);
    } catch (const SceneError& e) {
        return e.what();
    }
    return "";
}

TestGltf square() {
    TestGltf g;
    g.root({{"mesh", g.mesh_of(kSquare, {0, 1, 2, 0, 2, 3})}});
    return g;
}

// A text of `depth` nested arrays (nlohmann would recurse to build it as a value).
std::string nested(int depth) { return std::string(static_cast<std::size_t>(depth), '[') + std::string(static_cast<std::size_t>(depth), ']'); }

std::string with_extras(const TestGltf& g, const std::string& extras) {
    std::string t = g.text();
    t.pop_back();  // the closing brace of the document
    return t + ",\"extras\":" + extras + "}";
}

Scene load_text(const std::string& t, const LoadOptions& options = {}) {
    return load_gltf_from_memory({reinterpret_cast<const unsigned char*>(t.data()), t.size()}, "t.gltf", ".", options);
}

TEST(GltfLoad, DeepJsonIsRefusedBeforeParsing) {
    const TestGltf g = square();
    // 20,000 levels crash tinygltf (a stack overflow); the check must catch them, and any
    // depth above the limit, but let the limit itself through.
    for (const int depth : {detail::kMaxJsonDepth + 1, 20000, 200000}) {
        try {
            load_text(with_extras(g, nested(depth)));
            ADD_FAILURE() << "depth " << depth << " loaded";
        } catch (const SceneError& e) {
            EXPECT_NE(std::string(e.what()).find("deeper than 512 levels"), std::string::npos) << e.what();
        }
    }
    // The document itself is one level: extras at kMaxJsonDepth - 1 reach exactly the limit.
    EXPECT_NO_THROW(load_text(with_extras(g, nested(detail::kMaxJsonDepth - 1))));
    // Brackets inside strings do not count.
    EXPECT_NO_THROW(load_text(with_extras(g, "\"" + std::string(100000, '[') + "\"")));
}

TEST(GltfLoad, GlbVersionOneIsRefused) {
    const std::string square_json = square().text();
    const auto glb = [&](std::uint32_t version) {
        std::string padded = square_json;
        while (padded.size() % 4) padded.push_back(' ');
        std::vector<unsigned char> b(12 + 8 + padded.size());
        const std::uint32_t header[5] = {0x46546C67u, version, static_cast<std::uint32_t>(b.size()),
                                         static_cast<std::uint32_t>(padded.size()), 0x4E4F534Au};
        std::memcpy(b.data(), header, sizeof header);
        std::memcpy(b.data() + 20, padded.data(), padded.size());
        return b;
    };
    EXPECT_NO_THROW(load_gltf_from_memory(glb(2), "v2.glb", "."));
    for (const std::uint32_t version : {0u, 1u, 3u}) {
        try {
            load_gltf_from_memory(glb(version), "v.glb", ".");
            ADD_FAILURE() << "GLB version " << version << " loaded";
        } catch (const SceneError& e) {
            EXPECT_NE(std::string(e.what()).find("GLB version " + std::to_string(version) +
                                                 ": glTF 2.0 requires GLB version 2"),
                      std::string::npos)
                << e.what();
        }
    }
}

TEST(RegularFile, RefusesDevicesFifosAndDirectories) {
    ScratchDir dir;
    std::vector<unsigned char> bytes;
    std::string why;
    EXPECT_FALSE(try_read_regular_file("/dev/zero", 1 << 20, bytes, why));
    EXPECT_EQ(why, "is not a regular file (it is a character device)");
    EXPECT_FALSE(try_read_regular_file(dir.path, 1 << 20, bytes, why));
    EXPECT_EQ(why, "is a directory");
    const std::filesystem::path fifo = dir.path / "fifo";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    EXPECT_FALSE(try_read_regular_file(fifo, 1 << 20, bytes, why));  // and does not block
    EXPECT_EQ(why, "is not a regular file (it is a FIFO)");
    std::filesystem::create_symlink("/dev/urandom", dir.path / "random.bin");
    EXPECT_FALSE(try_read_regular_file(dir.path / "random.bin", 1 << 20, bytes, why));
    EXPECT_EQ(why, "is not a regular file (it is a character device)");
    EXPECT_TRUE(bytes.empty());
}

TEST(RegularFile, ReadsUpToTheLimitAndNoFurther) {
    ScratchDir dir;
    const std::filesystem::path file = dir.path / "f.bin";
    std::ofstream(file, std::ios::binary) << std::string(1000, 'x');
    std::vector<unsigned char> bytes;
    std::string why;
    ASSERT_TRUE(try_read_regular_file(file, 1000, bytes, why)) << why;
    EXPECT_EQ(bytes.size(), 1000u);
    EXPECT_FALSE(try_read_regular_file(file, 999, bytes, why));
    EXPECT_EQ(why, "is 1000 bytes, over the limit of 999");
    EXPECT_THROW(read_regular_file(dir.path / "missing", 10), SceneError);
}

TEST(GltfLoad, ExternalFilesMustBeRegularAndRelative) {
    ScratchDir dir;
    std::filesystem::create_symlink("/dev/zero", dir.path / "zero.bin");
    std::filesystem::create_directory(dir.path / "dir.bin");
    const auto load_with_uri = [&](const std::string& uri) {
        TestGltf g = square();
        nlohmann::json d = nlohmann::json::parse(g.text());
        d["buffers"][0]["uri"] = uri;
        std::ofstream(dir.path / "s.gltf") << d.dump();
        try {
            load_gltf(dir.path / "s.gltf");
        } catch (const SceneError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_NE(load_with_uri("zero.bin").find("zero.bin : is not a regular file (it is a character device)"),
              std::string::npos);
    EXPECT_NE(load_with_uri("dir.bin").find("dir.bin : is a directory"), std::string::npos);
    EXPECT_NE(load_with_uri("/etc/passwd").find("buffers[0].uri '/etc/passwd': absolute paths are refused"),
              std::string::npos);
}

// A scene in dir/scene/ whose buffer has the given uri; bin.bin holds its bytes wherever the
// test puts it. Returns the load's message, or "" when it loads.
struct FolderScene {
    ScratchDir dir;
    TestGltf g = square();
    std::filesystem::path scene_dir = dir.path / "scene";
    FolderScene() { std::filesystem::create_directories(scene_dir); }
    void put_bin(const std::filesystem::path& path) const {
        std::filesystem::create_directories(path.parent_path());
        std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(g.bin.data()),
                                                    static_cast<std::streamsize>(g.bin.size()));
    }
    std::string load_with_uri(const std::string& uri, Scene* out = nullptr) const {
        nlohmann::json d = nlohmann::json::parse(g.text());
        d["buffers"][0]["uri"] = uri;
        std::ofstream(scene_dir / "s.gltf") << d.dump();
        try {
            Scene s = load_gltf(scene_dir / "s.gltf");
            if (out) *out = std::move(s);
        } catch (const SceneError& e) {
            return e.what();
        }
        return "";
    }
};

TEST(GltfLoad, ExternalFilesStayInsideTheScenesFolder) {
    FolderScene f;
    f.put_bin(f.dir.path / "outside.bin");
    f.put_bin(f.scene_dir / "sub" / "in side.bin");
    const auto refused = [&](const std::string& uri, const std::string& shown) {
        const std::string m = f.load_with_uri(uri);
        EXPECT_NE(m.find("uri '" + shown + "' leads outside the scene's folder; refused"), std::string::npos)
            << uri << ": " << m;
    };
    refused("../outside.bin", "../outside.bin");
    refused("sub/../../outside.bin", "sub/../../outside.bin");
    refused("..%2Foutside.bin", "../outside.bin");  // decoded by tinygltf before any check
    refused("%2E%2E/outside.bin", "../outside.bin");
    refused("%2Fetc%2Fpasswd", "/etc/passwd");
    refused("../missing.bin", "../missing.bin");  // refused whether or not it exists
    EXPECT_NE(f.load_with_uri("sub%2Fin side.bin%00.png").find("holds a NUL byte; refused"), std::string::npos);
    // Percent-encoded names inside the folder load (glTF 2.0: URIs per RFC 3986).
    EXPECT_EQ(f.load_with_uri("sub/in%20side.bin"), "");
    EXPECT_EQ(f.load_with_uri("sub/../sub/in%20side.bin"), "");
    // A symlink inside the folder is followed only if it resolves inside it.
    std::filesystem::create_symlink(f.dir.path / "outside.bin", f.scene_dir / "out_link.bin");
    std::filesystem::create_symlink("sub/in side.bin", f.scene_dir / "in_link.bin");
    const std::string m = f.load_with_uri("out_link.bin");
    EXPECT_NE(m.find("uri 'out_link.bin' resolves to " +
                     std::filesystem::canonical(f.dir.path / "outside.bin").string() + ", outside the scene's folder"),
              std::string::npos)
        << m;
    EXPECT_EQ(f.load_with_uri("in_link.bin"), "");
}

TEST(GltfLoad, RecordsEveryFileItReads) {
    FolderScene f;
    f.put_bin(f.scene_dir / "real.bin");
    std::filesystem::create_symlink("real.bin", f.scene_dir / "link.bin");
    Scene s;
    ASSERT_EQ(f.load_with_uri("link.bin", &s), "");
    ASSERT_EQ(s.input_files.size(), 2u);
    struct stat scene_st {}, bin_st {};
    ASSERT_EQ(::stat((f.scene_dir / "s.gltf").c_str(), &scene_st), 0);
    ASSERT_EQ(::stat((f.scene_dir / "real.bin").c_str(), &bin_st), 0);
    EXPECT_EQ(s.input_files[0].role, SceneInputFile::Role::scene);
    EXPECT_EQ(s.input_files[0].inode, static_cast<std::uint64_t>(scene_st.st_ino));
    EXPECT_EQ(s.input_files[1].role, SceneInputFile::Role::buffer);
    EXPECT_EQ(s.input_files[1].name, "link.bin");
    // The symlink's target, not the link: an output onto real.bin is an output onto the input.
    EXPECT_EQ(s.input_files[1].device, static_cast<std::uint64_t>(bin_st.st_dev));
    EXPECT_EQ(s.input_files[1].inode, static_cast<std::uint64_t>(bin_st.st_ino));
    // Data URIs are no files.
    EXPECT_EQ(square().load().input_files.size(), 0u);
}

TEST(MemoryBudget, ParsesSizesWithBinarySuffixes) {
    std::uint64_t b = 0;
    EXPECT_TRUE(parse_byte_size("100", b));
    EXPECT_EQ(b, 100u);
    EXPECT_TRUE(parse_byte_size("512M", b));
    EXPECT_EQ(b, 512ull << 20);
    EXPECT_TRUE(parse_byte_size("8GiB", b));
    EXPECT_EQ(b, 8ull << 30);
    EXPECT_TRUE(parse_byte_size("2kB", b));
    EXPECT_EQ(b, 2048u);
    for (const char* bad : {"", "0", "G", "1.5G", "-1", "4X", "99999999999999999999", "16777216T"})
        EXPECT_FALSE(parse_byte_size(bad, b)) << bad;
    EXPECT_EQ(format_bytes(3ull << 30), "3.00 GiB");
    EXPECT_GT(default_memory_limit(), 0u);
}

TEST(MemoryBudget, RefusesPastTheLimitNamingTheEstimate) {
    MemoryBudget budget(1000);
    budget.reserve(600, "a");
    try {
        budget.reserve(500, "texture 3");
        FAIL() << "reserved past the limit";
    } catch (const MemoryBudgetError& e) {
        EXPECT_STREQ(e.what(), "texture 3 needs an estimated 500 B, bringing the total to 1.07 KiB, over the "
                               "memory limit of 1000 B (--max-memory)");
    }
    EXPECT_EQ(budget.used(), 600u);
    budget.release(600);
    EXPECT_NO_THROW(budget.reserve(1000, "b"));
    EXPECT_THROW(budget.reserve(~std::uint64_t{0}, "overflow"), MemoryBudgetError);
}

TEST(GltfLoad, CountWithoutBufferViewIsEstimatedBeforeAllocating) {
    TestGltf g;
    g.doc["accessors"].push_back({{"componentType", 5126}, {"count", 30000000}, {"type", "VEC3"}});
    g.root({{"mesh", g.mesh(0)}});
    LoadOptions o;
    o.max_memory_bytes = std::uint64_t{1} << 30;
    const std::string m = message_of(g, o);
    EXPECT_NE(m.find("(10000000 triangles, instance 1) needs an estimated"), std::string::npos) << m;
    EXPECT_NE(m.find("over the memory limit of 1.00 GiB"), std::string::npos) << m;
}

TEST(GltfLoad, InstancesAreCountedInTheEstimate) {
    TestGltf g;
    const int mesh = g.mesh_of(kSquare, {0, 1, 2, 0, 2, 3});
    for (int i = 0; i < 100; ++i) g.root({{"mesh", mesh}, {"translation", {0, 0, i}}});
    const Scene one_budget = g.load();
    LoadOptions o;
    // Room for fewer than 100 instances of two triangles (the parsed JSON, tinygltf's model
    // and the walk take most of the estimate, reserved first): the copies must stop with the
    // count.
    o.max_memory_bytes = one_budget.estimated_bytes - 1;
    const std::string m = message_of(g, o);
    EXPECT_NE(m.find("(2 triangles, instance "), std::string::npos) << m;
    EXPECT_NE(m.find("over the memory limit"), std::string::npos) << m;
}

std::vector<unsigned char> grey_png(int side) {
    Image img(side, side, {"R", "G", "B"});
    for (float& v : img.pixels) v = 0.5f;
    return encode_png_preview("grey.png", img);
}

TEST(GltfLoad, AnImageSharedByFourTexturesIsDecodedOnce) {
    TestGltf g = square();
    const std::vector<unsigned char> png = grey_png(64);
    const int view = g.view(png.data(), png.size());
    g.doc["images"] = {{{"bufferView", view}, {"mimeType", "image/png"}}};
    g.doc["textures"] = nlohmann::json::array();
    g.doc["materials"] = nlohmann::json::array();
    for (int i = 0; i < 4; ++i) {
        g.doc["textures"].push_back({{"source", 0}});
        g.doc["materials"].push_back({{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", i}}}}}});
    }
    g.doc["meshes"][0]["primitives"][0]["material"] = 3;
    const Scene s = g.load();
    ASSERT_EQ(s.textures.size(), 1u);
    for (const Material& m : s.materials) {
        if (m.name != "default") {
            EXPECT_EQ(m.base_color_texture, 0);
        }
    }
    // The estimate's peak holds the texels once (64² RGBA floats, plus the decoder's RGB
    // floats), and a limit of exactly that peak loads again.
    EXPECT_GE(s.estimated_bytes, 64u * 64u * (16u + 12u));
    EXPECT_LT(s.estimated_bytes, 2u * 64u * 64u * (16u + 12u) + s.estimated_bytes / 2);
    LoadOptions o;
    o.max_memory_bytes = s.estimated_bytes;
    EXPECT_NO_THROW(g.load(o));
}

TEST(GltfLoad, TextureOverTheBudgetIsAnErrorNotAWarning) {
    TestGltf g = square();
    const std::vector<unsigned char> png = grey_png(256);
    const int view = g.view(png.data(), png.size());
    g.doc["images"] = {{{"bufferView", view}, {"mimeType", "image/png"}}};
    g.doc["textures"] = {{{"source", 0}}};
    g.doc["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
    g.doc["meshes"][0]["primitives"][0]["material"] = 0;
    LoadOptions o;
    o.max_memory_bytes = 256 * 256 * 16;  // the texels alone, without the decoder's buffer
    const std::string m = message_of(g, o);
    EXPECT_NE(m.find("image 0 (256 x 256 texels) needs an estimated"), std::string::npos) << m;
}

TEST(GltfLoad, ValuesThatOverflowFloatNameTheField) {
    {
        TestGltf g = square();
        g.doc["extensionsUsed"] = {"KHR_lights_punctual"};
        g.doc["extensions"] = {{"KHR_lights_punctual", {{"lights", {{{"type", "point"}, {"intensity", 1e300}}}}}}};
        g.root({{"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
        EXPECT_NE(message_of(g).find("light 0 intensity 1e+300 does not fit in a float"), std::string::npos)
            << message_of(g);
        g.doc["extensions"]["KHR_lights_punctual"]["lights"][0]["intensity"] = 6.83e32;  // 1e30 W/sr
        g.doc["extensions"]["KHR_lights_punctual"]["lights"][0]["color"] = {1e10, 1, 1};
        EXPECT_NE(message_of(g).find("light 0: color x intensity (1e+10 x 1e+30 W/sr) overflows float"), std::string::npos)
            << message_of(g);
    }
    TestGltf g = square();
    g.doc["extensionsUsed"] = {"KHR_materials_emissive_strength"};
    g.doc["materials"] = {{{"emissiveFactor", {1, 1, 1}},
                           {"extensions", {{"KHR_materials_emissive_strength", {{"emissiveStrength", 1e300}}}}}}};
    g.doc["meshes"][0]["primitives"][0]["material"] = 0;
    EXPECT_NE(message_of(g).find("material 0 emissiveStrength 1e+300 does not fit in a float"), std::string::npos)
        << message_of(g);
    g.doc["materials"][0]["emissiveFactor"] = {1e38, 0, 0};
    g.doc["materials"][0]["extensions"]["KHR_materials_emissive_strength"]["emissiveStrength"] = 17;
    EXPECT_NE(message_of(g).find("material 0: emissiveFactor x emissiveStrength (1e+38 x 17) overflows float"),
              std::string::npos)
        << message_of(g);
}

TEST(GltfLoad, DegenerateCameraTransformNamesTheNode) {
    const auto camera_error = [](nlohmann::json node) {
        TestGltf g = square();
        g.doc["cameras"] = {{{"type", "perspective"}, {"perspective", {{"yfov", 0.7}, {"znear", 0.01}}}}};
        node["camera"] = 0;
        g.root(node);
        return message_of(g);
    };
    EXPECT_EQ(camera_error({{"translation", {0, 0, 5}}}), "");
    EXPECT_NE(camera_error({{"scale", {0, 0, 0}}}).find("node 1: the camera's world transform is degenerate"),
              std::string::npos);
    EXPECT_NE(camera_error({{"scale", {1, 1, 0}}}).find("node 1: the camera's world transform is degenerate"),
              std::string::npos);
    EXPECT_NE(camera_error({{"matrix", std::vector<double>(16, 0.0)}}).find("node 1: the camera's world transform"),
              std::string::npos);
    EXPECT_NE(camera_error({{"translation", {1e300, 0, 0}}}).find("its position 1e+300 does not fit in a float"),
              std::string::npos);
    EXPECT_NE(camera_error({{"rotation", {0, 0, 0, 0}}}).find("node 1: rotation [0, 0, 0, 0] is not a unit quaternion"),
              std::string::npos);
}

TEST(GltfLoad, AspectRatioZeroIsRefused) {
    TestGltf g = square();
    g.doc["cameras"] = {{{"type", "perspective"}, {"perspective", {{"yfov", 0.7}, {"znear", 0.01}, {"aspectRatio", 0}}}}};
    g.root({{"camera", 0}});
    EXPECT_NE(message_of(g).find("cameras[0].perspective.aspectRatio 0 must be > 0"), std::string::npos) << message_of(g);
}

TEST(GltfLoad, SparseCountBeyondIntIsNamed) {
    TestGltf g = square();
    g.doc["accessors"][0]["sparse"] = {{"count", 2147483648ull},
                                       {"indices", {{"bufferView", 0}, {"componentType", 5125}}},
                                       {"values", {{"bufferView", 0}}}};
    EXPECT_NE(message_of(g).find("accessors[0].sparse.count 2147483648 is outside [1, 2147483647]"),
              std::string::npos)
        << message_of(g);
}

TEST(OneLine, EscapesBinaryAndCutsLongText) {
    EXPECT_EQ(one_line("ok \x89PNG\n", 100), "ok \\x89PNG\\x0a");
    EXPECT_EQ(one_line(std::string(1000, 'a'), 10), "aaaaaaaaaa... (990 more bytes)");
    EXPECT_EQ(one_line("read: '" + std::string(1000, 'b') + "' at 3", 100, 4), "read: 'bbbb...' at 3");
    EXPECT_EQ(one_line("read: '" + std::string(1000, 'b'), 100, 4), "read: 'bbbb...");
    const std::string apostrophe = "node 8: the camera's world transform is degenerate: " + std::string(80, 'c');
    EXPECT_EQ(one_line(apostrophe, 200, 4), apostrophe);
}

TEST(OneLine, PrintableEscapesControlBytesOfNames) {
    EXPECT_EQ(printable("cam\n\x1b[31mred"), "cam\\x0a\\x1b[31mred");
    EXPECT_EQ(printable("it's 'quoted' " + std::string(100, 'q') + "'"), "it's 'quoted' " + std::string(100, 'q') + "'");
    EXPECT_EQ(printable(std::string(200, 'n'), 10), "nnnnnnnnnn... (190 more bytes)");
    EXPECT_EQ(printable("K\xc3\xa4se"), "K\\xc3\\xa4se");
}

TEST(GltfLoad, ParserMessagesStayShortAndPrintable) {
    // A truncated document whose last token is a 2 MB string: the parser quotes it.
    TestGltf g = square();
    std::string t = g.text();
    t = t.substr(0, t.size() - 1) + ",\"extras\":\"" + std::string(2000000, 'A');
    try {
        load_text(t);
        FAIL() << "loaded";
    } catch (const SceneError& e) {
        EXPECT_LT(std::strlen(e.what()), 300u) << e.what();
    }
    const std::vector<unsigned char> png = grey_png(4);
    try {
        load_gltf_from_memory(png, "not.gltf", ".");
        FAIL() << "loaded";
    } catch (const SceneError& e) {
        const std::string m = e.what();
        for (const char c : m) EXPECT_TRUE(c >= 0x20 && c < 0x7f) << "byte " << static_cast<int>(c) << " in " << m;
        EXPECT_NE(m.find("invalid JSON"), std::string::npos) << m;
    }
}

TEST(GltfLoad, ContentHashCoversWhatWasRead) {
    ScratchDir dir;
    TestGltf g = square();
    nlohmann::json d = nlohmann::json::parse(g.text());
    d["buffers"][0]["uri"] = "mesh.bin";  // the data URI's bytes, as a file
    std::vector<unsigned char> bin = g.bin;
    const auto write_bin = [&] { std::ofstream(dir.path / "mesh.bin", std::ios::binary).write(reinterpret_cast<const char*>(bin.data()), static_cast<std::streamsize>(bin.size())); };
    write_bin();
    // An image nobody uses, on /dev/zero: refused with a warning, never read to the end.
    std::filesystem::create_symlink("/dev/zero", dir.path / "zero.png");
    d["images"] = {{{"uri", "zero.png"}}};
    std::ofstream(dir.path / "s.gltf") << d.dump();
    const Scene a = load_gltf(dir.path / "s.gltf");
    EXPECT_EQ(load_gltf(dir.path / "s.gltf").content_hash, a.content_hash);
    bin[0] ^= 1;  // the first position's x: 0 becomes the smallest denormal, still finite
    write_bin();
    EXPECT_NE(load_gltf(dir.path / "s.gltf").content_hash, a.content_hash);
}

}  // namespace
}  // namespace tripla
