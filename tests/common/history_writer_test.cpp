#include "demfdm/common/history_writer.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace demfdm {
namespace {

// Runs `child` in a forked process; `child` ends by calling kill_self() while its writers are alive, so no
// destructor and no HDF5 close runs, the way a run killed by the operator or the OOM killer ends.
// Returns true when the child died of SIGKILL.
template <typename F>
bool run_and_kill(F&& child) {
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    child();
    _exit(99);  // child forgot to kill itself: reported as failure
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
}

[[noreturn]] void kill_self() {
  raise(SIGKILL);
  _exit(98);
}

std::vector<double> column(const std::string& path, const std::string& dataset) {
  return H5File::open_read_only(path).read_real_dataset(dataset);
}

TEST(HistoryWriter, KilledRunKeepsRowsUpToTheLastFlush) {
  const std::string path = "history_killed.h5";
  ASSERT_TRUE(run_and_kill([&] {
    H5File file = H5File::create(path);
    HistoryWriter history(file, "/history", {"time", "stress"}, {.chunk_rows = 64, .flush_every_rows = 100});
    for (int i = 0; i < 250; ++i) history.append({0.5 * i, -2.0 * i});
    kill_self();
  }));
  const auto time = column(path, "/history/time");
  const auto stress = column(path, "/history/stress");
  ASSERT_EQ(time.size(), 200u);  // rows 200..249 were still in memory
  ASSERT_EQ(stress.size(), 200u);
  for (std::size_t i = 0; i < time.size(); ++i) {
    EXPECT_EQ(time[i], 0.5 * static_cast<double>(i));
    EXPECT_EQ(stress[i], -2.0 * static_cast<double>(i));
  }
  EXPECT_EQ(H5File::open_read_only(path).read_string_attribute("/history", "columns"), "time,stress");
  std::remove(path.c_str());
}

TEST(HistoryWriter, ExplicitFlushMakesEveryRowSurviveAKill) {
  const std::string path = "history_flushed.h5";
  ASSERT_TRUE(run_and_kill([&] {
    H5File file = H5File::create(path);
    HistoryWriter history(file, "/history", {"cycle"}, {.deflate_level = 4, .flush_every_rows = 1000});
    for (int i = 0; i < 37; ++i) history.append({static_cast<double>(i)});
    history.flush();
    for (int i = 37; i < 50; ++i) history.append({static_cast<double>(i)});  // buffered, never written
    kill_self();
  }));
  const H5File file = H5File::open_read_only(path);
  EXPECT_EQ(file.read_real_dataset("/history/cycle").size(), 37u);
  EXPECT_EQ(file.read_real_dataset("/history/cycle").back(), 36.0);
  std::remove(path.c_str());
}

TEST(HistoryWriter, SecondReadOnlyHandleSeesFlushedRows) {
  const std::string path = "history_second_handle.h5";
  H5File file = H5File::create(path);
  HistoryWriter history(file, "/run/history", {"t"}, {.flush_every_rows = 10});
  for (int i = 0; i < 25; ++i) history.append({static_cast<double>(i)});
  EXPECT_EQ(history.rows_on_disk(), 20u);
  EXPECT_EQ(history.rows_appended(), 25u);
  {
    const H5File reader = H5File::open_read_only(path);
    EXPECT_EQ(reader.read_real_dataset("/run/history/t").size(), 20u);
  }
  history.flush();
  {
    const H5File reader = H5File::open_read_only(path);
    EXPECT_EQ(reader.read_real_dataset("/run/history/t").size(), 25u);
  }
}

TEST(HistoryWriter, DestructorFlushesAndWriterMayOutliveTheFileObject) {
  const std::string path = "history_outlive.h5";
  {
    std::optional<HistoryWriter> history;
    {
      H5File file = H5File::create(path);
      history.emplace(file, "/h", std::vector<std::string>{"a", "b", "c"});
      history->append({1.0, 2.0, 3.0});
    }  // H5File object gone; the writer keeps the file open
    history->append({4.0, 5.0, 6.0});
  }
  EXPECT_EQ(column(path, "/h/a"), (std::vector<double>{1.0, 4.0}));
  EXPECT_EQ(column(path, "/h/c"), (std::vector<double>{3.0, 6.0}));
  std::remove(path.c_str());
}

TEST(HistoryWriter, CompressedColumnsUseDeflateAndChunks) {
  const std::string path = "history_deflate.h5";
  {
    H5File file = H5File::create(path);
    HistoryWriter history(file, "/h", {"x"}, {.chunk_rows = 128, .deflate_level = 6});
    for (int i = 0; i < 1000; ++i) history.append({1.0});
  }
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t d = H5Dopen2(f, "/h/x", H5P_DEFAULT);
  const hid_t dcpl = H5Dget_create_plist(d);
  EXPECT_EQ(H5Pget_layout(dcpl), H5D_CHUNKED);
  hsize_t chunk = 0;
  H5Pget_chunk(dcpl, 1, &chunk);
  EXPECT_EQ(chunk, 128u);
  ASSERT_EQ(H5Pget_nfilters(dcpl), 1);
  unsigned flags = 0;
  size_t n = 1;
  unsigned level = 0;
  EXPECT_EQ(H5Pget_filter2(dcpl, 0, &flags, &n, &level, 0, nullptr, nullptr), H5Z_FILTER_DEFLATE);
  EXPECT_EQ(level, 6u);
  // 1000 equal doubles compress far below their raw 8000 bytes.
  EXPECT_LT(H5Dget_storage_size(d), 2000u);
  H5Pclose(dcpl);
  H5Dclose(d);
  H5Fclose(f);
  EXPECT_EQ(column(path, "/h/x").size(), 1000u);
  std::remove(path.c_str());
}

TEST(HistoryWriter, RejectsBadColumnsAndRows) {
  const std::string path = "history_bad.h5";
  H5File file = H5File::create(path);
  EXPECT_THROW(HistoryWriter(file, "/h1", {}), H5Error);
  EXPECT_THROW(HistoryWriter(file, "/h2", {"a", "a"}), H5Error);
  EXPECT_THROW(HistoryWriter(file, "/h3", {"a/b"}), H5Error);
  EXPECT_THROW(HistoryWriter(file, "/h4", {"a"}, {.flush_every_rows = 0}), H5Error);
  HistoryWriter history(file, "/h", {"a", "b"});
  try {
    history.append({1.0});
    ADD_FAILURE() << "short row accepted";
  } catch (const H5Error& e) {
    EXPECT_NE(std::string(e.what()).find("row has 1 values, expected 2 columns"), std::string::npos) << e.what();
  }
  EXPECT_EQ(history.rows_appended(), 0u);
}

}  // namespace
}  // namespace demfdm
