#include "launcher.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <iostream>

namespace rovsmc::cli {

namespace fs = std::filesystem;

namespace {
std::string executable_dir() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : self.parent_path().string();
}
}  // namespace

PythonScript plot_script() {
  return {"rovsmc_plot.py", "ROVSMC_PLOT_SCRIPT", ROVSMC_SOURCE_PLOT_SCRIPT};
}

PythonScript study_plot_script() {
  return {"rovsmc_study_plot.py", "ROVSMC_STUDY_PLOT_SCRIPT", ROVSMC_SOURCE_STUDY_PLOT_SCRIPT};
}

PythonScript tune_plot_script() {
  return {"rovsmc_tune_plot.py", "ROVSMC_TUNE_PLOT_SCRIPT", ROVSMC_SOURCE_TUNE_PLOT_SCRIPT};
}

std::string find_script(const PythonScript& script) {
  if (const char* env = std::getenv(script.env); env != nullptr && *env != '\0') return env;
  std::vector<fs::path> candidates;
  if (const std::string dir = executable_dir(); !dir.empty()) {
    candidates.push_back(fs::path(dir) / ".." / "share" / "rovsmc" / script.file_name);
  }
  candidates.emplace_back(script.source_path);
  for (const fs::path& candidate : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec)) return fs::weakly_canonical(candidate).string();
  }
  return {};
}

std::string find_python() {
  if (const char* env = std::getenv("ROVSMC_PYTHON"); env != nullptr && *env != '\0') return env;
  std::error_code ec;
  if (fs::exists("/usr/bin/python3", ec)) return "/usr/bin/python3";
  return "python3";
}

int run_python(const PythonScript& script, const std::vector<std::string>& args, std::string& error,
               std::string* script_stderr) {
  const std::string path = find_script(script);
  if (path.empty()) {
    error = std::string("cannot find ") + script.file_name + " (set " + script.env + ")";
    return 127;
  }
  const std::string python = find_python();
  std::vector<std::string> argv_strings{python, path};
  argv_strings.insert(argv_strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : argv_strings) argv.push_back(s.data());
  argv.push_back(nullptr);

  // The script's stderr through a pipe when the caller wants it (without a pipe: shown).
  int pipe_ends[2] = {-1, -1};
  const bool capture = script_stderr != nullptr && ::pipe(pipe_ends) == 0;
  const pid_t pid = ::fork();
  if (pid < 0) {
    if (capture) {
      ::close(pipe_ends[0]);
      ::close(pipe_ends[1]);
    }
    error = "cannot start " + python;
    return 127;
  }
  if (pid == 0) {
    if (capture) {
      ::dup2(pipe_ends[1], STDERR_FILENO);
      ::close(pipe_ends[0]);
      ::close(pipe_ends[1]);
    }
    ::execvp(argv[0], argv.data());
    _exit(127);
  }
  if (capture) {
    ::close(pipe_ends[1]);
    char buffer[4096];
    for (;;) {
      const ssize_t n = ::read(pipe_ends[0], buffer, sizeof buffer);
      if (n > 0) {
        script_stderr->append(buffer, static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        break;
      }
    }
    ::close(pipe_ends[0]);
  }
  int status = 0;
  if (::waitpid(pid, &status, 0) < 0) {
    error = std::string("lost the process of ") + script.file_name;
    return 127;
  }
  if (WIFEXITED(status)) {
    const int code = WEXITSTATUS(status);
    if (code == 127) error = "cannot run " + python + " " + path;
    return code;
  }
  error =
      std::string(script.file_name) + " was killed by signal " + std::to_string(WTERMSIG(status));
  return 128 + WTERMSIG(status);
}

std::string script_message(const std::string& text) {
  std::string last, error;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(start, end - start);
    start = end + 1;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    last = line;
    if (const std::size_t at = line.find("error: "); at != std::string::npos) {
      error = line.substr(at + 7);
    }
  }
  return error.empty() ? last : error;
}

std::optional<std::string> run_figures_script(const PythonScript& script,
                                              const std::vector<std::string>& args) {
  std::string why, script_stderr;
  const int status = run_python(script, args, why, &script_stderr);
  if (status == 0) {
    std::cerr << script_stderr;
    return std::nullopt;
  }
  const std::string said = script_message(script_stderr);
  std::string what = why.empty() ? said : said.empty() ? why : why + ": " + said;
  if (what.empty())
    what = std::string(script.file_name) + " exited with status " + std::to_string(status);
  return what;
}

}  // namespace rovsmc::cli
