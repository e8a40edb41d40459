#include "verdict_output.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

namespace eocal::apps {

namespace {

std::vector<std::string>& StoredCommandLine() {
  static std::vector<std::string> args;
  return args;
}

// A POSIX shell word: as it is when it holds nothing the shell reads,
// else in single quotes (a quote inside closed, escaped, reopened).
std::string Quoted(const std::string& word) {
  const bool plain = !word.empty() && std::all_of(word.begin(), word.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || std::string_view("-_./=,:+@%").find(c) != std::string_view::npos;
  });
  if (plain) return word;
  std::string quoted = "'";
  for (const char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

std::string Join(const std::vector<std::string>& words) {
  std::string text;
  for (const std::string& w : words) text += (text.empty() ? "" : " ") + Quoted(w);
  return text;
}

// `path` with its extension replaced by `suffix` (".swapped.csv"): the
// corrected copy beside the input, never the input itself.
std::string CopyPath(const std::string& path, const std::string& suffix) {
  std::filesystem::path p(path);
  return (p.parent_path() / (p.stem().string() + suffix)).string();
}

// The awk program that swaps the names lat_deg and lon_deg in a CSV
// header (the first line that is not a # comment), every other line as is.
constexpr const char* kSwapLatLonHeader =
    "!done && !/^#/ {for (i = 1; i <= NF; i++) {if ($i == \"lat_deg\") $i = \"lon_deg\"; "
    "else if ($i == \"lon_deg\") $i = \"lat_deg\"}; done = 1} {print}";

// The awk program that multiplies `columns` by 180 / pi on every data line.
std::string RadiansToDegreesProgram(const std::vector<std::string>& columns) {
  std::string convert;
  for (const std::string& c : columns) {
    convert += "$col[\"" + c + "\"] = sprintf(\"%.17g\", $col[\"" + c + "\"] * 57.295779513082323); ";
  }
  return "/^#/ {print; next} !header {for (i = 1; i <= NF; i++) col[$i] = i; header = 1; print; next} {" + convert +
         "print}";
}

}  // namespace

void SetCommandLine(int argc, char** argv) {
  StoredCommandLine().assign(argv + std::min(argc, 1), argv + argc);
}

const std::vector<std::string>& CommandLine() { return StoredCommandLine(); }

std::vector<std::string> WithOption(std::vector<std::string> args, const std::string& option,
                                    const std::string& value) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i].rfind(option + "=", 0) == 0) continue;
    if (args[i] == option) {
      // The option's values: every following word up to the next option.
      while (!value.empty() && i + 1 < args.size() && args[i + 1].rfind("-", 0) != 0) ++i;
      continue;
    }
    out.push_back(args[i]);
  }
  out.push_back(option);
  if (!value.empty()) out.push_back(value);
  return out;
}

std::string ShellCommand(const std::vector<std::string>& args) { return "eocal " + Join(args); }

std::string AdviceCommand(const calib::Advice& advice, const AdviceContext& context) {
  using Kind = calib::Advice::Kind;
  std::vector<std::string> rerun = context.command;
  switch (advice.kind) {
    case Kind::kNone:
    case Kind::kAction:
      return "";
    case Kind::kRerun:
      for (const auto& [option, value] : advice.options) rerun = WithOption(rerun, option, value);
      return ShellCommand(rerun);
    case Kind::kSwapControlPointLatLon:
    case Kind::kSwapMeasurementLatLon: {
      const bool points = advice.kind == Kind::kSwapControlPointLatLon;
      const std::string& input = points ? context.control_points_path : context.measurements_path;
      const std::string fixed = CopyPath(input, ".swapped.csv");
      rerun = WithOption(rerun, points ? "--control-points" : "--measurements", fixed);
      return "awk -F, -v OFS=, " + Quoted(kSwapLatLonHeader) + " " + Quoted(input) + " > " + Quoted(fixed) +
             " && " + ShellCommand(rerun);
    }
    case Kind::kColumnsInRadians: {
      const std::string fixed = CopyPath(context.measurements_path, ".degrees.csv");
      rerun = WithOption(rerun, "--measurements", fixed);
      return "awk -F, -v OFS=, " + Quoted(RadiansToDegreesProgram(advice.columns)) + " " +
             Quoted(context.measurements_path) + " > " + Quoted(fixed) + " && " + ShellCommand(rerun);
    }
  }
  return "";
}

