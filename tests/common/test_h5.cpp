// HDF5 output: round trip, and a failed write never replaces the previous file.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "common/h5.hpp"

namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("thinfsi_test_" + name)).string();
}

TEST(H5, WritesAndReadsDatasetsAndAttributes) {
  const std::string path = temp_path("roundtrip.h5");
  {
    thinfsi::common::H5Writer w(path);
    w.write("fields/rho", {1, 2, 3, 4, 5, 6}, {2, 3});
    w.write_int("steps", {7, 8}, {2});
    w.write_attr("/", "time", 0.125);
    w.write_attr("fields/rho", "units", std::string("kg/m^3"));
    w.commit();
  }
  thinfsi::common::H5Reader r(path);
  std::vector<std::size_t> dims;
  EXPECT_EQ(r.read("fields/rho", &dims), (std::vector<double>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(dims, (std::vector<std::size_t>{2, 3}));
  EXPECT_EQ(r.read_int("steps"), (std::vector<long long>{7, 8}));
  EXPECT_DOUBLE_EQ(r.read_attr("/", "time"), 0.125);
  EXPECT_EQ(r.read_attr_string("fields/rho", "units"), "kg/m^3");
  EXPECT_TRUE(r.exists("fields/rho"));
  EXPECT_FALSE(r.exists("fields/p"));
  std::remove(path.c_str());
}

TEST(H5, AnUncommittedWriteLeavesThePreviousFileIntact) {
  const std::string path = temp_path("keep.h5");
  {
    thinfsi::common::H5Writer w(path);
    w.write("x", {1.0}, {1});
    w.commit();
  }
  {
    thinfsi::common::H5Writer w(path);
    w.write("x", {2.0}, {1});
    // destroyed without commit(): as if the run died mid-write
  }
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
  thinfsi::common::H5Reader r(path);
  EXPECT_EQ(r.read("x"), std::vector<double>{1.0});
  std::remove(path.c_str());
}

// commit() writes the image from the core driver's own memory, which grows in steps of 1 MiB:
// a file of several steps, whose datasets end at no step's edge, reads back bit for bit.
TEST(H5, AFileOfManyMegabytesReadsBackExactly) {
  const std::string path = temp_path("large.h5");
  std::vector<std::vector<double>> sets(3, std::vector<double>(200'003));
  for (std::size_t k = 0; k < sets.size(); ++k)
    for (std::size_t n = 0; n < sets[k].size(); ++n)
      sets[k][n] = std::ldexp(double(n * 2654435761u % 1000003u) + 0.1 * double(k), -7);
  {
    thinfsi::common::H5Writer w(path);
    for (std::size_t k = 0; k < sets.size(); ++k)
      w.write("fields/f" + std::to_string(k), sets[k], {sets[k].size()});
    w.write_attr("/", "time", 2.5);
    w.commit();
  }
  EXPECT_GT(std::filesystem::file_size(path), 3u * 200'003u * sizeof(double));
  thinfsi::common::H5Reader r(path);
  for (std::size_t k = 0; k < sets.size(); ++k)
    EXPECT_EQ(r.read("fields/f" + std::to_string(k)), sets[k]) << "dataset " << k;
  EXPECT_EQ(r.read_attr("/", "time"), 2.5);
  std::remove(path.c_str());
}

// A writer told its size reserves the space and writes each dataset to the file as it comes (one
// dataset in memory at a time, not the file): the dataset is in the partial file before commit(),
// and the committed file reads back exactly. Told less than it writes (here only the small
// dataset), it reserves more before the larger one.
TEST(H5, AWriterWithReservedSpaceWritesEachDatasetToTheFile) {
  const std::string path = temp_path("reserved.h5");
  std::vector<double> a(200'003), b(1000);
  for (std::size_t n = 0; n < a.size(); ++n)
    a[n] = std::ldexp(double(n * 2654435761u % 1000003u), -9);
  for (std::size_t n = 0; n < b.size(); ++n)
    b[n] = -double(n) / 3.0;
  {
    thinfsi::common::H5Writer w(path, 8 * b.size());
    if (!w.writes_to_disk()) GTEST_SKIP() << "this file system cannot reserve space (fallocate)";
    w.write("fields/a", a, {a.size()});
    EXPECT_GE(std::filesystem::file_size(path + ".partial"), 8 * a.size())
        << "the dataset is not in the file before commit()";
    w.write("fields/b", b, {10, 100});
    w.write_attr("/", "time", 0.5);
    w.commit();
  }
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_LT(std::size_t(st.st_blocks) * 512, std::size_t(st.st_size) + 16384)
      << "the space reserved past the file's end is not freed";
  thinfsi::common::H5Reader r(path);
  std::vector<std::size_t> dims;
  EXPECT_EQ(r.read("fields/a"), a);
  EXPECT_EQ(r.read("fields/b", &dims), b);
  EXPECT_EQ(dims, (std::vector<std::size_t>{10, 100}));
  EXPECT_EQ(r.read_attr("/", "time"), 0.5);
  {  // uncommitted: the partial file goes, the file before stays
    thinfsi::common::H5Writer w(path, 8);
    w.write("x", {2.0}, {1});
  }
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
  EXPECT_EQ(thinfsi::common::H5Reader(path).read("fields/b"), b);
  std::remove(path.c_str());
}

// More than the disk holds: an error naming the file and the reason before anything is written,
// no partial file left, the file before intact.
TEST(H5, AReservationTheDiskCannotHoldIsAnErrorNamingTheFile) {
  const std::string path = temp_path("too_large.h5");
  {
    thinfsi::common::H5Writer w(path);
    w.write("x", {1.0}, {1});
    w.commit();
  }
  try {
    thinfsi::common::H5Writer w(path, std::size_t(1) << 60);
    FAIL() << "reserving 1 EiB succeeded";
  } catch (const thinfsi::common::H5Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path + ".partial: cannot write ("), std::string::npos) << what;
    EXPECT_NE(what.find("bytes); the partial file is removed"), std::string::npos) << what;
  }
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
  EXPECT_EQ(thinfsi::common::H5Reader(path).read("x"), std::vector<double>{1.0});
  std::remove(path.c_str());
}

TEST(H5, AShapeMismatchIsAnError) {
  thinfsi::common::H5Writer w(temp_path("bad.h5"));
  EXPECT_THROW(w.write("x", {1.0, 2.0}, {3}), thinfsi::common::H5Error);
}

}  // namespace
