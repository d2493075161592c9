#include "common/h5.hpp"

#include <fcntl.h>
#include <hdf5.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include <cstdio>
#include <functional>
#include <numeric>

namespace thinfsi::common {
namespace {

// Closes an HDF5 handle on scope exit.
struct Handle {
  hid_t id;
  herr_t (*close)(hid_t);
  ~Handle() {
    if (id >= 0) close(id);
  }
};

void check(bool ok, const std::string& what) {
  if (!ok) throw H5Error(what);
}

std::size_t product(const std::vector<std::size_t>& dims) {
  return std::accumulate(dims.begin(), dims.end(), std::size_t{1}, std::multiplies<>());
}

template <class T>
void write_dataset(hid_t file, const std::string& path, const std::string& name, const T* data,
                   std::size_t n, const std::vector<std::size_t>& dims, hid_t type) {
  check(n == product(dims), path + ": dataset '" + name + "' has " + std::to_string(n) +
                                " values but its shape holds " + std::to_string(product(dims)));
  std::vector<hsize_t> hd(dims.begin(), dims.end());
  Handle space{H5Screate_simple(int(hd.size()), hd.data(), nullptr), H5Sclose};
  Handle lcpl{H5Pcreate(H5P_LINK_CREATE), H5Pclose};
  H5Pset_create_intermediate_group(lcpl.id, 1);
  Handle set{H5Dcreate2(file, name.c_str(), type, space.id, lcpl.id, H5P_DEFAULT, H5P_DEFAULT),
             H5Dclose};
  check(set.id >= 0, path + ": cannot create dataset '" + name + "' (does it exist already?)");
  check(H5Dwrite(set.id, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0,
        path + ": cannot write dataset '" + name + "'");
}

template <class T>
std::vector<T> read_dataset(hid_t file, const std::string& path, const std::string& name,
                            std::vector<std::size_t>* dims, hid_t type) {
  Handle set{H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose};
  check(set.id >= 0, path + ": no dataset '" + name + "'");
  Handle space{H5Dget_space(set.id), H5Sclose};
  const int rank = H5Sget_simple_extent_ndims(space.id);
  std::vector<hsize_t> hd(std::size_t(std::max(rank, 0)));
  H5Sget_simple_extent_dims(space.id, hd.data(), nullptr);
  std::vector<std::size_t> d(hd.begin(), hd.end());
  std::vector<T> out(product(d));
  if (!out.empty())
    check(H5Dread(set.id, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) >= 0,
          path + ": cannot read dataset '" + name + "'");
  if (dims) *dims = d;
  return out;
}

// The core driver's memory comes from these callbacks (HDF5's file image callbacks), so that
// commit() writes the image from where the library built it instead of a copy of it.
void* image_malloc(std::size_t size, H5FD_file_image_op_t op, void* udata) {
  void* p = std::malloc(size);
  if (p && op == H5FD_FILE_IMAGE_OP_FILE_OPEN) *static_cast<H5Writer::Image*>(udata) = {p, size};
  return p;
}

void* image_memcpy(void* dest, const void* src, std::size_t size, H5FD_file_image_op_t, void*) {
  return std::memcpy(dest, src, size);
}

// The file's memory grows by resizes (and a buffer that moves is followed whatever the reason).
void* image_realloc(void* ptr, std::size_t size, H5FD_file_image_op_t op, void* udata) {
  auto* image = static_cast<H5Writer::Image*>(udata);
  void* p = std::realloc(ptr, size);
  if (p && (op == H5FD_FILE_IMAGE_OP_FILE_RESIZE || (ptr && ptr == image->data)))
    *image = {p, size};
  return p;
}

herr_t image_free(void* ptr, H5FD_file_image_op_t, void* udata) {
  auto* image = static_cast<H5Writer::Image*>(udata);
  if (ptr && image->data == ptr) *image = {};
  std::free(ptr);
  return 0;
}

// The writer owns the Image the callbacks fill: the library's copies of it are the same pointer.
void* udata_copy(void* udata) {
  return udata;
}

herr_t udata_free(void*) {
  return 0;
}

// Writes all of `bytes` to fd, retrying short writes; a failure is an H5Error naming `what`.
void write_all(int fd, const char* bytes, std::size_t size, const std::string& what) {
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd, bytes + done, size - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string why = n < 0 ? std::strerror(errno) : "nothing written";
      throw H5Error(what + ": cannot write (" + why + "; " + std::to_string(done) + " of " +
                    std::to_string(size) + " bytes written); the partial file is removed");
    }
    done += std::size_t(n);
  }
}

// A file access property list for HDF5's core driver, the memory coming from `image`'s callbacks.
hid_t core_access(H5Writer::Image* image) {
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5FD_file_image_callbacks_t callbacks{image_malloc, image_memcpy, image_realloc, image_free,
                                        udata_copy,   udata_free,   image};
  if (fapl >= 0 && H5Pset_fapl_core(fapl, 1 << 20, 0) >= 0 &&
      H5Pset_file_image_callbacks(fapl, &callbacks) >= 0)
    return fapl;
  if (fapl >= 0) H5Pclose(fapl);
  return -1;
}

// The reservation's margin over the datasets' bytes: HDF5's metadata (the superblock, a few
// hundred bytes an object) and its allocation blocks.
constexpr std::size_t kMetadataMargin = std::size_t(1) << 16;
std::size_t reservation(std::size_t data_bytes) {
  return data_bytes + data_bytes / 64 + kMetadataMargin;
}

// Reserves the first `bytes` of fd's file on disk, its size kept: 0, or the failure's errno.
int reserve(int fd, std::size_t bytes) {
  return ::fallocate(fd, FALLOC_FL_KEEP_SIZE, 0, off_t(bytes)) == 0 ? 0 : errno;
}

H5Error no_room(const std::string& what, int err, std::size_t bytes) {
  return H5Error(what + ": cannot write (" + std::strerror(err) + "; the file needs " +
                 std::to_string(bytes) + " bytes); the partial file is removed");
}

}  // namespace

