#pragma once
// Thin RAII layer over the HDF5 C API for checkpoints, snapshots and time series.
// Files are written without object time stamps, so equal states give equal bytes.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace cfddem {

/// What an HDF5 read or write could not do. A write that failed for want of space throws
/// DiskFullError instead (cfddem/common/DiskFull.hpp).
class Hdf5Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Asks HDF5 not to close at process exit what is still open. A file whose close could not
/// flush (a full disk) stays in HDF5's table, and the library's exit-time sweep then
/// crashes on it (SIGSEGV in H5F__close_cb): every program that writes HDF5 files calls
/// this at start (the orchestrator, every service through protocol::runService); the
/// kernel closes what is left.
void disableHdf5ExitCleanup();

/// An HDF5 file. A file created here whose close fails (its last data could not be written:
/// a full disk) is removed, so that no truncated file is left under its name; close()
/// reports that failure, the destructor does it silently.
class Hdf5File {
 public:
  enum class Mode { Create, ReadOnly, ReadWrite };

  Hdf5File(const std::string& path, Mode mode);
  ~Hdf5File();
  /// Closes the file now; throws Hdf5Error when it cannot be closed whole (the file is then
  /// removed if this object created it). A writer calls it before it reports success.
  void close();
  Hdf5File(const Hdf5File&) = delete;
  Hdf5File& operator=(const Hdf5File&) = delete;

  const std::string& path() const { return path_; }

  /// Writes a dataset; `shape` empty means 1-D of data.size(). Intermediate groups are created.
  template <class T>
  void write(const std::string& name, const std::vector<T>& data, std::vector<uint64_t> shape = {});
  template <class T>
  std::vector<T> read(const std::string& name) const;
  /// Reads a dataset whose length must be `expected` (throws naming it otherwise).
  template <class T>
  std::vector<T> readExact(const std::string& name, size_t expected) const;

  void writeBytes(const std::string& name, const std::string& bytes);
  std::string readBytes(const std::string& name) const;

  std::vector<uint64_t> shape(const std::string& name) const;
  /// "float64", "int64", "uint64", "int32", "uint8" or "other".
  std::string typeName(const std::string& name) const;
  bool exists(const std::string& name) const;
  void createGroup(const std::string& name);

  void setAttribute(const std::string& object, const std::string& attr, const std::string& value);
  void setAttribute(const std::string& object, const std::string& attr, double value);
  void setAttribute(const std::string& object, const std::string& attr, int64_t value);
  std::string stringAttribute(const std::string& object, const std::string& attr) const;
  double doubleAttribute(const std::string& object, const std::string& attr) const;
  int64_t intAttribute(const std::string& object, const std::string& attr) const;
  bool hasAttribute(const std::string& object, const std::string& attr) const;

  /// Extendable 1-D dataset of doubles (chunked), for time series.
  void createSeries(const std::string& name, size_t chunk = 256);
  void appendSeries(const std::string& name, const std::vector<double>& values);
  void resizeSeries(const std::string& name, uint64_t length);

  void flush();

 private:
  /// Throws DiskFullError when the failed write (errno `err`) was for want of space, else Hdf5Error.
  [[noreturn]] void writeFailed(int err, const std::string& what) const;
  std::string path_;
  long long file_ = -1;
  bool created_ = false;
};

}  // namespace cfddem
