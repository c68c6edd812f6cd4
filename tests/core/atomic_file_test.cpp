#include "vdt/core/atomic_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>

#include "support/temp_dir.hpp"
#include "vdt/core/error.hpp"
#include "vdt/core/json_reader.hpp"

namespace vdt {
namespace {

TEST(AtomicFile, WritesAndReplacesWithoutLeavingTemporaries) {
  const test::TempDir dir;
  const std::string path = dir.file("out.txt");
  write_file_atomically(path, "first");
  write_file_atomically(path, "second, longer");
  EXPECT_EQ(read_text_file(path), "second, longer");
  int files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path()))
    ++files;
  EXPECT_EQ(files, 1);
}

TEST(AtomicFile, UnwritableDirectoryThrowsWithThePath) {
  try {
    write_file_atomically("/nonexistent-dir/x.json", "x");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.json"), std::string::npos);
  }
}

class AtomicFileDir : public ::testing::Test {
 protected:
  std::string p(const std::string& name) const { return (dir_ / name).string(); }
  int count_files() const {
    int n = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir_))
      ++n;
    return n;
  }
  test::TempDir temp_dir_;  // removed with the fixture
  const std::filesystem::path dir_ = temp_dir_.path();
};

// Issue 18, defect 3: a symlink at the output is replaced, its target untouched.
TEST_F(AtomicFileDir, ASymlinkAtTheTargetIsReplacedNotFollowed) {
  write_file_atomically(p("victim"), "precious");
  std::filesystem::create_symlink(p("victim"), p("out.png"));
  write_file_atomically(p("out.png"), "new");
  EXPECT_EQ(read_text_file(p("victim")), "precious");
  EXPECT_FALSE(std::filesystem::is_symlink(p("out.png")));
  EXPECT_EQ(read_text_file(p("out.png")), "new");
  // A symlink at the old predictable temporary name is no trap either.
  std::filesystem::create_symlink(p("victim"), p("x.tmp." + std::to_string(::getpid())));
  write_file_atomically(p("x"), "y");
  EXPECT_EQ(read_text_file(p("victim")), "precious");
}

// Defect 7: a pair changes together or not at all.
TEST_F(AtomicFileDir, APairIsWrittenWholeOrNotAtAll) {
  write_files_atomically({{p("prog.txt"), "old program"}, {p("prog.txt.meta.json"), "old meta"}});
  EXPECT_EQ(read_text_file(p("prog.txt")), "old program");
  EXPECT_EQ(count_files(), 2);

  // The second target cannot be replaced (a non-empty directory is in the way).
  std::filesystem::create_directories(p("blocked.meta.json/inside"));
  write_file_atomically(p("blocked"), "old");
  EXPECT_THROW(write_files_atomically({{p("blocked"), "new"}, {p("blocked.meta.json"), "m"}}),
               InputError);
  EXPECT_EQ(read_text_file(p("blocked")), "old");
  // A first file that did not exist before is removed again.
  EXPECT_THROW(write_files_atomically({{p("fresh"), "new"}, {p("blocked.meta.json"), "m"}}),
               InputError);
  EXPECT_FALSE(std::filesystem::exists(p("fresh")));
  // And no temporary is left behind.
  EXPECT_EQ(count_files(), 4);  // prog.txt, its meta, blocked, blocked.meta.json/
}

TEST_F(AtomicFileDir, AStreamedFileAppearsOnlyOnCommit) {
  write_file_atomically(p("big.json"), "old");
  {
    AtomicFileWriter w(p("big.json"));
    w.write(std::string(300000, 'x'));
    EXPECT_EQ(read_text_file(p("big.json")), "old");
  }  // destroyed without commit: nothing changes, nothing is left
  EXPECT_EQ(read_text_file(p("big.json")), "old");
  EXPECT_EQ(count_files(), 1);
  AtomicFileWriter w(p("big.json"));
  w.write("new ");
  w.write(std::string(300000, 'y'));
  w.commit();
  EXPECT_EQ(read_text_file(p("big.json")).substr(0, 5), "new y");
  EXPECT_EQ(count_files(), 1);
}

// A file written whole beside its target (a recording's PATH.partial) is
// renamed over it by the output rules: a symlink at the target is replaced,
// not written through, a replaced file keeps its permissions, and a FIFO is
// refused (issue 27, items 1, 2 and 9).
TEST_F(AtomicFileDir, AWrittenFileIsRenamedIntoPlaceByTheOutputRules) {
  write_file_atomically(p("elsewhere"), "kept");
  std::filesystem::create_symlink(p("elsewhere"), p("link"));
  write_file_atomically(p("link.partial"), "new");
  rename_into_place(p("link.partial"), p("link"));
  EXPECT_FALSE(std::filesystem::is_symlink(p("link")));
  EXPECT_EQ(read_text_file(p("link")), "new");
  EXPECT_EQ(read_text_file(p("elsewhere")), "kept");

  ASSERT_EQ(::chmod(p("elsewhere").c_str(), 0600), 0);
  write_file_atomically(p("elsewhere.partial"), "newer");
  rename_into_place(p("elsewhere.partial"), p("elsewhere"));
  EXPECT_EQ(std::filesystem::status(p("elsewhere")).permissions() & std::filesystem::perms::all,
            std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);

  ASSERT_EQ(::mkfifo(p("fifo").c_str(), 0600), 0);
  write_file_atomically(p("fifo.partial"), "x");
  EXPECT_THROW(rename_into_place(p("fifo.partial"), p("fifo")), InputError);
  EXPECT_TRUE(std::filesystem::is_fifo(p("fifo")));
}

}  // namespace
}  // namespace vdt
