#include "gnuplot_chart.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

extern char** environ;

namespace eocal::apps {
namespace {

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

std::string RenderSvg(const std::string& script, int width, int height) {
  std::string folder = (std::filesystem::temp_directory_path() / "eocal-chart-XXXXXX").string();
  if (mkdtemp(folder.data()) == nullptr) throw std::runtime_error("cannot create a temporary folder");
  struct Cleanup {
    std::string folder;
    ~Cleanup() {
      std::error_code ec;
      std::filesystem::remove_all(folder, ec);
    }
  } cleanup{folder};
  const std::string script_path = folder + "/chart.gp", svg_path = folder + "/chart.svg",
                    log_path = folder + "/gnuplot.log";
  {
    std::ofstream out(script_path);
    out << "set terminal svg size " << width << "," << height
        << " dynamic noenhanced font 'sans,11' background rgb 'white'\n"
        << "set output '" << svg_path << "'\n"
        << script << "\nunset output\n";
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  std::vector<char*> argv = {const_cast<char*>("gnuplot"), const_cast<char*>(script_path.c_str()), nullptr};
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) {
    throw std::runtime_error("cannot run gnuplot (Debian package gnuplot-nox) to draw the charts");
  }
  int status = 0;
  waitpid(pid, &status, 0);
  std::string svg = Slurp(svg_path);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || svg.find("<svg") == std::string::npos) {
    std::string log = Slurp(log_path);
    const std::size_t line = log.find('\n', log.find_first_not_of(" \n"));
    throw std::runtime_error("gnuplot failed to draw a chart: " + log.substr(0, std::min<std::size_t>(line, 300)));
  }
  return svg.substr(svg.find("<svg"));  // drop the XML prolog and doctype: the SVG is inlined
}

}  // namespace eocal::apps
