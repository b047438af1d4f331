#pragma once
/// SHA-256 (FIPS 180-4), so that a report says exactly which input files it read. Small and
/// dependency-free; not constant-time (not for secrets).
#include <string>

namespace vantage {

/// Lower-case hex SHA-256 of `bytes`. O(size).
std::string sha256_hex(const std::string& bytes);

/// Lower-case hex SHA-256 of the file's contents, read in blocks. Throws kIo naming the file
/// when it cannot be read.
std::string sha256_file_hex(const std::string& path);

}  // namespace vantage
