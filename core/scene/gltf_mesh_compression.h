#pragma once
/// The two compressed mesh encodings glTF optimisers write, decoded once, right after
/// tinygltf's parse, into plain buffers appended to the model, so that the rest of the
/// loader reads ordinary accessors and the scene stores exactly what the uncompressed file
/// would give:
/// - EXT_meshopt_compression (libmeshoptimizer): each compressed bufferView is decoded
///   (modes ATTRIBUTES, TRIANGLES, INDICES; filters NONE, OCTAHEDRAL, QUATERNION,
///   EXPONENTIAL) into a new buffer, and the view is pointed at it.
/// - KHR_draco_mesh_compression (libdraco): each compressed primitive is decoded into a new
///   buffer, its attributes in the componentType and normalization their accessors declare
///   (so KHR_mesh_quantization's rules apply to them as to any accessor) and its indices as
///   uint32, with new accessors the primitive is pointed at; the Draco point and face counts
///   and components must agree with the primitive's accessors.
/// Every decoded buffer is reserved from the load's memory budget, from the counts in the
/// extension's JSON, before it is allocated. Not a public header.
#include <tiny_gltf.h>

#include <span>
#include <string>
#include <vector>

#include "io/memory_budget.h"

namespace tripla::detail {

/// Before tinygltf parses `bytes` (a .gltf's JSON or a whole .glb): when the file uses
/// either extension, type-checks the extension objects (tinygltf would truncate a large
/// integer to int), and returns a copy of the file that tinygltf accepts: every meshopt
/// fallback buffer without a uri carries one byte of data instead of none (tinygltf refuses
/// it with "Invalid `byteLength'") and every Draco primitive's indices are moved into its
/// extension (tinygltf refuses an indices accessor without a bufferView); the .cpp says
/// more. Empty when nothing needs rewriting; the
/// copy is reserved from `budget` (the caller releases it after the parse).
std::vector<unsigned char> prepare_compressed_meshes(std::span<const unsigned char> bytes, MemoryBudget& budget);

/// Decodes every meshopt bufferView and Draco primitive of `model` in place (see above).
/// Throws SceneError naming the bufferView or primitive and the reason, except for a meshopt
/// stream that cannot be decoded in a file that does not require the extension and holds
/// the view's fallback bytes (gltfpack -cf): that view is read from its fallback, and the
/// reason is one line added to `warnings`.
void decode_compressed_meshes(tinygltf::Model& model, MemoryBudget& budget, std::vector<std::string>& warnings);

}  // namespace tripla::detail
