#include "cfddem/common/Hdf5File.hpp"

#include <hdf5.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>

#include <mutex>

#include "cfddem/common/DiskFull.hpp"
#include "cfddem/common/Strings.hpp"

namespace cfddem {
namespace {

void silenceHdf5() {
  static std::once_flag once;
  std::call_once(once, [] { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); });
}

template <class T>
hid_t nativeType();
template <>
hid_t nativeType<double>() { return H5T_NATIVE_DOUBLE; }
template <>
hid_t nativeType<int64_t>() { return H5T_NATIVE_INT64; }
template <>
hid_t nativeType<uint64_t>() { return H5T_NATIVE_UINT64; }
template <>
hid_t nativeType<int32_t>() { return H5T_NATIVE_INT32; }
template <>
hid_t nativeType<uint8_t>() { return H5T_NATIVE_UINT8; }

template <class T>
hid_t fileType();
template <>
hid_t fileType<double>() { return H5T_IEEE_F64LE; }
template <>
hid_t fileType<int64_t>() { return H5T_STD_I64LE; }
template <>
hid_t fileType<uint64_t>() { return H5T_STD_U64LE; }
template <>
hid_t fileType<int32_t>() { return H5T_STD_I32LE; }
template <>
hid_t fileType<uint8_t>() { return H5T_STD_U8LE; }

/// Closes an HDF5 handle with the matching close function on scope exit.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle(hid_t id, Closer c) : id_(id), close_(c) {}
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  Closer close_;
};

Handle linkCreatePlist() {
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  return lcpl;
}

Handle datasetCreatePlist() {
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  H5Pset_obj_track_times(dcpl.get(), 0);
  return dcpl;
}

}  // namespace

Hdf5File::Hdf5File(const std::string& path, Mode mode) : path_(path) {
  silenceHdf5();
  if (mode != Mode::ReadOnly) {
    // Written only as a regular file of its own: never through a symbolic link.
    struct stat st {};
    if (::lstat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
      throw Hdf5Error(strformat("HDF5: refusing to write '%s': it is %s", path.c_str(),
                                S_ISLNK(st.st_mode) ? "a symbolic link (not followed)" : "not a regular file"));
  }
  if (mode == Mode::Create) {
    Handle fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose);
    H5Pset_obj_track_times(fcpl.get(), 0);
    file_ = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.get(), H5P_DEFAULT);
    created_ = file_ >= 0;
  } else {
    file_ = H5Fopen(path.c_str(), mode == Mode::ReadOnly ? H5F_ACC_RDONLY : H5F_ACC_RDWR, H5P_DEFAULT);
  }
  if (file_ < 0) {
    const int err = errno;
    const std::string what = strformat("HDF5: cannot %s '%s'", mode == Mode::Create ? "create" : "open", path.c_str());
    if (mode == Mode::Create) throwIfDiskFull(what, path, err);
    throw Hdf5Error(what);
  }
}

void disableHdf5ExitCleanup() { H5dont_atexit(); }

void Hdf5File::writeFailed(int err, const std::string& what) const {
  throwIfDiskFull(what, path_, err);
  throw Hdf5Error(what);
}

Hdf5File::~Hdf5File() {
  if (file_ >= 0 && H5Fclose(file_) < 0 && created_) ::unlink(path_.c_str());
}

void Hdf5File::close() {
  if (file_ < 0) return;
  const herr_t r = H5Fclose(file_);
  file_ = -1;
  if (r < 0) {
    const int err = errno;
    if (created_) ::unlink(path_.c_str());
    writeFailed(err, strformat("HDF5: cannot close '%s': its data could not all be written%s", path_.c_str(),
                               created_ ? "; the incomplete file was removed" : ""));
  }
}

void Hdf5File::flush() { H5Fflush(file_, H5F_SCOPE_LOCAL); }

