// Finding and running the figure script (python/rovsmc_plot.py, matplotlib).
#pragma once

#include <string>
#include <vector>

namespace rovsmc::cli {

/// The script: $ROVSMC_PLOT_SCRIPT, else next to the installed executable
/// (../share/rovsmc/rovsmc_plot.py), else the source tree this binary was built from.
/// Empty if none exists.
std::string find_plot_script();

/// The interpreter: $ROVSMC_PYTHON, else /usr/bin/python3 (Debian's, where
/// python3-matplotlib installs), else python3 from PATH.
std::string find_python();

/// Runs `python script args...` and returns its exit status (127 if it cannot start).
int run_plot_script(const std::vector<std::string>& args, std::string& error);

}  // namespace rovsmc::cli
