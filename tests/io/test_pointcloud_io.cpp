#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <random>

#include "poiplan/error.hpp"
#include "poiplan/io/pointcloud_io.hpp"
#include "test_support.hpp"

using namespace poiplan;
using namespace poiplan::io;
namespace fs = std::filesystem;

namespace {

/// A fresh folder per test process, removed at the end of the test.
class PointCloudIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("poiplan_pcio_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string write(const std::string& name, const std::string& bytes) const {
    std::ofstream(path(name), std::ios::binary) << bytes;
    return path(name);
  }
  fs::path dir_;
};

/// Points exactly representable as float32, so a round trip must be exact.
PointList floatPoints(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-50.f, 50.f);
  PointList out;
  for (std::size_t i = 0; i < n; ++i) out.emplace_back(u(rng), u(rng), u(rng));
  // Add a repetitive block (lattice) so the LZF coder finds back references.
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) out.emplace_back(0.5f + 0.1f * float(i), -2.0f, 0.05f * float(j));
  return out;
}

template <class T>
void put(std::string& s, T v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof v);
}

/// An LZF stream of literal runs only: valid LZF from a different encoder than ours.
std::string literalLzf(const std::string& raw) {
  std::string out;
  for (std::size_t i = 0; i < raw.size(); i += 32) {
    const std::size_t n = std::min<std::size_t>(32, raw.size() - i);
    out += static_cast<char>(n - 1);
    out += raw.substr(i, n);
  }
  return out;
}

const char* kHeaderXyz =
    "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";

/// Expects FileError whose one-line message names the file and contains `needle`.
void expectFileError(const std::string& file, const std::string& needle) {
  try {
    (void)readPointCloud(file);
    ADD_FAILURE() << "no error for " << file;
  } catch (const FileError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(file), std::string::npos) << msg;
    EXPECT_NE(msg.find(needle), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line: " << msg;
  }
}

}  // namespace

TEST_F(PointCloudIo, RoundTripsEveryEncodingExactly) {
  const PointList points = floatPoints(3000, 5);
  const struct {
    const char* name;
    std::function<void(const std::string&)> write;
    const char* format;
  } cases[] = {
      {"a.pcd", [&](const std::string& p) { writePcd(p, points, PcdEncoding::kAscii); }, "pcd ascii"},
      {"b.pcd", [&](const std::string& p) { writePcd(p, points, PcdEncoding::kBinary); }, "pcd binary"},
      {"c.pcd", [&](const std::string& p) { writePcd(p, points, PcdEncoding::kBinaryCompressed); },
       "pcd binary_compressed"},
      {"a.ply", [&](const std::string& p) { writePly(p, points, PlyEncoding::kAscii); }, "ply ascii"},
      {"b.ply", [&](const std::string& p) { writePly(p, points, PlyEncoding::kBinaryLittleEndian); },
       "ply binary_little_endian"},
  };
  for (const auto& c : cases) {
    c.write(path(c.name));
    const PointCloudFile r = readPointCloud(path(c.name));
    EXPECT_EQ(r.format, c.format);
    EXPECT_EQ(r.dropped_non_finite, 0u);
    ASSERT_EQ(r.points.size(), points.size()) << c.name;
    for (std::size_t i = 0; i < points.size(); ++i)
      ASSERT_EQ(r.points[i], points[i]) << c.name << " point " << i;
  }
  // The compressor really compresses the repetitive block.
  EXPECT_LT(fs::file_size(path("c.pcd")), fs::file_size(path("b.pcd")));
  // No temporary files are left beside the outputs.
  for (const auto& entry : fs::directory_iterator(dir_))
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << entry.path();
}

TEST_F(PointCloudIo, CompressedRoundTripOfHighlyRepetitiveAndEmptyClouds) {
  PointList same(5000, Vec3(1.5, -2.25, 0.125));  // long back references (length 264)
  writePcd(path("same.pcd"), same, PcdEncoding::kBinaryCompressed);
  EXPECT_EQ(readPcd(path("same.pcd")).points, same);
  EXPECT_LT(fs::file_size(path("same.pcd")), 5000u);
  writePcd(path("none.pcd"), {}, PcdEncoding::kBinaryCompressed);
  EXPECT_TRUE(readPcd(path("none.pcd")).points.empty());
  writePcd(path("none_bin.pcd"), {});
  EXPECT_TRUE(readPcd(path("none_bin.pcd")).points.empty());
}

