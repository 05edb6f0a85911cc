#pragma once
#include <string>

namespace cfddem {

/// Lower-case hex SHA-256 of a byte string.
std::string sha256Hex(const std::string& bytes);
/// Lower-case hex SHA-256 of a file's contents; throws std::runtime_error naming the file.
std::string sha256File(const std::string& path);

}  // namespace cfddem