// HDF5 itself never meets a full disk (a close that fails there leaves the file open inside the
// library, whose clean-up at exit then crashes), and a failed write is reported where it happens,
// with the reason. So the file is either built in memory (HDF5's core driver, no backing store)
// and written out by commit() with plain checked writes, or, when the writer knows how much it
// will write, written by HDF5 straight into space reserved for it beforehand (reserve_on_disk).
// The partial file is opened here, so that an unwritable folder is reported before any work.
H5Writer::H5Writer(std::string path, std::size_t data_bytes)
    : path_(std::move(path)), partial_(path_ + ".partial") {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors are reported by exceptions here
  // O_NOFOLLOW: a symbolic link put at the partial name is refused, never written through.
  fd_ = ::open(partial_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC, 0644);
  check(fd_ >= 0, partial_ + ": cannot create the file (" + std::strerror(errno) +
                      "; does the folder exist, is it writable?)");
  try {
    if (data_bytes > 0 && reserve_on_disk(data_bytes)) return;
    Handle fapl{core_access(&image_), H5Pclose};
    check(fapl.id >= 0, partial_ + ": cannot set up the in-memory file");
    file_ = H5Fcreate(partial_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.id);
    check(file_ >= 0, partial_ + ": cannot create the in-memory HDF5 file");
  } catch (...) {
    if (file_ >= 0) H5Fclose(hid_t(file_));
    ::close(fd_);
    std::remove(partial_.c_str());
    throw;
  }
}

// The file on disk: an empty HDF5 file (made in memory) is written into the partial file with
// checked writes, the space for the datasets is allocated behind it (fallocate, the size kept),
// and HDF5 opens that file and writes into it: what it writes lies in the reserved space, so it
// never meets a full disk. False where the file system cannot reserve space (the caller then
// builds the file in memory); a disk too small is an H5Error, before HDF5 has the file.
bool H5Writer::reserve_on_disk(std::size_t data_bytes) {
  std::vector<char> empty;
  {
    Image image;
    Handle fapl{core_access(&image), H5Pclose};
    check(fapl.id >= 0, partial_ + ": cannot set up the in-memory file");
    Handle file{H5Fcreate(partial_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.id), H5Fclose};
    check(file.id >= 0 && H5Fflush(file.id, H5F_SCOPE_GLOBAL) >= 0,
          partial_ + ": cannot create the in-memory HDF5 file");
    const ssize_t size = H5Fget_file_image(file.id, nullptr, 0);
    check(size > 0, partial_ + ": cannot take the file's image");
    empty.resize(std::size_t(size));
    check(H5Fget_file_image(file.id, empty.data(), empty.size()) == size,
          partial_ + ": cannot take the file's image");
  }
  const std::size_t total = empty.size() + reservation(data_bytes);
  if (const int err = reserve(fd_, total)) {
    // Only a disk (or quota) too small is an error; a file system that cannot reserve space
    // (EOPNOTSUPP, ENOSYS, or whatever else it answers) gets the file built in memory.
    if (err != ENOSPC && err != EDQUOT && err != EFBIG) return false;
    throw no_room(partial_, err, total);
  }
  write_all(fd_, empty.data(), empty.size(), partial_);
  Handle fapl{H5Pcreate(H5P_FILE_ACCESS), H5Pclose};
  // The partial file is this writer's alone: no lock (which some parallel file systems refuse).
  check(fapl.id >= 0 && H5Pset_fapl_sec2(fapl.id) >= 0 && H5Pset_file_locking(fapl.id, 0, 1) >= 0,
        partial_ + ": cannot set up the file's access");
  file_ = H5Fopen(partial_.c_str(), H5F_ACC_RDWR, fapl.id);
  check(file_ >= 0, partial_ + ": cannot open the HDF5 file it has just written");
  // The file HDF5 opened by name must be the one created above (not one put in its place).
  void* handle = nullptr;
  struct stat mine {};
  struct stat theirs {};
  check(H5Fget_vfd_handle(hid_t(file_), fapl.id, &handle) >= 0 && handle &&
            ::fstat(fd_, &mine) == 0 && ::fstat(*static_cast<int*>(handle), &theirs) == 0 &&
            mine.st_dev == theirs.st_dev && mine.st_ino == theirs.st_ino,
        partial_ + ": the file was replaced while it was being opened");
  reserved_ = total;
  return true;
}

