// The broken packets of a KLV file, on standard error: counted, the first
// offsets listed (eocal klv, sightings --klv).
#pragma once

#include <iostream>
#include <string>

#include "eocal/io/klv.h"

namespace eocal::apps {

/// `listed`: the framed ones are in the output anyway (eocal klv, with
/// checksum_ok 0); otherwise none of them was used.
inline void ReportKlvDefects(const std::string& path, const io::KlvScan& scan, bool listed = false) {
  if (scan.defects.empty()) return;
  constexpr std::size_t kListed = 10;
  std::cerr << "warning: " << scan.defects.size() << " packets of " << path
            << (listed ? " are broken (those that could be framed are rows with checksum_ok 0)"
                       : " are broken and were not used")
            << " (byte offset: what):";
  for (std::size_t k = 0; k < scan.defects.size() && k < kListed; ++k) {
    std::cerr << (k == 0 ? " " : "; ") << scan.defects[k].offset << ": " << scan.defects[k].what;
  }
  if (scan.defects.size() > kListed) std::cerr << "; and " << scan.defects.size() - kListed << " more";
  std::cerr << "\n";
}

}  // namespace eocal::apps
