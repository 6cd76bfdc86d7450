#pragma once
/// A fingerprint of a scene's files, recorded in every render's EXR so that `tripla merge`
/// refuses parts of different scenes: 64-bit FNV-1a (Fowler, Noll, Vo; the offset basis
/// and prime of the 64-bit variant) of the scene file's bytes and, for a .gltf, of every
/// external file its buffers and images name (in file order, each after its URI), since
/// re-exporting a mesh may change only its .bin. Not a cryptographic hash: it tells
/// honest mistakes apart, it does not resist forgery. Thread safe.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

namespace tripla {

/// FNV-1a, 64 bits, continuing from `state` (start with fnv1a64_basis).
inline constexpr std::uint64_t fnv1a64_basis = 0xcbf29ce484222325ull;
std::uint64_t fnv1a64(std::span<const unsigned char> bytes, std::uint64_t state = fnv1a64_basis) noexcept;

/// "fnv1a64:" and 16 hex digits. Throws std::runtime_error naming the file when the scene
/// file cannot be read; a missing external file is hashed as its URI alone (the loader
/// reports it).
std::string scene_hash(const std::filesystem::path& scene_file);

}  // namespace tripla
