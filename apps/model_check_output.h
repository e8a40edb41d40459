// The model check (calib/model_check.h) in files and on the terminal.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

#include "eocal/calib/checks/model_check.h"

namespace eocal::apps {

/// The `model_check` block of a calibration file: how it was computed, and
/// per term not estimated either `score`, `p_value`, `flagged`,
/// `correlation` (with the estimated terms) and the one-step estimate and
/// its 1-sigma in the term's unit, or `status` and `why` when not tested.
YAML::Node ModelCheckYaml(const calib::ModelCheck& check);

/// A few lines for the summary: each term's score and p, flagged ones marked.
std::string ModelCheckTable(const calib::ModelCheck& check);

/// "needs motion columns", "no effect", "confounded", "tested".
const char* StatusName(calib::TermCheck::Status status);

}  // namespace eocal::apps