TEST_F(PointCloudIo, SkipsExtraFieldsOfAnyLayout) {
  // Fields: rgb (U4), x (F8), normal (F4 x3), y (F4), pad (I1 x 3), z (F8).
  const std::string header =
      "VERSION 0.7\nFIELDS rgb x normal y _ z\nSIZE 4 8 4 4 1 8\nTYPE U F F F I F\n"
      "COUNT 1 1 3 1 3 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\n";
  const double xs[2] = {1.25, -3.5}, zs[2] = {0.75, 10.125};
  const float ys[2] = {2.5f, -0.25f};

  std::string bin = header + "DATA binary\n";
  for (int i = 0; i < 2; ++i) {
    put<std::uint32_t>(bin, 0xffeeddu);
    put(bin, xs[i]);
    for (int k = 0; k < 3; ++k) put(bin, 0.5f);
    put(bin, ys[i]);
    for (int k = 0; k < 3; ++k) put<std::int8_t>(bin, 7);
    put(bin, zs[i]);
  }
  // The same as binary_compressed: column-wise per field.
  std::string raw;
  for (int i = 0; i < 2; ++i) put<std::uint32_t>(raw, 0xffeeddu);
  for (int i = 0; i < 2; ++i) put(raw, xs[i]);
  for (int i = 0; i < 2; ++i)
    for (int k = 0; k < 3; ++k) put(raw, 0.5f);
  for (int i = 0; i < 2; ++i) put(raw, ys[i]);
  for (int i = 0; i < 2; ++i)
    for (int k = 0; k < 3; ++k) put<std::int8_t>(raw, 7);
  for (int i = 0; i < 2; ++i) put(raw, zs[i]);
  const std::string packed = literalLzf(raw);
  std::string comp = header + "DATA binary_compressed\n";
  put<std::uint32_t>(comp, static_cast<std::uint32_t>(packed.size()));
  put<std::uint32_t>(comp, static_cast<std::uint32_t>(raw.size()));
  comp += packed;

  const std::string ascii = header + "DATA ascii\n16772829 1.25 0.5 0.5 0.5 2.5 7 7 7 0.75\n"
                                     "16772829 -3.5 0.5 0.5 0.5 -0.25 7 7 7 10.125\n";
  for (const auto& file : {write("bin.pcd", bin), write("comp.pcd", comp), write("ascii.pcd", ascii)}) {
    const auto r = readPcd(file);
    ASSERT_EQ(r.points.size(), 2u) << file;
    for (int i = 0; i < 2; ++i) EXPECT_EQ(r.points[i], Vec3(xs[i], ys[i], zs[i])) << file;
  }
}

TEST_F(PointCloudIo, ReadsPlyWithOtherElementsAndProperties) {
  const std::string ascii =
      "ply\nformat ascii 1.0\ncomment faces first\nelement face 2\n"
      "property list uchar int vertex_indices\nelement vertex 3\nproperty uchar red\n"
      "property double x\nproperty double y\nproperty float confidence\nproperty double z\n"
      "end_header\n3 0 1 2\n4 0 1 2 0\n255 1 2 0.5 3\n0 -1 -2 0.5 -3\n9 0.5 0.25 1 0.125\n";
  const auto a = readPly(write("a.ply", ascii));
  ASSERT_EQ(a.points.size(), 3u);
  EXPECT_EQ(a.points[0], Vec3(1, 2, 3));
  EXPECT_EQ(a.points[2], Vec3(0.5, 0.25, 0.125));

  std::string bin =
      "ply\nformat binary_little_endian 1.0\nelement face 1\nproperty list uchar int vertex_indices\n"
      "element vertex 2\nproperty float x\nproperty ushort tag\nproperty float y\nproperty float z\n"
      "end_header\n";
  put<std::uint8_t>(bin, 3);
  for (int k = 0; k < 3; ++k) put<std::int32_t>(bin, k);
  const float v[2][3] = {{1.5f, 2.5f, 3.5f}, {-1.f, 0.f, 4.f}};
  for (const auto& p : v) {
    put(bin, p[0]);
    put<std::uint16_t>(bin, 42);
    put(bin, p[1]);
    put(bin, p[2]);
  }
  const auto b = readPointCloud(write("b.ply", bin));
  ASSERT_EQ(b.points.size(), 2u);
  EXPECT_EQ(b.points[0], Vec3(1.5, 2.5, 3.5));
  EXPECT_EQ(b.points[1], Vec3(-1, 0, 4));
}

