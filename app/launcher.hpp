// Finding and running the project's Python helpers (python/*.py, matplotlib): one way to find a
// script and the interpreter, one fork/exec.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace rovsmc::cli {

/// A Python helper of this project: where to look for it.
struct PythonScript {
  const char* file_name;    ///< e.g. "rovsmc_plot.py"
  const char* env;          ///< the variable that names it explicitly, e.g. "ROVSMC_PLOT_SCRIPT"
  const char* source_path;  ///< the copy in the source tree this binary was built from
};

/// python/rovsmc_plot.py: the paper's figures and report.md.
PythonScript plot_script();
/// python/rovsmc_study_plot.py: a study's figures.
PythonScript study_plot_script();

/// python/rovsmc_tune_plot.py: a tuning's figures.
PythonScript tune_plot_script();

/// The script: $ENV, else next to the installed executable (../share/rovsmc/FILE), else the
/// source tree. Empty if none exists.
std::string find_script(const PythonScript& script);

/// The interpreter: $ROVSMC_PYTHON, else /usr/bin/python3 (Debian's, where python3-matplotlib
/// installs), else python3 from PATH.
std::string find_python();

/// Runs `python script args...` and waits. Returns its exit status: 127 if it cannot be found
/// or started, 128 + N if killed by signal N; `error` then says why (empty when the script ran
/// and reported its own errors). With `script_stderr`, what the script writes on stderr is
/// captured there instead of shown, for a caller that reports the script's own message.
int run_python(const PythonScript& script, const std::vector<std::string>& args, std::string& error,
               std::string* script_stderr = nullptr);

/// The message of a script's stderr `text`: the text after "error: " of its last line that has
/// it, else its last non-empty line (empty if none).
std::string script_message(const std::string& text);

/// Runs a figures script whose failure is not fatal (a study's or a tuning's numbers stand
/// without their figures). Nothing when it succeeded (its stderr, a matplotlib warning say, is
/// shown as it came); else what failed, in the script's own words (script_message), else the
/// launcher's reason, else its exit status.
std::optional<std::string> run_figures_script(const PythonScript& script,
                                              const std::vector<std::string>& args);

}  // namespace rovsmc::cli
