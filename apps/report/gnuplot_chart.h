// Charts for the reports, drawn by gnuplot (Debian's gnuplot-nox) as SVG.
//
// Why gnuplot: a Debian package like every other dependency, nothing to
// fetch at build time, and its SVG inlines into one self-contained HTML page
// that opens offline, prints cleanly and needs no script to draw.
#pragma once

#include <string>

namespace eocal::apps {

/// One chart: `script` is a gnuplot script (data inline as `$name << EOD`
/// blocks) without terminal or output settings. Returns the SVG element,
/// `width` x `height` pixels. Throws std::runtime_error if gnuplot is missing
/// or fails, quoting its first error line.
std::string RenderSvg(const std::string& script, int width, int height);

}  // namespace eocal::apps