TEST_F(PointCloudIo, DropsAndCountsNonFinitePoints) {
  const std::string ascii = std::string(kHeaderXyz) +
                            "WIDTH 4\nHEIGHT 1\nPOINTS 4\nDATA ascii\n1 2 3\nnan nan nan\n"
                            "4 inf 6\n7 8 9\n";
  const auto a = readPcd(write("a.pcd", ascii));
  EXPECT_EQ(a.points, (PointList{Vec3(1, 2, 3), Vec3(7, 8, 9)}));
  EXPECT_EQ(a.dropped_non_finite, 2u);

  std::string bin = std::string(kHeaderXyz) + "WIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA binary\n";
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (float f : {1.f, 2.f, 3.f, nan, 0.f, 0.f, 4.f, 5.f, -std::numeric_limits<float>::infinity()})
    put(bin, f);
  const auto b = readPcd(write("b.pcd", bin));
  EXPECT_EQ(b.points, (PointList{Vec3(1, 2, 3)}));
  EXPECT_EQ(b.dropped_non_finite, 2u);
  // loadPointCloud keeps the finite points (and warns); with none left it refuses.
  EXPECT_EQ(loadPointCloud(path("b.pcd")).size(), 1u);
  std::string all_nan = std::string(kHeaderXyz) + "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\nnan 0 0\n";
  EXPECT_THROW(loadPointCloud(write("n.pcd", all_nan)), FileError);
}