bool Hdf5File::exists(const std::string& name) const {
  // Check every prefix: H5Lexists fails on a missing intermediate group.
  size_t pos = 0;
  while (true) {
    pos = name.find('/', pos + 1);
    const std::string prefix = name.substr(0, pos);
    if (!prefix.empty() && prefix != "/" && H5Lexists(file_, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (pos == std::string::npos) return true;
  }
}

void Hdf5File::createGroup(const std::string& name) {
  if (exists(name)) return;
  Handle lcpl = linkCreatePlist();
  Handle gcpl(H5Pcreate(H5P_GROUP_CREATE), H5Pclose);
  H5Pset_obj_track_times(gcpl.get(), 0);
  Handle g(H5Gcreate2(file_, name.c_str(), lcpl.get(), gcpl.get(), H5P_DEFAULT), H5Gclose);
  if (!g.ok()) {
    const int err = errno;
    writeFailed(err, strformat("HDF5: cannot create group '%s' in '%s'", name.c_str(), path_.c_str()));
  }
}

template <class T>
void Hdf5File::write(const std::string& name, const std::vector<T>& data, std::vector<uint64_t> shape) {
  if (shape.empty()) shape = {data.size()};
  uint64_t count = 1;
  for (auto s : shape) count *= s;
  if (count != data.size())
    throw Hdf5Error(strformat("HDF5: dataset '%s': %zu values do not fill the declared shape", name.c_str(),
                              data.size()));
  std::vector<hsize_t> dims(shape.begin(), shape.end());
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
  Handle lcpl = linkCreatePlist();
  Handle dcpl = datasetCreatePlist();
  if (exists(name)) H5Ldelete(file_, name.c_str(), H5P_DEFAULT);
  Handle ds(H5Dcreate2(file_, name.c_str(), fileType<T>(), space.get(), lcpl.get(), dcpl.get(), H5P_DEFAULT),
            H5Dclose);
  if (!ds.ok()) {
    const int err = errno;
    writeFailed(err, strformat("HDF5: cannot create dataset '%s' in '%s'", name.c_str(), path_.c_str()));
  }
  if (!data.empty() && H5Dwrite(ds.get(), nativeType<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0) {
    const int err = errno;
    writeFailed(err, strformat("HDF5: cannot write dataset '%s' in '%s'", name.c_str(), path_.c_str()));
  }
}

template <class T>
std::vector<T> Hdf5File::read(const std::string& name) const {
  if (!exists(name)) throw Hdf5Error(strformat("HDF5: '%s' has no dataset '%s'", path_.c_str(), name.c_str()));
  Handle ds(H5Dopen2(file_, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!ds.ok()) throw Hdf5Error(strformat("HDF5: '%s': '%s' is not a dataset", path_.c_str(), name.c_str()));
  Handle space(H5Dget_space(ds.get()), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  std::vector<T> out(static_cast<size_t>(n));
  if (n > 0 && H5Dread(ds.get(), nativeType<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    throw Hdf5Error(strformat("HDF5: cannot read dataset '%s' in '%s'", name.c_str(), path_.c_str()));
  return out;
}

template <class T>
std::vector<T> Hdf5File::readExact(const std::string& name, size_t expected) const {
  auto v = read<T>(name);
  if (v.size() != expected)
    throw Hdf5Error(strformat("HDF5: '%s': dataset '%s' has %zu values, expected %zu", path_.c_str(), name.c_str(),
                              v.size(), expected));
  return v;
}

void Hdf5File::writeBytes(const std::string& name, const std::string& bytes) {
  write<uint8_t>(name, std::vector<uint8_t>(bytes.begin(), bytes.end()));
}

std::string Hdf5File::readBytes(const std::string& name) const {
  auto v = read<uint8_t>(name);
  return std::string(v.begin(), v.end());
}

std::vector<uint64_t> Hdf5File::shape(const std::string& name) const {
  if (!exists(name)) throw Hdf5Error(strformat("HDF5: '%s' has no dataset '%s'", path_.c_str(), name.c_str()));
  Handle ds(H5Dopen2(file_, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!ds.ok()) throw Hdf5Error(strformat("HDF5: '%s': '%s' is not a dataset", path_.c_str(), name.c_str()));
  Handle space(H5Dget_space(ds.get()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  std::vector<hsize_t> dims(static_cast<size_t>(rank));
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return std::vector<uint64_t>(dims.begin(), dims.end());
}

std::string Hdf5File::typeName(const std::string& name) const {
  Handle ds(H5Dopen2(file_, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!ds.ok()) throw Hdf5Error(strformat("HDF5: '%s' has no dataset '%s'", path_.c_str(), name.c_str()));
  Handle t(H5Dget_type(ds.get()), H5Tclose);
  const H5T_class_t cls = H5Tget_class(t.get());
  const size_t size = H5Tget_size(t.get());
  if (cls == H5T_FLOAT && size == 8) return "float64";
  if (cls == H5T_INTEGER) {
    const bool sgn = H5Tget_sign(t.get()) == H5T_SGN_2;
    if (size == 8) return sgn ? "int64" : "uint64";
    if (size == 4 && sgn) return "int32";
    if (size == 1 && !sgn) return "uint8";
  }
  return "other";
}

namespace {
Handle openObject(hid_t file, const std::string& object, const std::string& path) {
  Handle obj(H5Oopen(file, object.c_str(), H5P_DEFAULT), H5Oclose);
  if (!obj.ok()) throw Hdf5Error(strformat("HDF5: '%s' has no object '%s'", path.c_str(), object.c_str()));
  return obj;
}
void writeAttr(hid_t file, const std::string& path, const std::string& object, const std::string& attr, hid_t type,
               const void* value) {
  Handle obj = openObject(file, object, path);
  if (H5Aexists(obj.get(), attr.c_str()) > 0) H5Adelete(obj.get(), attr.c_str());
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle a(H5Acreate2(obj.get(), attr.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!a.ok() || H5Awrite(a.get(), type, value) < 0) {
    const int err = errno;
    const std::string what = strformat("HDF5: cannot write attribute '%s' of '%s' in '%s'", attr.c_str(),
                                       object.c_str(), path.c_str());
    throwIfDiskFull(what, path, err);
    throw Hdf5Error(what);
  }
}
Handle openAttr(hid_t file, const std::string& path, const std::string& object, const std::string& attr) {
  Handle obj = openObject(file, object, path);
  Handle a(H5Aopen(obj.get(), attr.c_str(), H5P_DEFAULT), H5Aclose);
  if (!a.ok())
    throw Hdf5Error(strformat("HDF5: '%s': object '%s' has no attribute '%s'", path.c_str(), object.c_str(),
                              attr.c_str()));
  return a;
}
}  // namespace

void Hdf5File::setAttribute(const std::string& object, const std::string& attr, const std::string& value) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), value.size() + 1);
  H5Tset_strpad(type.get(), H5T_STR_NULLTERM);
  writeAttr(file_, path_, object, attr, type.get(), value.c_str());
}
void Hdf5File::setAttribute(const std::string& object, const std::string& attr, double value) {
  writeAttr(file_, path_, object, attr, H5T_NATIVE_DOUBLE, &value);
}
void Hdf5File::setAttribute(const std::string& object, const std::string& attr, int64_t value) {
  writeAttr(file_, path_, object, attr, H5T_NATIVE_INT64, &value);
}

bool Hdf5File::hasAttribute(const std::string& object, const std::string& attr) const {
  if (object != "/" && !exists(object)) return false;
  return H5Aexists_by_name(file_, object.c_str(), attr.c_str(), H5P_DEFAULT) > 0;
}

std::string Hdf5File::stringAttribute(const std::string& object, const std::string& attr) const {
  Handle a = openAttr(file_, path_, object, attr);
  Handle t(H5Aget_type(a.get()), H5Tclose);
  if (H5Tget_class(t.get()) != H5T_STRING)
    throw Hdf5Error(strformat("HDF5: '%s': attribute '%s' of '%s' is not a string", path_.c_str(), attr.c_str(),
                              object.c_str()));
  const size_t size = H5Tget_size(t.get());
  std::string buf(size, '\0');
  Handle mt(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(mt.get(), size);
  if (H5Aread(a.get(), mt.get(), buf.data()) < 0)
    throw Hdf5Error(strformat("HDF5: cannot read attribute '%s' in '%s'", attr.c_str(), path_.c_str()));
  return std::string(buf.c_str());
}
double Hdf5File::doubleAttribute(const std::string& object, const std::string& attr) const {
  Handle a = openAttr(file_, path_, object, attr);
  double v = 0;
  if (H5Aread(a.get(), H5T_NATIVE_DOUBLE, &v) < 0)
    throw Hdf5Error(strformat("HDF5: cannot read attribute '%s' in '%s'", attr.c_str(), path_.c_str()));
  return v;
}
int64_t Hdf5File::intAttribute(const std::string& object, const std::string& attr) const {
  Handle a = openAttr(file_, path_, object, attr);
  int64_t v = 0;
  if (H5Aread(a.get(), H5T_NATIVE_INT64, &v) < 0)
    throw Hdf5Error(strformat("HDF5: cannot read attribute '%s' in '%s'", attr.c_str(), path_.c_str()));
  return v;
}

void Hdf5File::createSeries(const std::string& name, size_t chunk) {
  hsize_t dims[1] = {0};
  hsize_t maxdims[1] = {H5S_UNLIMITED};
  Handle space(H5Screate_simple(1, dims, maxdims), H5Sclose);
  Handle dcpl = datasetCreatePlist();
  hsize_t chunkDims[1] = {chunk};
  H5Pset_chunk(dcpl.get(), 1, chunkDims);
  Handle lcpl = linkCreatePlist();
  Handle ds(H5Dcreate2(file_, name.c_str(), H5T_IEEE_F64LE, space.get(), lcpl.get(), dcpl.get(), H5P_DEFAULT),
            H5Dclose);
  if (!ds.ok()) {
    const int err = errno;
    writeFailed(err, strformat("HDF5: cannot create series '%s' in '%s'", name.c_str(), path_.c_str()));
  }
}

void Hdf5File::appendSeries(const std::string& name, const std::vector<double>& values) {
  if (values.empty()) return;
  Handle ds(H5Dopen2(file_, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!ds.ok()) throw Hdf5Error(strformat("HDF5: '%s' has no series '%s'", path_.c_str(), name.c_str()));
  Handle space(H5Dget_space(ds.get()), H5Sclose);
  hsize_t cur[1];
  H5Sget_simple_extent_dims(space.get(), cur, nullptr);
  hsize_t next[1] = {cur[0] + values.size()};
  if (H5Dset_extent(ds.get(), next) < 0) {
    const int err = errno;
    writeFailed(err, strformat("HDF5: cannot extend '%s' in '%s'", name.c_str(), path_.c_str()));
  }
  Handle fspace(H5Dget_space(ds.get()), H5Sclose);
  hsize_t start[1] = {cur[0]};
  hsize_t count[1] = {values.size()};
  H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start, nullptr, count, nullptr);
  Handle mspace(H5Screate_simple(1, count, nullptr), H5Sclose);
  if (H5Dwrite(ds.get(), H5T_NATIVE_DOUBLE, mspace.get(), fspace.get(), H5P_DEFAULT, values.data()) < 0) {
    const int err = errno;
    writeFailed(err, strformat("HDF5: cannot append to '%s' in '%s'", name.c_str(), path_.c_str()));
  }
}

void Hdf5File::resizeSeries(const std::string& name, uint64_t length) {
  Handle ds(H5Dopen2(file_, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!ds.ok()) throw Hdf5Error(strformat("HDF5: '%s' has no series '%s'", path_.c_str(), name.c_str()));
  hsize_t next[1] = {length};
  if (H5Dset_extent(ds.get(), next) < 0) {
    const int err = errno;
    writeFailed(err, strformat("HDF5: cannot resize '%s' in '%s'", name.c_str(), path_.c_str()));
  }
}

#define CFDDEM_H5_INSTANTIATE(T)                                                                 \
  template void Hdf5File::write<T>(const std::string&, const std::vector<T>&, std::vector<uint64_t>); \
  template std::vector<T> Hdf5File::read<T>(const std::string&) const;                            \
  template std::vector<T> Hdf5File::readExact<T>(const std::string&, size_t) const;
CFDDEM_H5_INSTANTIATE(double)
CFDDEM_H5_INSTANTIATE(int64_t)
CFDDEM_H5_INSTANTIATE(uint64_t)
CFDDEM_H5_INSTANTIATE(int32_t)
CFDDEM_H5_INSTANTIATE(uint8_t)
#undef CFDDEM_H5_INSTANTIATE

}  // namespace cfddem
