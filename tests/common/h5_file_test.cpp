#include "demfdm/common/h5_file.hpp"

#include <unistd.h>

#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "demfdm/common/snapshot_group.hpp"

namespace demfdm {
namespace {

// Reads a dataset with the plain C API (independent of H5File's readers).
template <typename T>
std::vector<T> read_with_c_api(const std::string& file, const char* dataset, hid_t memory_type,
                               std::vector<hsize_t>& dims) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(f, 0);
  const hid_t d = H5Dopen2(f, dataset, H5P_DEFAULT);
  EXPECT_GE(d, 0);
  const hid_t s = H5Dget_space(d);
  dims.assign(static_cast<std::size_t>(H5Sget_simple_extent_ndims(s)), 0);
  H5Sget_simple_extent_dims(s, dims.data(), nullptr);
  hsize_t count = 1;
  for (const hsize_t n : dims) count *= n;
  std::vector<T> values(count);
  EXPECT_GE(H5Dread(d, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), 0);
  H5Sclose(s);
  H5Dclose(d);
  H5Fclose(f);
  return values;
}

std::string read_string_attribute_with_c_api(const std::string& file, const char* object, const char* name) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t o = H5Oopen(f, object, H5P_DEFAULT);
  const hid_t a = H5Aopen(o, name, H5P_DEFAULT);
  const hid_t t = H5Aget_type(a);
  std::string value(H5Tget_size(t), '\0');
  EXPECT_GE(H5Aread(a, t, value.data()), 0);
  H5Tclose(t);
  H5Aclose(a);
  H5Oclose(o);
  H5Fclose(f);
  return value.substr(0, value.find('\0'));
}

TEST(H5File, WholeDatasetsRoundTripThroughTheCApi) {
  const std::string path = "h5_round_trip.h5";
  const std::vector<double> xy = {0.0, 1.0, 2.5, -3.0, 1e-300, 6.02e23};
  const std::vector<std::int64_t> ids = {1, -2, 9007199254740993LL};
  const std::vector<std::int32_t> quads = {0, 1, 2, 3, 1, 4, 5, 2};
  const std::vector<std::uint8_t> flags = {0, 1, 255};
  {
    H5File file = H5File::create(path);
    file.write_dataset("/snapshots/000001/position", xy, {3, 2});
    file.write_dataset("/ids", ids);
    file.write_dataset("/mesh/quads", quads, {2, 4});
    file.write_dataset("/flags", flags);
  }
  std::vector<hsize_t> dims;
  EXPECT_EQ(read_with_c_api<double>(path, "/snapshots/000001/position", H5T_NATIVE_DOUBLE, dims), xy);
  EXPECT_EQ(dims, (std::vector<hsize_t>{3, 2}));
  EXPECT_EQ(read_with_c_api<std::int64_t>(path, "/ids", H5T_NATIVE_INT64, dims), ids);
  EXPECT_EQ(dims, (std::vector<hsize_t>{3}));
  EXPECT_EQ(read_with_c_api<std::int32_t>(path, "/mesh/quads", H5T_NATIVE_INT32, dims), quads);
  EXPECT_EQ(dims, (std::vector<hsize_t>{2, 4}));
  EXPECT_EQ(read_with_c_api<std::uint8_t>(path, "/flags", H5T_NATIVE_UINT8, dims), flags);

  // And through H5File's own readers.
  const H5File file = H5File::open_read_only(path);
  EXPECT_EQ(file.read_real_dataset("/snapshots/000001/position"), xy);
  EXPECT_EQ(file.dataset_dims("/mesh/quads"), (H5Dims{2, 4}));
  EXPECT_EQ(file.read_integer_dataset("/ids"), ids);
  EXPECT_TRUE(file.exists("/snapshots/000001"));
  EXPECT_TRUE(file.exists("/snapshots/000001/position"));
  EXPECT_FALSE(file.exists("/snapshots/000002/position"));
  EXPECT_FALSE(file.exists("/nothing"));
  std::remove(path.c_str());
}

TEST(H5File, EmptyDatasetsAreAllowed) {
  const std::string path = "h5_empty.h5";
  {
    H5File file = H5File::create(path);
    file.write_dataset("/none", std::span<const double>{}, {0, 2});
  }
  const H5File file = H5File::open_read_only(path);
  EXPECT_EQ(file.dataset_dims("/none"), (H5Dims{0, 2}));
  EXPECT_TRUE(file.read_real_dataset("/none").empty());
  std::remove(path.c_str());
}

TEST(H5File, AttributesOnFileGroupAndDataset) {
  const std::string path = "h5_attributes.h5";
  {
    H5File file = H5File::create(path);
    file.set_string_attribute("/", "code_version", "demfdm 0.1.0");
    file.ensure_group("/history");
    file.set_integer_attribute("/history", "rows", 42);
    file.write_dataset("/radius", std::vector<double>{0.01, 0.02});
    file.set_real_attribute("/radius", "scale", 0.5);
    file.set_real_attribute("/radius", "scale", 0.25);  // replaced
  }
  EXPECT_EQ(read_string_attribute_with_c_api(path, "/", "code_version"), "demfdm 0.1.0");
  const H5File file = H5File::open_read_only(path);
  EXPECT_EQ(file.read_string_attribute("/", "code_version"), "demfdm 0.1.0");
  EXPECT_EQ(file.read_integer_attribute("/history", "rows"), 42);
  EXPECT_EQ(file.read_real_attribute("/radius", "scale"), 0.25);
  EXPECT_TRUE(file.has_attribute("/radius", "scale"));
  EXPECT_FALSE(file.has_attribute("/radius", "offset"));
  EXPECT_FALSE(file.has_attribute("/missing", "scale"));
  std::remove(path.c_str());
}