TEST_F(PointCloudIo, MalformedFilesNameTheFileAndTheProblem) {
  const PointList pts = floatPoints(50, 1);
  writePcd(path("good_bin.pcd"), pts);
  writePcd(path("good_comp.pcd"), pts, PcdEncoding::kBinaryCompressed);
  writePcd(path("good_ascii.pcd"), pts, PcdEncoding::kAscii);
  const auto bytes = [&](const std::string& name) {
    std::ifstream in(path(name), std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  const std::string bin = bytes("good_bin.pcd"), comp = bytes("good_comp.pcd"),
                    ascii = bytes("good_ascii.pcd");

  expectFileError(write("trunc_bin.pcd", bin.substr(0, bin.size() - 7)), "truncated");
  expectFileError(write("trunc_comp.pcd", comp.substr(0, comp.size() - 20)), "truncated");
  expectFileError(write("trunc_ascii.pcd", ascii.substr(0, ascii.size() - 40)), "truncated");
  // POINTS disagreeing with WIDTH x HEIGHT, and with the data.
  std::string wrong = bin;
  wrong.replace(wrong.find("POINTS 450"), 10, "POINTS 449");
  expectFileError(write("wrong_points.pcd", wrong), "POINTS 449 disagrees with WIDTH 450");
  std::string fewer = bin;
  fewer.replace(fewer.find("WIDTH 450"), 9, "WIDTH 400");
  fewer.replace(fewer.find("POINTS 450"), 10, "POINTS 400");
  expectFileError(write("fewer.pcd", fewer), "POINTS 400 disagrees with the data");
  std::string fewer_comp = comp;
  fewer_comp.replace(fewer_comp.find("WIDTH 450"), 9, "WIDTH 400");
  fewer_comp.replace(fewer_comp.find("POINTS 450"), 10, "POINTS 400");
  expectFileError(write("fewer_comp.pcd", fewer_comp), "POINTS 400 disagrees with the data");
  // Unknown DATA, a missing x, an empty file, not a PCD at all, a missing file.
  std::string unknown = bin;
  unknown.replace(unknown.find("DATA binary"), 11, "DATA binary_zstd");
  expectFileError(write("unknown.pcd", unknown), "unknown DATA 'binary_zstd'");
  expectFileError(write("no_x.pcd", "VERSION 0.7\nFIELDS a y z\nSIZE 4 4 4\nTYPE F F F\n"
                                    "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n"),
                  "has no field 'x' (FIELDS are: a y z)");
  expectFileError(write("empty.pcd", ""), "empty");
  expectFileError(write("text.pcd", "hello world\n1 2 3\n"), "not a PCD file");
  expectFileError(write("no_data.pcd", std::string(kHeaderXyz) + "WIDTH 1\nHEIGHT 1\n"), "no DATA");
  expectFileError(path("missing.pcd"), "cannot read");
  // Corrupt LZF: a back reference before the start of the data.
  std::string corrupt = std::string(kHeaderXyz) + "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA binary_compressed\n";
  put<std::uint32_t>(corrupt, 2);
  put<std::uint32_t>(corrupt, 12);
  corrupt += std::string("\x20\x05", 2);
  expectFileError(write("corrupt.pcd", corrupt), "corrupt binary_compressed data");
  // PLY problems.
  expectFileError(write("be.ply", "ply\nformat binary_big_endian 1.0\nelement vertex 0\nend_header\n"),
                  "binary_big_endian is not supported");
  expectFileError(write("nov.ply", "ply\nformat ascii 1.0\nelement face 0\nend_header\n"),
                  "no 'vertex' element");
  expectFileError(write("trunc.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                                     "property float y\nproperty float z\nend_header\n1 2 3\n4 5\n"),
                  "truncated");
}

TEST_F(PointCloudIo, WritingIntoAMissingFolderFails) {
  try {
    writePcd(path("no/such/folder/x.pcd"), {Vec3(1, 2, 3)});
    FAIL() << "no error";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
}

// The real maps of ../shared/maps (README.md there): sizes, and the compressed
// copy yields exactly the points of the binary one.
TEST(SharedMaps, LoadWithTheDocumentedPointCounts) {
  const fs::path dir = POIPLAN_SHARED_MAPS_DIR;
  if (!fs::exists(dir / "kr_forest_70.pcd")) GTEST_SKIP() << "no shared maps at " << dir;
  const auto timed = [](const fs::path& p) {
    const auto t0 = std::chrono::steady_clock::now();
    PointCloudFile f = readPointCloud(p.string());
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::cout << "  " << p.filename().string() << ": " << f.points.size() << " points, "
              << f.format << ", " << ms << " ms\n";
    return f;
  };
  const auto corridor = timed(dir / "fr079_corridor.pcd");
  const auto forest = timed(dir / "kr_forest_70.pcd");
  const auto compressed = timed(dir / "kr_forest_70_compressed.pcd");
  EXPECT_EQ(corridor.points.size(), 185673u);
  EXPECT_EQ(forest.points.size(), 107383u);
  EXPECT_EQ(compressed.points.size(), 107383u);
  EXPECT_EQ(compressed.format, "pcd binary_compressed");
  EXPECT_TRUE(compressed.points == forest.points) << "compressed and binary differ";
  // Bounds as documented in maps/README.md.
  Box3 box;
  for (const auto& p : corridor.points) box.extend(p);
  EXPECT_NEAR(box.min().x(), -7.96, 0.01);
  EXPECT_NEAR(box.max().x(), 30.92, 0.01);
  EXPECT_NEAR(box.max().z(), 2.76, 0.01);
}

namespace {

/// The FileError message of parsing `bytes` in memory, or "(no error)".
std::string parseError(const std::string& bytes, bool ply = false) {
  try {
    if (ply)
      (void)parsePly(bytes, "f.ply");
    else
      (void)parsePcd(bytes, "f.pcd");
  } catch (const FileError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string pcdHeader(const std::string& fields, const std::string& counts,
                      const std::string& tail) {
  const std::size_t n = static_cast<std::size_t>(std::count(fields.begin(), fields.end(), ' ')) + 1;
  std::string sizes, types;
  for (std::size_t i = 0; i < n; ++i) sizes += i ? " 4" : "4", types += i ? " F" : "F";
  return "VERSION 0.7\nFIELDS " + fields + "\nSIZE " + sizes + "\nTYPE " + types +
         (counts.empty() ? "" : "\nCOUNT " + counts) + "\n" + tail;
}

}  // namespace

// Found by fuzzing and confirmed under ASan/UBSan (tests/fuzz/corpus/pcd/regress-*): a PCD
// header whose COUNT wraps the size of a point sent the ascii reader to value 2^64 - 1 of a
// 2-value row and the binary reader 4 bytes before its buffer, and one that wraps it to 0
// divided by zero; WIDTH x HEIGHT wrapped to POINTS 0; a binary_compressed size header of 4 GB
// over 2 bytes of stream allocated 12 GB before the stream was read.
TEST(PointCloudHostile, FuzzPcdHeaderThatLies) {
  const std::string one = "WIDTH 1\nHEIGHT 1\nPOINTS 1\n";
  EXPECT_NE(
      parseError(pcdHeader("a x y z", "18446744073709551615 1 1 1", one + "DATA ascii\n0 0\n"))
          .find("field 'a' has COUNT 18446744073709551615; at most 16777216 values"),
      std::string::npos);
  EXPECT_NE(parseError(pcdHeader("a x y z", "18446744073709551615 1 1 1", one + "DATA binary\n") +
                       std::string("\0\0\x80\x3f\0\0\0\x40", 8))
                .find("at most 16777216 values per field"),
            std::string::npos);
  EXPECT_NE(parseError(pcdHeader("x y z a", "1 1 1 4611686018427387901", one + "DATA binary\n") +
                       std::string("\0\0\x80\x3f", 4))
                .find("field 'a' has COUNT 4611686018427387901"),
            std::string::npos);
  EXPECT_NE(parseError(pcdHeader("x y z", "",
                                 "WIDTH 4294967296\nHEIGHT 4294967296\nPOINTS 0\nDATA ascii\n"))
                .find("WIDTH 4294967296 x HEIGHT 4294967296 overflows"),
            std::string::npos);
  std::string lzf = pcdHeader(
      "x y z", "", "WIDTH 357913941\nHEIGHT 1\nPOINTS 357913941\nDATA binary_compressed\n");
  put<std::uint32_t>(lzf, 2);
  put<std::uint32_t>(lzf, 4294967292u);
  lzf += std::string("\0\0", 2);
  EXPECT_NE(
      parseError(lzf).find("2 compressed bytes cannot hold the 4294967292 the header announces"),
      std::string::npos)
      << parseError(lzf);
  // The densest honest streams still read: 100 back references of the longest length (264
  // bytes from 3) after a 12-byte literal, 26412 bytes from 313 (a ratio of 84 < 88).
  std::string stream = std::string(1, '\x0b') + std::string(12, '\0');
  for (int k = 0; k < 100; ++k) stream += std::string("\xe0\xff\x00", 3);
  std::string dense =
      pcdHeader("x y z", "", "WIDTH 2201\nHEIGHT 1\nPOINTS 2201\nDATA binary_compressed\n");
  put<std::uint32_t>(dense, static_cast<std::uint32_t>(stream.size()));
  put<std::uint32_t>(dense, 2201 * 12);
  const auto cloud = parsePcd(dense + stream, "dense.pcd");
  EXPECT_EQ(cloud.points.size(), 2201u);
  for (const Vec3& p : cloud.points) EXPECT_EQ(p, Vec3::Zero());
}

// Found by fuzzing and confirmed under UBSan / libFuzzer's timeout (tests/fuzz/corpus/ply/
// regress-*): an element without properties and a count of 2^64 - 1 looped for hours over
// nothing; a list count of 1e300 or nan was cast to size_t (undefined behaviour).
TEST(PointCloudHostile, FuzzPlyCountsThatLie) {
  const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
  const std::string empty_element =
      "ply\nformat ascii 1.0\nelement face 18446744073709551615\n"
      "element vertex 1\n" +
      xyz + "end_header\n1 2 3\n";
  const auto cloud = parsePly(empty_element, "e.ply");
  ASSERT_EQ(cloud.points.size(), 1u);
  EXPECT_EQ(cloud.points[0], Vec3(1, 2, 3));
  const std::string list = "ply\nformat ascii 1.0\nelement vertex 1\n" + xyz +
                           "property list uchar int l\nend_header\n1 2 3 ";
  EXPECT_NE(parseError(list + "1e300 1\n", true).find("truncated"), std::string::npos);
  EXPECT_NE(parseError(list + "nan 1\n", true)
                .find("list 'l' has count nan; expected a non-negative integer"),
            std::string::npos)
      << parseError(list + "nan 1\n", true);
  EXPECT_NE(parseError(list + "1.5 1\n", true).find("list 'l' has count 1.5"), std::string::npos);
  EXPECT_EQ(parseError(list + "2 7 8\n", true), "(no error)");
  // Binary: a uint32 list count of 4e9 with 4 bytes left.
  std::string bin = "ply\nformat binary_little_endian 1.0\nelement vertex 1\n" + xyz +
                    "property list uint int l\nend_header\n";
  for (float f : {1.f, 2.f, 3.f}) put(bin, f);
  put<std::uint32_t>(bin, 4000000000u);
  put<std::int32_t>(bin, 5);
  EXPECT_NE(parseError(bin, true).find("truncated"), std::string::npos);
}