std::string VerdictText(const calib::Verdict& verdict, const AdviceContext& context) {
  std::string text = "verdict: " + std::string(calib::StatusName(verdict.status)) + "\n";
  if (verdict.findings.empty()) return text;
  text += "  cause: " + verdict.cause() + "\n";
  const calib::Advice& advice = verdict.advice();
  const std::string command = AdviceCommand(advice, context);
  if (!advice.action.empty() || !command.empty()) {
    text += "  next: " + advice.action + (command.empty() ? "" : ":\n    " + command) + "\n";
  }
  // The other findings as bad as the verdict, the first few (all are in the file).
  constexpr std::size_t kShown = 3;
  std::size_t also = 0;
  for (std::size_t k = 1; k < verdict.findings.size(); ++k) {
    if (verdict.findings[k].status < calib::CalibrationStatus::kModelFailure) continue;
    if (++also <= kShown) text += "  also: " + verdict.findings[k].cause + "\n";
  }
  if (also > kShown) text += "  (" + std::to_string(also - kShown) + " more findings under verdict.findings in the file)\n";
  return text;
}

YAML::Node VerdictYaml(const calib::Verdict& verdict, const AdviceContext& context) {
  YAML::Node node;
  node["cause"] = verdict.cause();
  const std::string command = AdviceCommand(verdict.advice(), context);
  node["next"] = verdict.advice().action;
  if (!command.empty()) node["command"] = command;
  node["findings"] = YAML::Node(YAML::NodeType::Sequence);
  for (const calib::Finding& f : verdict.findings) {
    YAML::Node finding;
    finding["status"] = std::string(calib::StatusName(f.status));
    finding["cause"] = f.cause;
    if (!f.advice.action.empty()) finding["next"] = f.advice.action;
    const std::string c = AdviceCommand(f.advice, context);
    if (!c.empty()) finding["command"] = c;
    node["findings"].push_back(finding);
  }
  return node;
}

void AddAcceptStatusOption(CLI::App* sub, StatusGate& gate) {
  sub->add_option("--accept-status", gate.accept,
                  "use a calibration file whose status is 'model failure' (--accept-status model-failure) or "
                  "'failed' (--accept-status failed: either), which is otherwise refused")
      ->check(CLI::IsMember({"model-failure", "failed"}));
}

void RefuseFailedCalibration(const std::string& path, const io::CalibrationFile& file, const StatusGate& gate) {
  const std::optional<calib::CalibrationStatus> status = calib::StatusFromName(file.status);
  if (!status || *status < calib::CalibrationStatus::kModelFailure) return;
  if (gate.accept == "failed") return;
  if (gate.accept == "model-failure" && *status == calib::CalibrationStatus::kModelFailure) return;
  throw std::runtime_error(
      path + ": the calibration's status is '" + file.status + "'" +
      (file.status_cause.empty() ? std::string() : " (" + file.status_cause + ")") +
      ": it is not used unless --accept-status " +
      (*status == calib::CalibrationStatus::kFailed ? "failed" : "model-failure") + " says so");
}

void RefuseFailedCalibrationFile(const std::string& path, const StatusGate& gate) {
  if (path.empty()) return;
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception&) {
    return;  // the file's own reader says what is wrong with it
  }
  const YAML::Node format = root.IsMap() ? root["format"] : YAML::Node();
  if (!format || !format.IsScalar() || format.Scalar().rfind(std::string(io::kCalibrationKind) + "/", 0) != 0) return;
  RefuseFailedCalibration(path, io::ReadCalibrationFile(path), gate);
}

}  // namespace eocal::apps