H5Writer::~H5Writer() {
  if (file_ >= 0) H5Fclose(hid_t(file_));
  if (fd_ >= 0) {  // not committed: no partial file stays behind
    ::close(fd_);
    std::remove(partial_.c_str());
  }
}

// A file on disk: the space reserved must hold what the file has allocated (HDF5's end of
// address space, the metadata not yet written included), this dataset and a metadata margin; where
// it does not (more datasets than the writer was told of), more is reserved before HDF5 writes.
void H5Writer::reserve_for(std::size_t bytes) {
  if (reserved_ == 0) return;
  hsize_t size = 0;
  check(H5Fget_filesize(hid_t(file_), &size) >= 0, partial_ + ": cannot read the file's size");
  const std::size_t need = std::size_t(size) + bytes + kMetadataMargin;
  if (need <= reserved_) return;
  const std::size_t more = std::max(need, reserved_ + reserved_ / 8);
  if (const int err = reserve(fd_, more)) throw no_room(partial_, err, more);
  reserved_ = more;
}

void H5Writer::write(const std::string& name, const std::vector<double>& data,
                     const std::vector<std::size_t>& dims) {
  reserve_for(data.size() * sizeof(double));
  write_dataset(hid_t(file_), path_, name, data.data(), data.size(), dims, H5T_NATIVE_DOUBLE);
}

void H5Writer::write_int(const std::string& name, const std::vector<long long>& data,
                         const std::vector<std::size_t>& dims) {
  reserve_for(data.size() * sizeof(long long));
  write_dataset(hid_t(file_), path_, name, data.data(), data.size(), dims, H5T_NATIVE_LLONG);
}

