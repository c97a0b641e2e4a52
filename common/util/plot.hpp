// Figures drawn by matplotlib from the data a tool wrote: runs scripts/qs_plot.py (found in
// the project's data folder, data_dir.hpp: the source tree, or share/quadsoccer installed)
// with the Debian interpreter /usr/bin/python3 (whose python3-matplotlib the set-up
// installs), waits for it and keeps its error line. Reads and writes what the script does
// (the data file, the PNG); costs about a second per figure (python3 and matplotlib start).
#pragma once

#include <string>

namespace qs::util {

// Draws `png` from `data` with `kind` ("gait-stability", "calibration-tables",
// "calibration-frame"; scripts/qs_plot.py says what each reads). "" when it was drawn,
// else one line saying why not (no script, no python3, the script's own error line).
std::string draw_plot(const std::string& kind, const std::string& data, const std::string& png);

}  // namespace qs::util
