#include "ray_io.h"

#include <bit>
#include <fstream>
#include <stdexcept>

namespace tripla::bench {
namespace {

static_assert(std::endian::native == std::endian::little, "RAYS.md files are little-endian");

template <class T>
std::vector<T> read_records(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary | std::ios::ate);
    if (!in) throw std::runtime_error(file.string() + ": cannot open");
    const auto size = static_cast<std::size_t>(in.tellg());
    if (size % sizeof(T) != 0)
        throw std::runtime_error(file.string() + ": size " + std::to_string(size) +
                                 " is not a multiple of " + std::to_string(sizeof(T)));
    std::vector<T> out(size / sizeof(T));
    in.seekg(0);
    in.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(size));
    if (!in) throw std::runtime_error(file.string() + ": read failed");
    return out;
}

template <class T>
void write_records(const std::filesystem::path& file, const std::vector<T>& records) {
    std::ofstream out(file, std::ios::binary);
    out.write(reinterpret_cast<const char*>(records.data()),
              static_cast<std::streamsize>(records.size() * sizeof(T)));
    if (!out) throw std::runtime_error(file.string() + ": write failed");
}

}  // namespace

std::vector<Ray> read_rays(const std::filesystem::path& f) { return read_records<Ray>(f); }
void write_rays(const std::filesystem::path& f, const std::vector<Ray>& r) { write_records(f, r); }
std::vector<HitRecord> read_hits(const std::filesystem::path& f) {
    return read_records<HitRecord>(f);
}
void write_hits(const std::filesystem::path& f, const std::vector<HitRecord>& h) {
    write_records(f, h);
}
std::vector<Triangle> read_triangles(const std::filesystem::path& f) {
    return read_records<Triangle>(f);
}
void write_triangles(const std::filesystem::path& f, const std::vector<Triangle>& t) {
    write_records(f, t);
}

}  // namespace tripla::bench