TEST(H5File, LongTextGoesToAStringDataset) {
  const std::string path = "h5_long_text.h5";
  std::string text;
  for (int i = 0; i < 20000; ++i) text += "line " + std::to_string(i) + "\n";
  ASSERT_GT(text.size(), H5File::kMaxStringAttributeBytes);
  {
    H5File file = H5File::create(path);
    EXPECT_THROW(file.set_string_attribute("/", "scenario", text), H5Error);
    file.write_string_dataset("/scenario_text", text);
    file.write_string_dataset("/empty_text", "");
  }
  const H5File file = H5File::open_read_only(path);
  EXPECT_EQ(file.read_string_dataset("/scenario_text"), text);
  EXPECT_EQ(file.read_string_dataset("/empty_text"), "");
  std::remove(path.c_str());
}

TEST(H5File, ErrorsNameFileAndObjectAndHdf5PrintsNothing) {
  const std::string path = "h5_errors.h5";
  testing::internal::CaptureStderr();
  std::string missing_file;
  std::string duplicate;
  std::string missing_dataset;
  std::string bad_dims;
  try {
    H5File::open_read_only("does_not_exist.h5");
  } catch (const H5Error& e) {
    missing_file = e.what();
  }
  {
    H5File file = H5File::create(path);
    file.write_dataset("/a/x", std::vector<double>{1.0});
    try {
      file.write_dataset("/a/x", std::vector<double>{2.0});
    } catch (const H5Error& e) {
      duplicate = e.what();
    }
    try {
      file.read_real_dataset("/a/y");
    } catch (const H5Error& e) {
      missing_dataset = e.what();
    }
    try {
      file.write_dataset("/a/z", std::vector<double>{1.0, 2.0, 3.0}, {2, 2});
    } catch (const H5Error& e) {
      bad_dims = e.what();
    }
    EXPECT_THROW(file.write_dataset("relative", std::vector<double>{1.0}), H5Error);
    EXPECT_THROW(file.ensure_group("/a/x"), H5Error);  // a dataset, not a group
  }
  const std::string printed = testing::internal::GetCapturedStderr();
  EXPECT_EQ(printed, "") << "HDF5 printed its error stack";
  EXPECT_NE(missing_file.find("cannot open file for reading in file 'does_not_exist.h5'"), std::string::npos)
      << missing_file;
  EXPECT_NE(duplicate.find("cannot write dataset '/a/x' in file 'h5_errors.h5'"), std::string::npos) << duplicate;
  EXPECT_NE(missing_dataset.find("dataset '/a/y' in file 'h5_errors.h5'"), std::string::npos) << missing_dataset;
  EXPECT_NE(bad_dims.find("dims hold 4 values but 3 were given"), std::string::npos) << bad_dims;
  std::remove(path.c_str());
}

TEST(H5File, TruncatedOrForeignFilesGiveH5Error) {
  const std::string path = "h5_truncated.h5";
  {
    H5File file = H5File::create(path);
    file.write_dataset("/x", std::vector<double>(10000, 1.0));
  }
  ASSERT_EQ(truncate(path.c_str(), 1000), 0);
  EXPECT_THROW(
      {
        const H5File file = H5File::open_read_only(path);
        file.read_real_dataset("/x");
      },
      H5Error);
  {
    std::FILE* out = std::fopen(path.c_str(), "wb");
    std::fputs("not an HDF5 file at all", out);
    std::fclose(out);
  }
  EXPECT_THROW(H5File::open_read_only(path), H5Error);
  std::remove(path.c_str());
}

TEST(H5File, MoveTransfersOwnershipAndCloseIsFinal) {
  const std::string path = "h5_move.h5";
  H5File first = H5File::create(path);
  H5File second = std::move(first);
  EXPECT_FALSE(first.is_open());  // NOLINT(bugprone-use-after-move): moved-from state is specified
  EXPECT_TRUE(second.is_open());
  second.write_dataset("/x", std::vector<double>{1.0});
  second.close();
  EXPECT_FALSE(second.is_open());
  EXPECT_THROW(second.flush(), H5Error);
  EXPECT_EQ(H5File::open_read_only(path).read_real_dataset("/x"), std::vector<double>{1.0});
  std::remove(path.c_str());
}

TEST(SnapshotGroup, PathsAndAttributes) {
  EXPECT_EQ(snapshot_group_path(0), "/snapshots/000000");
  EXPECT_EQ(snapshot_group_path(42), "/snapshots/000042");
  EXPECT_EQ(snapshot_group_path(1234567), "/snapshots/1234567");
  const std::string path = "h5_snapshot.h5";
  {
    H5File file = H5File::create(path);
    const std::string group = create_snapshot_group(file, 3, 0.125, 5000);
    EXPECT_EQ(group, "/snapshots/000003");
    file.write_dataset(group + "/radius", std::vector<double>{0.01});
    EXPECT_THROW(create_snapshot_group(file, 3, 0.25, 6000), H5Error);
  }
  const H5File file = H5File::open_read_only(path);
  EXPECT_EQ(file.read_real_attribute("/snapshots/000003", "time"), 0.125);
  EXPECT_EQ(file.read_integer_attribute("/snapshots/000003", "cycle"), 5000);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace demfdm
