// The loader over real files no one here wrote: the glTF 2.0 fixtures of Debian's
// assimp-testmodels package (valid files with known triangle counts, and malformed ones).
// TRIPLA_ASSIMP_MODELS overrides the location (e.g. a `dpkg -x` of the package).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "scene/gltf_load.h"

namespace tripla {
namespace {

std::filesystem::path models_dir() {
    if (const char* env = std::getenv("TRIPLA_ASSIMP_MODELS")) return env;
    return "/usr/share/assimp/models/glTF2";
}

struct Expectation {
    const char* file;
    long triangles;       // -1: the load must fail
    const char* message;  // a part of the error (or of a warning, for files that load)
};

// Triangle counts: the RAYS.md walk (instances flattened). 2CylinderEngine's 121,496 is the
// figure shared/RAYS.md quotes. The glTF-Asset-Generator PrimitiveMode files draw the same
// quad with each mode; points and lines leave no triangles, which is an empty scene.
const Expectation kModels[] = {
    {"2CylinderEngine-glTF-Binary/2CylinderEngine.glb", 121496, ""},
    {"BoxBadNormals-glTF-Binary/BoxBadNormals.glb", 12, ""},
    {"BoxTexcoords-glTF/boxTexcoords.gltf", 12, ""},
    {"BoxTextured-glTF/BoxTextured.gltf", 12, ""},
    {"BoxTextured-glTF-Binary/BoxTextured.glb", 12, ""},
    {"BoxTextured-glTF-Embedded/BoxTextured.gltf", 12, ""},
    {"BoxTextured-glTF-pbrSpecularGlossiness/BoxTextured.gltf", 12, ""},
    {"ClearCoat-glTF/ClearCoatTest.gltf", 37116, ""},
    {"cameras/Cameras.gltf", 2, ""},
    {"glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf", 12, "morph targets"},
    {"simple_skin/simple_skin.gltf", 8, "skins are not supported"},
    {"textureTransform/TextureTransformTest.gltf", 24, ""},  // KHR_texture_transform is supported
    {"issue_3269/texcoord_crash.gltf", 10, ""},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_00.gltf", -1, "no triangles"},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_04.gltf", 2, ""},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_05.gltf", 2, ""},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_06.gltf", 2, ""},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_11.gltf", 2, ""},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_12.gltf", 2, ""},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_13.gltf", 2, ""},
    {"BoxTextured-glTF-techniqueWebGL/BoxTextured.gltf", -1,
     "extensionsRequired names 'KHR_technique_webgl'"},
    {"BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb", -1, "is not finite"},
    {"IncorrectVertexArrays/Cube.gltf", -1, "is not a multiple of 3 for TRIANGLES"},
    {"IndexOutOfRange/AllIndicesOutOfRange.gltf", -1, "index 65535 out of range for 24 vertices"},
    {"IndexOutOfRange/IndexOutOfRange.gltf", -1, "index 255 out of range for 24 vertices"},
    {"MissingBin/BoxTextured.gltf", -1, "BoxTextured0.bin"},
    {"RecursiveNodes/RecursiveNodes.gltf", -1, "is reached twice"},
    {"SchemaFailures/sceneWrongType.gltf", -1, "wrong type: root.scene must be a non-negative integer"},
    {"TestNoRootNode/NoScene.gltf", -1, "the file has no scene"},
    {"TestNoRootNode/SceneWithoutNodes.gltf", -1, "no triangles"},
    // KHR_draco_mesh_compression: the same engine with the 10,409 degenerate triangles
    // (of 10,419) the Draco encoder dropped, so 11,160 fewer traced; same bounds to 0.03.
    {"draco/2CylinderEngine.gltf", 110336, ""},
    {"wrongTypes/badArray.gltf", -1, "wrong type: meshes[0].primitives must be an array"},
    {"wrongTypes/badExtension.gltf", -1, "KHR_texture_transform must be an object"},
    {"wrongTypes/badNumber.gltf", -1, "normalTexture.scale must be a number"},
    {"wrongTypes/badObject.gltf", -1, "pbrMetallicRoughness must be an object"},
    {"wrongTypes/badString.gltf", -1, "scenes[0].name must be a string"},
    {"wrongTypes/badUint.gltf", -1, "baseColorTexture"},
};

TEST(AssimpModels, LoadWithTheRightCountsOrFailCleanly) {
    const std::filesystem::path dir = models_dir();
    if (!std::filesystem::exists(dir / "2CylinderEngine-glTF-Binary"))
        GTEST_SKIP() << dir << " is missing: install Debian's assimp-testmodels";
    for (const Expectation& e : kModels) {
        const std::filesystem::path file = dir / e.file;
        SCOPED_TRACE(e.file);
        ASSERT_TRUE(std::filesystem::exists(file));
        try {
            const Scene s = load_gltf(file);
            EXPECT_EQ(static_cast<long>(s.triangles.size()), e.triangles);
            if (*e.message) {
                bool found = false;
                for (const std::string& w : s.warnings) found = found || w.find(e.message) != w.npos;
                EXPECT_TRUE(found) << "no warning containing '" << e.message << "'";
            }
        } catch (const SceneError& err) {
            const std::string m = err.what();
            EXPECT_EQ(e.triangles, -1) << m;
            EXPECT_EQ(m.rfind(file.string() + ": ", 0), 0u) << m;
            EXPECT_NE(m.find(e.message), std::string::npos) << m;
            EXPECT_EQ(m.find('\n'), std::string::npos) << m;
        }
    }
}

// Every .gltf/.glb of the package, including ones not listed above, loads or throws
// SceneError: never another exception, never a crash (ASan/UBSan in the dev preset).
TEST(AssimpModels, EveryFileLoadsOrThrowsSceneError) {
    const std::filesystem::path dir = models_dir();
    if (!std::filesystem::exists(dir))
        GTEST_SKIP() << dir << " is missing: install Debian's assimp-testmodels";
    int files = 0;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
        const std::string ext = entry.path().extension().string();
        if (ext != ".gltf" && ext != ".glb") continue;
        ++files;
        try {
            load_gltf(entry.path());
        } catch (const SceneError&) {
        }
    }
    EXPECT_GE(files, 40);  // the package ships 46 glTF 2.0 files
}

}  // namespace
}  // namespace tripla
