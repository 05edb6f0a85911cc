#pragma once
// Minimal thread-safe logger: one line per record, "[wall-clock] [component] level: text",
// to stderr and optionally to a file. Log lines never feed back into simulation state.
#include <string>

#include "cfddem/common/Strings.hpp"

namespace cfddem::log {

enum class Level { Debug = 0, Info = 1, Warn = 2, Error = 3 };

void setComponent(const std::string& name);
void setLevel(Level level);
/// Also append records to this file (empty path: stop). The file is opened as
/// openForWriting does (never through a symbolic link); throws std::runtime_error when it
/// cannot be, and then logs to stderr only.
void setFile(const std::string& path);
/// Write records to stderr (default true).
void setStderr(bool enabled);
void write(Level level, const std::string& text);

inline void debug(const std::string& t) { write(Level::Debug, t); }
inline void info(const std::string& t) { write(Level::Info, t); }
inline void warn(const std::string& t) { write(Level::Warn, t); }
inline void error(const std::string& t) { write(Level::Error, t); }

}  // namespace cfddem::log
