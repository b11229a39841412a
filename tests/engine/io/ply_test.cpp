#include "engine/io/ply.h"

#include <cstring>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "engine/core/error.h"

namespace sgf::io {
namespace {

std::vector<std::uint8_t> Bytes(const std::string& s) { return {s.begin(), s.end()}; }

template <typename T>
void Put(std::vector<std::uint8_t>& out, T v) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    out.insert(out.end(), p, p + sizeof(T));
}

std::vector<std::uint8_t> BinaryTriangle() {
    std::vector<std::uint8_t> b = Bytes(
        "ply\nformat binary_little_endian 1.0\ncomment test\nelement vertex 3\n"
        "property float x\nproperty float y\nproperty float z\nproperty ushort objectId\n"
        "element face 1\nproperty list uchar int vertex_indices\nend_header\n");
    const float xyz[3][3] = {{0, 0, 0}, {1, 0, 0}, {0, 2, 0.5f}};
    for (int i = 0; i < 3; ++i) {
        for (float v : xyz[i]) Put(b, v);
        Put(b, static_cast<std::uint16_t>(7 + i));
    }
    Put(b, static_cast<std::uint8_t>(3));
    for (std::int32_t i : {0, 1, 2}) Put(b, i);
    return b;
}

TEST(PlyTest, ReadsBinaryColumnsAndLists) {
    const PlyFile ply = PlyFile::Parse(BinaryTriangle(), "tri.ply");
    ASSERT_EQ(ply.elements().size(), 2u);
    EXPECT_TRUE(ply.Has("vertex", "objectId"));
    EXPECT_FALSE(ply.Has("vertex", "red"));
    EXPECT_EQ(ply.Column("vertex", "y"), (std::vector<double>{0, 0, 2}));
    EXPECT_EQ(ply.Column("vertex", "z")[2], 0.5);
    EXPECT_EQ(ply.Column("vertex", "objectId"), (std::vector<double>{7, 8, 9}));
    const auto faces = ply.ListColumn("face", "vertex_indices");
    ASSERT_EQ(faces.size(), 1u);
    EXPECT_EQ(faces[0], (std::vector<std::int64_t>{0, 1, 2}));
}

TEST(PlyTest, ReadsAscii) {
    const PlyFile ply = PlyFile::Parse(
        Bytes("ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty int label\n"
              "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
              "0.5 3\n-1.25 4\n3 0 1 1\n"),
        "a.ply");
    EXPECT_EQ(ply.Column("vertex", "x"), (std::vector<double>{0.5, -1.25}));
    EXPECT_EQ(ply.Column("vertex", "label"), (std::vector<double>{3, 4}));
    EXPECT_EQ(ply.ListColumn("face", "vertex_indices")[0], (std::vector<std::int64_t>{0, 1, 1}));
}

TEST(PlyTest, BadFilesGiveOneLineErrors) {
    auto message = [](std::vector<std::uint8_t> bytes) {
        try {
            const PlyFile ply = PlyFile::Parse(std::move(bytes), "bad.ply");
            (void)ply.Column("vertex", "x");
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_EQ(message(Bytes("hello")), "bad.ply: not a PLY file (no 'ply' magic or 'end_header')");
    std::vector<std::uint8_t> truncated = BinaryTriangle();
    truncated.resize(truncated.size() - 5);
    EXPECT_NE(message(truncated).find("truncated PLY"), std::string::npos) << message(truncated);
    EXPECT_NE(message(Bytes("ply\nformat binary_big_endian 1.0\nend_header\n"))
                  .find("unsupported PLY format 'binary_big_endian'"),
              std::string::npos);
    EXPECT_NE(
        message(Bytes("ply\nformat ascii 1.0\nelement vertex 1\nproperty float y\nend_header\n1\n"))
            .find("no property 'x'"),
        std::string::npos);
}

}  // namespace
}  // namespace sgf::io
