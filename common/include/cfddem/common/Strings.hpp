#pragma once
#include <cstdarg>
#include <string>
#include <vector>

namespace cfddem {

/// printf-style formatting into a std::string.
std::string strformat(const char* fmt, ...) __attribute__((format(printf, 1, 2)));

/// Joins items with a separator.
std::string join(const std::vector<std::string>& items, const std::string& sep);

/// Splits at every `sep` ("a..b" gives "a", "", "b"; "" gives one empty item).
std::vector<std::string> split(const std::string& s, char sep);

/// Shortest decimal text that round-trips a double ("%.17g" trimmed).
std::string formatDouble(double v);

/// Human-readable duration, e.g. "1 h 02 min", "12.3 s".
std::string formatDuration(double seconds);

/// Reads a whole file; throws std::runtime_error naming the file on failure.
std::string readFile(const std::string& path);

/// Writes a whole file atomically enough for logs (no rename); throws on failure. Like
/// openForWriting, it never writes through a symbolic link.
void writeFile(const std::string& path, const std::string& data);

/// Opens `path` for writing, created 0644 when missing, truncated (or appended to with
/// `append`), without following a symbolic link at `path` and only when it is a regular
/// file (never blocks on a FIFO). Returns the descriptor (O_CLOEXEC); throws
/// std::runtime_error naming the file and why ("it is a symbolic link (not followed)").
int openForWriting(const std::string& path, bool append);

/// Last `n` lines of a file (empty when it cannot be read).
std::string tailFile(const std::string& path, int n);

}  // namespace cfddem