void H5Writer::write_attr(const std::string& object, const std::string& name, double value) {
  Handle space{H5Screate(H5S_SCALAR), H5Sclose};
  Handle attr{H5Acreate_by_name(hid_t(file_), object.c_str(), name.c_str(), H5T_NATIVE_DOUBLE,
                                space.id, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose};
  check(attr.id >= 0, path_ + ": cannot create attribute '" + name + "' on '" + object + "'");
  check(H5Awrite(attr.id, H5T_NATIVE_DOUBLE, &value) >= 0,
        path_ + ": cannot write attribute '" + name + "'");
}

void H5Writer::write_attr(const std::string& object, const std::string& name,
                          const std::string& value) {
  Handle type{H5Tcopy(H5T_C_S1), H5Tclose};
  H5Tset_size(type.id, std::max<std::size_t>(value.size(), 1));
  Handle space{H5Screate(H5S_SCALAR), H5Sclose};
  Handle attr{H5Acreate_by_name(hid_t(file_), object.c_str(), name.c_str(), type.id, space.id,
                                H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose};
  check(attr.id >= 0, path_ + ": cannot create attribute '" + name + "' on '" + object + "'");
  std::string padded = value.empty() ? std::string(1, '\0') : value;
  check(H5Awrite(attr.id, type.id, padded.data()) >= 0,
        path_ + ": cannot write attribute '" + name + "'");
}

void H5Writer::commit() {
  check(file_ >= 0 && fd_ >= 0, path_ + ": commit() called twice");
  check(H5Fflush(hid_t(file_), H5F_SCOPE_GLOBAL) >= 0, partial_ + ": flush failed");
  if (reserved_ > 0) {  // the datasets are in the file; what is left of the reservation is freed
    const herr_t closed = H5Fclose(hid_t(file_));
    file_ = -1;
    check(closed >= 0, partial_ + ": cannot close the HDF5 file");
    // A truncation to its own size frees the blocks reserved past the end (ext4 frees none of
    // them for a hole punched there).
    struct stat st {};
    if (::fstat(fd_, &st) == 0) (void)::ftruncate(fd_, st.st_size);
  } else {
    const ssize_t size = H5Fget_file_image(hid_t(file_), nullptr, 0);
    check(size > 0, partial_ + ": cannot take the file's image");
    // The image is the first `size` bytes of the driver's memory: written from there, no copy
    // (a file of the whole grid's fields on the rank that writes it). Should the library ever
    // keep it elsewhere, its own copy is taken instead.
    std::vector<char> copy;
    const char* bytes = static_cast<const char*>(image_.data);
    if (!bytes || image_.size < std::size_t(size)) {
      copy.resize(std::size_t(size));
      check(H5Fget_file_image(hid_t(file_), copy.data(), copy.size()) == size,
            partial_ + ": cannot take the file's image");
      bytes = copy.data();
    }
    write_all(fd_, bytes, std::size_t(size), partial_);
    H5Fclose(hid_t(file_));
    file_ = -1;
  }
  const int closed = ::close(fd_);
  fd_ = -1;
  if (closed != 0) {
    const std::string why = std::strerror(errno);
    std::remove(partial_.c_str());
    throw H5Error(partial_ + ": cannot close (" + why + "); the partial file is removed");
  }
  check(std::rename(partial_.c_str(), path_.c_str()) == 0,
        partial_ + ": cannot rename to " + path_);
}

H5Reader::H5Reader(const std::string& path) : path_(path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  check(file_ >= 0, path + ": cannot open as HDF5 (missing, or not an HDF5 file)");
}

H5Reader::~H5Reader() {
  if (file_ >= 0) H5Fclose(hid_t(file_));
}

bool H5Reader::exists(const std::string& name) const {
  // H5Lexists needs each intermediate link to exist; walk the path.
  std::string partial;
  std::size_t start = name.front() == '/' ? 1 : 0;
  while (start <= name.size()) {
    const std::size_t end = name.find('/', start);
    partial.push_back('/');
    partial.append(name, start, end == std::string::npos ? std::string::npos : end - start);
    if (H5Lexists(hid_t(file_), partial.c_str(), H5P_DEFAULT) <= 0) return false;
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return true;
}

std::vector<double> H5Reader::read(const std::string& name, std::vector<std::size_t>* dims) const {
  return read_dataset<double>(hid_t(file_), path_, name, dims, H5T_NATIVE_DOUBLE);
}

std::vector<long long> H5Reader::read_int(const std::string& name,
                                          std::vector<std::size_t>* dims) const {
  return read_dataset<long long>(hid_t(file_), path_, name, dims, H5T_NATIVE_LLONG);
}

bool H5Reader::exists_attr(const std::string& object, const std::string& name) const {
  return H5Aexists_by_name(hid_t(file_), object.c_str(), name.c_str(), H5P_DEFAULT) > 0;
}

double H5Reader::read_attr(const std::string& object, const std::string& name) const {
  Handle attr{H5Aopen_by_name(hid_t(file_), object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose};
  check(attr.id >= 0, path_ + ": no attribute '" + name + "' on '" + object + "'");
  double v = 0;
  check(H5Aread(attr.id, H5T_NATIVE_DOUBLE, &v) >= 0, path_ + ": cannot read '" + name + "'");
  return v;
}

std::string H5Reader::read_attr_string(const std::string& object, const std::string& name) const {
  Handle attr{H5Aopen_by_name(hid_t(file_), object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose};
  check(attr.id >= 0, path_ + ": no attribute '" + name + "' on '" + object + "'");
  Handle type{H5Aget_type(attr.id), H5Tclose};
  std::string v(H5Tget_size(type.id), '\0');
  check(H5Aread(attr.id, type.id, v.data()) >= 0, path_ + ": cannot read '" + name + "'");
  while (!v.empty() && v.back() == '\0')
    v.pop_back();
  return v;
}

}  // namespace thinfsi::common