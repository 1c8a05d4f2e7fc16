// CheckpointStore on its own: state.bin round trip, appended files cut back,
// the background write's order and its errors.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include <aom/errors.hpp>
#include <aom/types.hpp>

#include "aom/pipeline/checkpoint.hpp"

namespace {

using aom::pipeline::CheckpointStore;
namespace fs = std::filesystem;

fs::path freshFolder(const std::string& name) {
  const fs::path folder = fs::temp_directory_path() / ("aom_checkpoint_store_" + name);
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder;
}

void append(const fs::path& file, const std::string& text) { std::ofstream(file, std::ios::app) << text; }

TEST(CheckpointStore, ReadsBackTheLastStateAndCutsAppendedFilesToTheirLengthThen) {
  const fs::path folder = freshFolder("round_trip");
  CheckpointStore store(folder.string());
  append(folder / "rows.csv", "a\n");
  store.writeState("first", "host 1", {"rows.csv"});
  append(folder / "rows.csv", "b\n");
  store.writeState("second", "host 2", {"rows.csv"});  // waits for the first: the files stay in order
  append(folder / "rows.csv", "c\n");                   // after the last checkpoint: a resume drops it
  const CheckpointStore::Saved saved = store.readState();
  EXPECT_EQ(saved.pipeline_state, "second");
  EXPECT_EQ(saved.host_state, "host 2");
  EXPECT_EQ(fs::file_size(folder / "rows.csv"), 4u);
  fs::remove_all(folder);
}

TEST(CheckpointStore, RemovesOlderModelsOnlyOnceTheStateReferringToTheNewOneIsWritten) {
  const fs::path folder = freshFolder("models");
  CheckpointStore store(folder.string());
  aom::PointCloud model;
  model.xyz.emplace_back(1.0f, 2.0f, 3.0f);
  store.writeModel(1, model);
  store.writeModel(2, model);
  store.writeState("refers to model 2", "", {}, 2);
  store.waitForWrites();
  EXPECT_FALSE(fs::exists(folder / "checkpoint" / "model_1.bin"));
  aom::PointCloud read;
  store.readModel(2, read);
  EXPECT_EQ(read.xyz, model.xyz);
  fs::remove_all(folder);
}

TEST(CheckpointStore, AFailedBackgroundWriteIsThrownByTheNextCallAndNamesTheFile) {
  const fs::path folder = freshFolder("failure");
  CheckpointStore store(folder.string());
  // A folder where the temporary file must go: the write cannot open it.
  fs::create_directories(folder / "checkpoint" / "state.bin.partial");
  store.writeState("lost", "", {});
  try {
    store.waitForWrites();
    FAIL() << "the write into a folder's name succeeded";
  } catch (const aom::Error& error) {
    EXPECT_NE(std::string(error.what()).find("state.bin.partial"), std::string::npos) << error.what();
  }
  EXPECT_NO_THROW(store.waitForWrites()) << "an error is reported once";
  fs::remove_all(folder);
}

}  // namespace
