#include "aom/sweep/slurm.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

#include <aom/errors.hpp>

namespace aom::sweep {
namespace fs = std::filesystem;

namespace {

struct Captured {
  int status = -1;
  std::string output;  ///< stdout and stderr together
};

/// Runs argv[0] found on PATH without a shell; stdin is /dev/null.
Captured runCapturing(const std::vector<std::string>& arguments) {
  int pipe_fds[2];
  if (::pipe2(pipe_fds, O_CLOEXEC) != 0) throw Error(std::string("cannot create a pipe: ") + std::strerror(errno));
  std::vector<std::string> copy = arguments;
  std::vector<char*> argv;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw Error(std::string("cannot start ") + arguments[0] + ": " + std::strerror(errno));
  if (pid == 0) {
    const int in = ::open("/dev/null", O_RDONLY);
    ::dup2(in, 0);
    ::dup2(pipe_fds[1], 1);
    ::dup2(pipe_fds[1], 2);
    ::execvp(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(pipe_fds[1]);
  Captured result;
  char buffer[4096];
  for (ssize_t n; (n = ::read(pipe_fds[0], buffer, sizeof buffer)) != 0;) {
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) break;
    result.output.append(buffer, std::size_t(n));
  }
  ::close(pipe_fds[0]);
  while (::waitpid(pid, &result.status, 0) < 0 && errno == EINTR) {
  }
  return result;
}

std::string trimmed(std::string text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
  return text;
}

}  // namespace

std::string shellQuote(const std::string& text) {
  std::string out = "'";
  for (const char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string arraySpec(std::vector<std::size_t> indices) {
  std::sort(indices.begin(), indices.end());
  indices.erase(std::unique(indices.begin(), indices.end()), indices.end());
  std::string spec;
  for (std::size_t i = 0; i < indices.size();) {
    std::size_t j = i;
    while (j + 1 < indices.size() && indices[j + 1] == indices[j] + 1) ++j;
    spec += (spec.empty() ? "" : ",") + std::to_string(indices[i]) + (j > i ? "-" + std::to_string(indices[j]) : "");
    i = j + 1;
  }
  return spec;
}

std::string slurmTime(double time_limit_s) {
  const long seconds = std::lround(std::ceil(time_limit_s * 1.1 + 120));
  char text[32];
  std::snprintf(text, sizeof text, "%02ld:%02ld:%02ld", seconds / 3600, (seconds % 3600) / 60, seconds % 60);
  return text;
}

std::string slurmScript(const SweepPlan& plan, const std::vector<const Cell*>& cells, const SlurmJob& job,
                        const SlurmOptions& options) {
  std::vector<std::size_t> indices;
  for (const Cell* cell : cells) indices.push_back(cell->index);
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# Written by aom sweep for " << plan.source << ": " << cells.size() << " of " << plan.cells.size()
    << " cells, one array task each (the task id is the cell's index in " << (job.out / "sweep.json").string() << ").\n"
    << "# Submit: sbatch " << (job.out / "slurm" / "sweep.sbatch").string() << "\n"
    << "# When the tasks are done: aom sweep --collect " << job.out.string() << "\n";
  s << "#SBATCH --job-name=aom-sweep-" << plan.name << "\n";
  s << "#SBATCH --array=" << arraySpec(indices) << (options.max_parallel > 0 ? "%" + std::to_string(options.max_parallel) : "")
    << "\n";
  s << "#SBATCH --output=" << (job.out / "slurm" / "logs" / "task-%A_%a.out").string() << "\n";
  s << "#SBATCH --ntasks=1\n";
  if (!options.partition.empty()) s << "#SBATCH --partition=" << options.partition << "\n";
  const std::string time = !options.time.empty() ? options.time : plan.time_limit_s > 0 ? slurmTime(plan.time_limit_s) : "";
  if (!time.empty()) s << "#SBATCH --time=" << time << "\n";
  if (!options.mem.empty()) s << "#SBATCH --mem=" << options.mem << "\n";
  for (const auto& extra : options.extra) s << "#SBATCH " << extra << "\n";
  s << "set -eu\n"
    << "cd " << shellQuote(plan.workdir) << "\n"
    << "exec " << shellQuote(job.aom_binary) << " sweep " << shellQuote(plan.source) << " --out " << shellQuote(job.out.string());
  for (const auto& path : job.plugin_paths) s << " --plugin-path " << shellQuote(path);
  s << " --cell \"$SLURM_ARRAY_TASK_ID\"\n";
  return s.str();
}

fs::path writeSlurmScript(const SweepPlan& plan, const std::vector<const Cell*>& cells, const SlurmJob& job,
                          const SlurmOptions& options) {
  fs::create_directories(job.out / "slurm" / "logs");
  const fs::path script = job.out / "slurm" / "sweep.sbatch";
  writeFileAtomically(script, slurmScript(plan, cells, job, options));
  fs::permissions(script, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
  return script;
}

std::string submitSlurmScript(const fs::path& script) {
  const Captured result = runCapturing({"sbatch", "--parsable", script.string()});
  if (WIFEXITED(result.status) && WEXITSTATUS(result.status) == 127)
    throw Error("sbatch not found on PATH: is this a Slurm login node? The script is " + script.string() +
                " (--emit-only only writes it)");
  if (!WIFEXITED(result.status) || WEXITSTATUS(result.status) != 0)
    throw Error("sbatch refused " + script.string() + ": " + trimmed(result.output));
  // --parsable prints "JOBID" or "JOBID;CLUSTER"; warnings may come first.
  std::string last;
  std::istringstream lines(result.output);
  for (std::string line; std::getline(lines, line);)
    if (!trimmed(line).empty()) last = trimmed(line);
  return last.substr(0, last.find(';'));
}

}  // namespace aom::sweep
