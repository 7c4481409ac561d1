// Point-cloud files: PCD and PLY in, PCD (and PLY, for tests and tools) out.
//
// Read:  PCD v0.7 with DATA ascii, binary or binary_compressed (LZF), any
//        field layout that has x, y and z (extra fields of any type, size and
//        count are skipped); PLY ascii and binary_little_endian (the vertex
//        element's x, y, z; other properties and elements skipped).
// Write: PCD with fields x y z float32 in any of the three encodings
//        (binary by default), PLY ascii or binary_little_endian. Writes are
//        atomic: a temporary file is renamed over the target, so a failed
//        write leaves nothing half-written.
//
// Points with a NaN or infinite coordinate are dropped and counted; the
// caller decides whether to warn (loadPointCloud logs a warning).
// Errors throw FileError with one line naming the file, what is wrong and how
// to fix it. Thread safety: free functions without shared state.
#pragma once

#include <cstddef>
#include <string>

#include "poiplan/types.hpp"

namespace poiplan::io {

enum class PcdEncoding { kAscii, kBinary, kBinaryCompressed };
enum class PlyEncoding { kAscii, kBinaryLittleEndian };

/// What a reader found in a file.
struct PointCloudFile {
  PointList points;                  ///< finite points, in file order
  std::size_t dropped_non_finite = 0;  ///< points with a NaN or infinite x, y or z
  std::string format;                ///< "pcd binary", "ply ascii", ... for messages
};

/// Reads a .pcd or .ply file, chosen by its first bytes ("ply" or a PCD header).
/// @throw FileError when the file is missing, empty, of an unknown format or malformed.
PointCloudFile readPointCloud(const std::string& path);
/// @throw FileError as readPointCloud.
PointCloudFile readPcd(const std::string& path);
/// @throw FileError as readPointCloud.
PointCloudFile readPly(const std::string& path);

/// The readers on a file's bytes already in memory (a fuzzer, a message); `name` stands for
/// the file in messages. @throw FileError as readPointCloud.
PointCloudFile parsePointCloud(const std::string& bytes, const std::string& name);
/// @throw FileError as readPointCloud.
PointCloudFile parsePcd(const std::string& bytes, const std::string& name);
/// @throw FileError as readPointCloud.
PointCloudFile parsePly(const std::string& bytes, const std::string& name);

/// readPointCloud, then a spdlog warning naming the file when points were dropped.
/// @throw FileError as readPointCloud, and when no finite point remains.
PointList loadPointCloud(const std::string& path);

/// Writes fields x y z as float32 (the precision PCL and most tools use).
/// @throw FileError when the file cannot be written.
void writePcd(const std::string& path, const PointList& points,
              PcdEncoding encoding = PcdEncoding::kBinary);
/// Writes a vertex element with float properties x y z.
/// @throw FileError when the file cannot be written.
void writePly(const std::string& path, const PointList& points,
              PlyEncoding encoding = PlyEncoding::kBinaryLittleEndian);

}  // namespace poiplan::io
