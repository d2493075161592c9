// Minimal HDF5 writing and reading (C API) for results, time series and checkpoints.
//
// H5Writer writes into "<path>.partial" and renames it to `path` in commit(), so a crash or an
// error mid-write never leaves a half-written file under the final name, and never destroys the
// file that was there before. A writer destroyed without commit() removes its partial file. HDF5
// itself never meets a full disk (h5.cpp): either the file is built in memory and written by
// commit() with checked writes, or, for a writer told how much it will write, the disk space is
// reserved first and the datasets go straight to the file, so that a process holds one dataset at
// a time instead of the whole file. Either way a full disk is an H5Error naming the file and the
// reason, and leaves no partial file.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace thinfsi::common {

class H5Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class H5Writer {
 public:
  // `data_bytes` > 0: the datasets will hold about that many bytes in all; the file's space is
  // then reserved on disk first (a disk too small for it is an H5Error here, before anything is
  // written) and each write() goes to the file. 0, or a file system that cannot reserve space:
  // the file is built in memory and written out by commit().
  explicit H5Writer(std::string path, std::size_t data_bytes = 0);
  ~H5Writer();
  H5Writer(const H5Writer&) = delete;
  H5Writer& operator=(const H5Writer&) = delete;

  // Dataset `name` ("group/sub/data"; groups are created) of shape `dims` (row-major, the last
  // index fastest). data.size() must equal the product of dims.
  void write(const std::string& name, const std::vector<double>& data,
             const std::vector<std::size_t>& dims);
  void write_int(const std::string& name, const std::vector<long long>& data,
                 const std::vector<std::size_t>& dims);
  // Attributes on an object ("/" is the file itself; the object must exist).
  void write_attr(const std::string& object, const std::string& name, double value);
  void write_attr(const std::string& object, const std::string& name, const std::string& value);

  void commit();  // flush, close and rename into place
  const std::string& path() const { return path_; }
  bool writes_to_disk() const { return reserved_ > 0; }  // space reserved, datasets in the file

  // The memory HDF5's core driver builds the file in (h5.cpp).
  struct Image {
    void* data = nullptr;
    std::size_t size = 0;
  };

 private:
  std::string path_, partial_;
  Image image_;
  long long file_ = -1;
  int fd_ = -1;               // the partial file (written by commit() when built in memory)
  std::size_t reserved_ = 0;  // bytes reserved on disk: the datasets are written to the file

  bool reserve_on_disk(std::size_t data_bytes);
  void reserve_for(std::size_t bytes);  // before a dataset of that many bytes is written
};

// Reads what H5Writer wrote.
class H5Reader {
 public:
  explicit H5Reader(const std::string& path);
  ~H5Reader();
  H5Reader(const H5Reader&) = delete;
  H5Reader& operator=(const H5Reader&) = delete;

  bool exists(const std::string& name) const;
  std::vector<double> read(const std::string& name, std::vector<std::size_t>* dims = nullptr) const;
  std::vector<long long> read_int(const std::string& name,
                                  std::vector<std::size_t>* dims = nullptr) const;
  bool exists_attr(const std::string& object, const std::string& name) const;
  double read_attr(const std::string& object, const std::string& name) const;
  std::string read_attr_string(const std::string& object, const std::string& name) const;

 private:
  std::string path_;
  long long file_ = -1;
};

}  // namespace thinfsi::common