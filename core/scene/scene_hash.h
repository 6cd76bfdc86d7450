#pragma once
/// A fingerprint of a scene's files, recorded in every render's EXR so that `tripla merge`
/// refuses parts of different scenes: 64-bit FNV-1a (Fowler, Noll, Vo; the offset basis
/// and prime of the 64-bit variant) of exactly the bytes the loader read: the scene file,
/// then each external buffer and image (its URI, NUL, its bytes) in the order they were
/// read, since re-exporting a mesh may change only its .bin. Computed while loading
/// (Scene::content_hash), so nothing is read twice and nothing the loader did not read
/// (or refused: a FIFO, /dev/zero) is hashed. Not a cryptographic hash: it tells honest
/// mistakes apart, it does not resist forgery. Thread safe.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

namespace tripla {

struct Scene;

/// FNV-1a, 64 bits, continuing from `state` (start with fnv1a64_basis).
inline constexpr std::uint64_t fnv1a64_basis = 0xcbf29ce484222325ull;
std::uint64_t fnv1a64(std::span<const unsigned char> bytes, std::uint64_t state = fnv1a64_basis) noexcept;

/// "fnv1a64:" and 16 hex digits of scene.content_hash.
std::string scene_hash(const Scene& scene);

/// Loads `scene_file` (scene/gltf_load.h) and gives its hash. Throws SceneError (a
/// std::runtime_error) naming the file when it does not load.
std::string scene_hash(const std::filesystem::path& scene_file);

}  // namespace tripla
