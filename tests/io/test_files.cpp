#include <gtest/gtest.h>

#include "helpers.hpp"
#include "io/files.hpp"

using namespace sedonset;

TEST(Files, AtomicWriteLeavesNoTemporary) {
  const auto dir = testkit::temp_dir("atomic");
  write_file_atomic(dir / "a.txt", "first");
  write_file_atomic(dir / "a.txt", "second");
  EXPECT_EQ(read_file(dir / "a.txt"), "second");
  EXPECT_FALSE(std::filesystem::exists(dir / "a.txt.part"));
}

TEST(Files, StreamingFileAppearsOnlyWhenCommitted) {
  const auto dir = testkit::temp_dir("stream");
  {
    StreamingFile f(dir / "ts.csv");
    f.stream() << "t\n1\n";
    EXPECT_FALSE(std::filesystem::exists(dir / "ts.csv"));
    f.commit();
  }
  EXPECT_EQ(read_file(dir / "ts.csv"), "t\n1\n");
  {
    StreamingFile g(dir / "other.csv");
    g.stream() << "partial";
  }  // never committed: the final name never holds a partial file
  EXPECT_FALSE(std::filesystem::exists(dir / "other.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "other.csv.part"));
}

TEST(Files, UnwritableFolderIsAClearError) {
  EXPECT_THROW(write_file_atomic("/nonexistent-folder/x.txt", "x"), std::runtime_error);
}
