// Files that fail (issue 20, item 7): a full disk, a checkpoint cut short,
// damaged or from another run, a run folder that cannot be written. Each is
// refused by name, resumes nothing wrong and writes nothing outside the folder.
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include <aom/errors.hpp>
#include <aom/types.hpp>

#include "aom/pipeline/checkpoint.hpp"
#include "aom/pipeline/outputs.hpp"
#include "aom/pipeline/pipeline.hpp"
#include "test_support.hpp"

namespace aom::test {
namespace {

using aom::pipeline::CheckpointStore;
namespace fs = std::filesystem;

fs::path runFolder(const TempFolder& temp, const std::string& name, const std::string& config) {
  const fs::path folder = temp.path() / name;
  fs::create_directories(folder);
  std::ofstream(folder / "config.yaml") << config;
  return folder;
}

std::string errorText(const std::function<void()>& call) {
  try {
    call();
  } catch (const Error& error) {
    return error.what();
  }
  return "(no error)";
}

TEST(FileFaults, AFullDiskIsNamedAndTheLastStateStays) {
  TempFolder temp("full_disk");
  const fs::path folder = runFolder(temp, "run", "seed: 1\n");
  CheckpointStore store(folder.string());
  store.writeState("first", "host", {});
  store.waitForWrites();
  // Every write of the next state goes to /dev/full, which answers ENOSPC.
  fs::create_symlink("/dev/full", folder / "checkpoint" / "state.bin.partial");
  store.writeState("second", "host", {});
  const std::string error = errorText([&] { store.waitForWrites(); });
  EXPECT_NE(error.find("state.bin.partial': No space left on device; free space"), std::string::npos) << error;
  EXPECT_FALSE(fs::exists(fs::symlink_status(folder / "checkpoint" / "state.bin.partial"))) << "the partial file is removed";
  EXPECT_EQ(store.readState().pipeline_state, "first");
}

TEST(FileFaults, AFullDiskUnderARunOutputIsNamed) {
  TempFolder temp("full_outputs");
  fs::create_symlink("/dev/full", temp.path() / "verdicts.csv");
  const pipeline::Outputs outputs(temp.path().string());
  pipeline::ActionVerdict verdict;
  verdict.action = "push 1";
  verdict.verdict = "ok";
  const std::string error = errorText([&] { outputs.writeVerdict(verdict); });
  EXPECT_NE(error.find("verdicts.csv' failed: No space left on device"), std::string::npos) << error;
}

TEST(FileFaults, AStateCutShortOrDamagedIsRefusedAndCutsNothing) {
  TempFolder temp("damaged");
  const fs::path folder = runFolder(temp, "run", "seed: 1\n");
  CheckpointStore store(folder.string());
  std::ofstream(folder / "rows.csv") << "a\n";
  store.writeState("state", "host", {"rows.csv"});
  store.waitForWrites();
  std::ofstream(folder / "rows.csv", std::ios::app) << "b\n";
  const fs::path state = folder / "checkpoint" / "state.bin";
  const auto size = fs::file_size(state);
  fs::resize_file(state, size - 3);
  EXPECT_NE(errorText([&] { store.readState(); }).find("does not end in the checksum of its contents"),
            std::string::npos);
  EXPECT_EQ(fs::file_size(folder / "rows.csv"), 4u) << "a refused state cuts no file back";
  fs::resize_file(state, 0);
  EXPECT_NE(errorText([&] { store.readState(); }).find("cut short"), std::string::npos);
  // One byte changed inside a kept frame's points.
  pipeline::FrameRecord frame;
  frame.object_W.xyz.emplace_back(1.0f, 2.0f, 3.0f);
  store.writeFramePoints(frame);
  const fs::path points = folder / "checkpoint" / "frame_1_0.bin";
  {
    std::fstream file(points, std::ios::in | std::ios::out | std::ios::binary);
    file.seekp(std::streamoff(fs::file_size(points) / 2));
    file.put('\x7f');
  }
  EXPECT_NE(errorText([&] { store.readFramePoints(frame); }).find("frame_1_0.bin' does not end in the checksum"),
            std::string::npos);
}

TEST(FileFaults, ACheckpointFromAnotherRunIsRefused) {
  TempFolder temp("foreign");
  const fs::path mine = runFolder(temp, "mine", "seed: 1\n"), other = runFolder(temp, "other", "seed: 2\n");
  CheckpointStore(other.string()).writeState("theirs", "host", {});
  fs::create_directories(mine / "checkpoint");
  fs::copy_file(other / "checkpoint" / "state.bin", mine / "checkpoint" / "state.bin");
  CheckpointStore store(mine.string());
  EXPECT_NE(errorText([&] { store.readState(); }).find("belongs to another run"), std::string::npos);
}

TEST(FileFaults, AStateNamingAFileOutsideTheRunFolderCutsNothing) {
  TempFolder temp("outside");
  const fs::path folder = runFolder(temp, "run", "seed: 1\n");
  std::ofstream(temp.path() / "precious.txt") << "keep me\n";
  CheckpointStore store(folder.string());
  store.writeState("state", "host", {"../precious.txt"});
  std::ofstream(temp.path() / "precious.txt", std::ios::app) << "and me\n";
  EXPECT_NE(errorText([&] { store.readState(); }).find("outside the run folder"), std::string::npos);
  EXPECT_EQ(fs::file_size(temp.path() / "precious.txt"), 15u);
}

TEST(FileFaults, ResumingADamagedCheckpointFailsByNameWithStatus1) {
  TempFolder temp("resume_damaged");
  const fs::path run = temp.path() / "run";
  const CommandResult halted = runAom("run tests/replay/configs/short.yaml --halt-after-steps 2 --out " + run.string());
  ASSERT_EQ(halted.exit_code, 75) << halted.err;
  const fs::path state = run / "checkpoint" / "state.bin";
  fs::resize_file(state, fs::file_size(state) / 2);
  const CommandResult resumed = runAom("run --resume " + run.string());
  EXPECT_EQ(resumed.exit_code, 1) << resumed.err;
  EXPECT_NE(resumed.err.find("state.bin' does not end in the checksum"), std::string::npos) << resumed.err;
  EXPECT_FALSE(fs::exists(run / "metrics.json"));
}

/// A folder that cannot hold a new run folder: read-only by its mode, or, for
/// root (whom modes do not stop), sysfs, where no one may create a folder.
fs::path unwritableParent(const TempFolder& temp) {
  if (::geteuid() != 0) {
    const fs::path parent = temp.path() / "read_only";
    fs::create_directories(parent);
    fs::permissions(parent, fs::perms::owner_read | fs::perms::owner_exec);
    return parent;
  }
  std::error_code error;
  if (fs::create_directory("/sys/aom-write-test", error)) {
    fs::remove("/sys/aom-write-test");
    return {};
  }
  return "/sys";
}

TEST(FileFaults, AnUnwritableRunFolderIsRefusedByNameWithStatus2) {
  TempFolder temp("read_only_out");
  const fs::path parent = unwritableParent(temp);
  if (parent.empty()) GTEST_SKIP() << "no folder here refuses a new folder";
  const fs::path out = parent / "run";
  const CommandResult result = runAom("run tests/replay/configs/short.yaml --out " + out.string());
  if (::geteuid() != 0) fs::permissions(parent, fs::perms::owner_all);
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_NE(result.err.find("cannot create run folder '" + out.string() + "'"), std::string::npos) << result.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace aom::test
