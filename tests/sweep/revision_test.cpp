// The git revision from .git files alone: a branch's loose ref, packed-refs,
// a detached HEAD, a worktree's gitdir file; no .git gives "unknown".
#include <fstream>

#include <gtest/gtest.h>

#include "aom/sweep/revision.hpp"
#include "test_support.hpp"

namespace aom::sweep {
namespace {
namespace fs = std::filesystem;

const std::string kA = "1111111111111111111111111111111111111111";
const std::string kB = "2222222222222222222222222222222222222222";

void write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

TEST(SweepRevision, ReadsLooseAndPackedRefsAndDetachedHeads) {
  test::TempFolder tree("sweep_revision");
  EXPECT_EQ(projectRevision(tree.path()), "unknown");
  write(tree.path() / ".git" / "HEAD", "ref: refs/heads/main\n");
  EXPECT_EQ(projectRevision(tree.path()), "unknown");  // a branch without commits
  write(tree.path() / ".git" / "packed-refs", "# pack-refs with: peeled fully-peeled sorted\n" + kB + " refs/heads/main\n");
  EXPECT_EQ(projectRevision(tree.path()), kB);
  write(tree.path() / ".git" / "refs" / "heads" / "main", kA + "\n");  // a loose ref wins over the packed one
  EXPECT_EQ(projectRevision(tree.path()), kA);
  write(tree.path() / ".git" / "HEAD", kB + "\n");
  EXPECT_EQ(projectRevision(tree.path()), kB);
}

TEST(SweepRevision, FollowsAWorktreesGitdirFile) {
  test::TempFolder folder("sweep_revision_worktree");
  const fs::path common = folder.path() / "main" / ".git";
  write(common / "refs" / "heads" / "topic", kA + "\n");
  const fs::path worktree_git = common / "worktrees" / "w";
  write(worktree_git / "HEAD", "ref: refs/heads/topic\n");
  write(worktree_git / "commondir", "../..\n");
  write(folder.path() / "w" / ".git", "gitdir: " + worktree_git.string() + "\n");
  EXPECT_EQ(projectRevision(folder.path() / "w"), kA);
}

TEST(SweepRevision, TheBuildRevisionCanBeSetFromOutside) {
  ::setenv("AOM_GIT_REVISION", "release-1.0", 1);
  EXPECT_EQ(buildRevision(), "release-1.0");
  ::unsetenv("AOM_GIT_REVISION");
  EXPECT_NE(buildRevision(), "release-1.0");
}

}  // namespace
}  // namespace aom::sweep
