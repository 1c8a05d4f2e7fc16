// writeFileWhole (sdk/include/aom/whole_file.hpp): a file of the run folder is
// written whole or not at all, and a failure names the file, the reason and the fix.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include <aom/errors.hpp>
#include <aom/whole_file.hpp>

#include "test_support.hpp"

namespace aom::test {
namespace {

namespace fs = std::filesystem;

std::string contents(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(WholeFile, ThePiecesAreWrittenOneAfterTheOtherAndNoPartialFileStays) {
  TempFolder temp("whole_file");
  const fs::path path = temp.path() / "out.bin";
  const std::string binary("a\0b", 3);
  writeFileWhole(path.string(), {"head ", binary, "tail"});
  EXPECT_EQ(contents(path), "head " + binary + "tail");
  EXPECT_FALSE(fs::exists(path.string() + ".partial"));
  writeFileWhole(path.string(), {"second"});
  EXPECT_EQ(contents(path), "second") << "an existing file is replaced";
}

TEST(WholeFile, AFullDiskNamesTheFileAndTheFixAndKeepsTheOldFile) {
  TempFolder temp("whole_file_full");
  const fs::path path = temp.path() / "metrics.json";
  writeFileWhole(path.string(), {"old"});
  // Every write to the partial file goes to /dev/full, which answers ENOSPC.
  fs::create_symlink("/dev/full", path.string() + ".partial");
  try {
    writeFileWhole(path.string(), {"new"}, "the metrics", "then run aom evaluate");
    FAIL() << "a full disk was not reported";
  } catch (const Error& error) {
    const std::string text = error.what();
    EXPECT_NE(text.find("cannot write the metrics '" + path.string() + ".partial': No space left on device; free space "
                        "on the disk that holds it, then run aom evaluate"),
              std::string::npos)
        << text;
  }
  EXPECT_EQ(contents(path), "old") << "the file keeps what it held";
  EXPECT_FALSE(fs::exists(fs::symlink_status(path.string() + ".partial"))) << "the partial file is removed";
}

TEST(WholeFile, AMissingFolderIsNamed) {
  TempFolder temp("whole_file_missing");
  const fs::path path = temp.path() / "no_such_folder" / "derived.yaml";
  try {
    writeFileWhole(path.string(), {"x"});
    FAIL() << "a missing folder was not reported";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("derived.yaml.partial': No such file or directory"), std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace aom::test
