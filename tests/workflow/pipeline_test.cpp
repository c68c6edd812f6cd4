// Files that belong together change together: a pair written over old
// contents, and a failing rename puts the first file's old contents back.

#include "vdt/workflow/pipeline.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "support/temp_dir.hpp"
#include "vdt/core/atomic_file.hpp"
#include "vdt/core/error.hpp"
#include "vdt/core/json_reader.hpp"

namespace vdt {
namespace {

namespace fs = std::filesystem;

TEST(Pipeline, WritesFilesTogetherOrNotAtAll) {
  const test::TempDir dir;
  const std::string a = dir.file("prog.txt"), b = dir.file("prog.txt.meta.json");
  write_files_atomically({{a, "one\n"}, {b, "{}\n"}});
  EXPECT_EQ(read_text_file(a), "one\n");
  EXPECT_EQ(read_text_file(b), "{}\n");
  // The second target is a directory: its rename fails, and the first file
  // keeps its old contents; no temporary file is left behind.
  const std::string c = dir.file("blocked");
  fs::create_directories(fs::path(c) / "inside");
  EXPECT_THROW(write_files_atomically({{a, "two\n"}, {c, "x"}}), InputError);
  EXPECT_EQ(read_text_file(a), "one\n");
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir.path()))
    files += e.is_regular_file();
  EXPECT_EQ(files, 2);
}

TEST(Pipeline, ExportWritesTheProgramAndItsMetadata) {
  const test::TempDir dir;
  ExportResult ex;
  ex.text = "NT\n";
  ex.meta = "{\"a\": 1}\n";
  const auto paths = workflow::write_export(dir.file("p.txt"), ex);
  ASSERT_EQ(paths.size(), 2u);
  EXPECT_EQ(read_text_file(dir.file("p.txt.meta.json")), ex.meta);
}

}  // namespace
}  // namespace vdt
